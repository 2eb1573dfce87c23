# Writes OUT, the man page of `elevsim CMD` (CMD empty: elevsim itself), from the command's own
# --help text, so the page and --help cannot disagree. EXE: the built elevsim; VERSION.
separate_arguments(args UNIX_COMMAND "${CMD} --help")
execute_process(COMMAND ${EXE} ${args} OUTPUT_VARIABLE help RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXE} ${CMD} --help exited ${rc}")
endif()
if(CMD STREQUAL "")
  set(name "elevsim")
  set(summary "coupled DEM + drive-train simulator for bucket elevators")
else()
  string(REPLACE " " "-" name "elevsim-${CMD}")
  execute_process(COMMAND ${EXE} --help OUTPUT_VARIABLE top)
  string(REGEX MATCH "\n  ${CMD} +([^\n]*)" m "${top}")
  set(summary "${CMAKE_MATCH_1}")
  if(summary STREQUAL "")
    set(summary "elevsim ${CMD}")
  endif()
endif()
string(TOUPPER "${name}" title)
# roff: a backslash is written \e, a line starting with . or ' is protected by \&, and every
# '-' is a minus (\-) so that options copy as typed
string(REPLACE "\\" "\\e" help "${help}")
string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" help "${help}")
string(REPLACE "-" "\\-" help "${help}")
string(REPLACE "-" "\\-" summary "${summary}")
file(WRITE ${OUT} ".TH ${title} 1 \"\" \"elevsim ${VERSION}\" \"elevsim manual\"\n"
                  ".SH NAME\n${name} \\- ${summary}\n"
                  ".SH SYNOPSIS AND OPTIONS\n.nf\n${help}.fi\n"
                  ".SH SEE ALSO\n.BR elevsim (1);\nthe conventions of every command: docs/command-line.md "
                  "in the elevsim sources\n")
