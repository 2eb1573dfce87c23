# Fuzz harnesses of the readers (docs/case-format.md, "Limits of the readers").
#
# Each harness fuzz_<reader>.c defines LLVMFuzzerTestOneInput. In every build it is linked with
# replay.c into t_fuzz_<reader>, which the default suite runs on the regression inputs
# (regress/<reader>: hostile files -- alias bombs, deep nesting, malformed numbers, the inputs
# of fuzzing findings) and the seed corpus (corpus/<reader>): each must be read or refused
# without a crash, a sanitizer report or taking over 10 s.
# With clang and -DELEVSIM_FUZZ=ON it is also linked with libFuzzer into fuzz_<reader>;
# tests/fuzz/run.sh SECONDS builds those and runs a campaign.
set(ELEVSIM_FUZZ_HARNESSES cfg dem_case coupled_case machine recording material stl)
foreach(h ${ELEVSIM_FUZZ_HARNESSES})
  add_executable(t_fuzz_${h} fuzz_${h}.c replay.c)
  target_compile_definitions(t_fuzz_${h} PRIVATE ELEVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(t_fuzz_${h} PRIVATE elevsim_models elevsim_dem elevsim_drive ${MATH_LIB})
  add_test(NAME fuzz.${h}.regression_and_seed_inputs_read_or_refused_within_10_s
    COMMAND t_fuzz_${h} --max-ms 10000 ${CMAKE_CURRENT_SOURCE_DIR}/regress/${h}
            ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${h})
  set_tests_properties(fuzz.${h}.regression_and_seed_inputs_read_or_refused_within_10_s
    PROPERTIES LABELS unit TIMEOUT 300 ENVIRONMENT OMP_NUM_THREADS=1)
  if(ELEVSIM_FUZZ)
    add_executable(fuzz_${h} fuzz_${h}.c)
    target_compile_definitions(fuzz_${h} PRIVATE ELEVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_libraries(fuzz_${h} PRIVATE elevsim_models elevsim_dem elevsim_drive ${MATH_LIB})
    target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
