# Writes OUT (elevsim_version.h) with VERSION and the git revision of SRC ("unknown" outside a
# git checkout; "-dirty" when the tree has uncommitted changes). Run at every build; the file
# is rewritten only when its text changes, so nothing recompiles otherwise.
execute_process(COMMAND git -C ${SRC} describe --always --dirty --abbrev=12
                OUTPUT_VARIABLE rev OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR rev STREQUAL "")
  set(rev "unknown")
endif()
set(text "#define ELEVSIM_VERSION \"${VERSION}\"\n#define ELEVSIM_GIT_REVISION \"${rev}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
