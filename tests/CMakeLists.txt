# tests/: unit, verification (analytic, published) and validation (book) tests.
# Each test is one .c file; elevsim_add_test(name file [LABELS l] [TIMEOUT s] [ARGS ...]).
set(ELEVSIM_TEST_SUPPORT ${CMAKE_CURRENT_SOURCE_DIR}/support)
function(elevsim_add_test name src)
  cmake_parse_arguments(T "VALGRIND" "TIMEOUT" "LABELS;ARGS;LIBS" ${ARGN})
  string(REPLACE "." "_" exe "t_${name}")
  add_executable(${exe} ${src})
  target_include_directories(${exe} PRIVATE ${ELEVSIM_TEST_SUPPORT})
  target_link_libraries(${exe} PRIVATE elevsim_models elevsim_dem elevsim_drive ${T_LIBS} ${MATH_LIB})
  add_test(NAME ${name} COMMAND ${exe} ${T_ARGS} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set(labels ${T_LABELS})
  if(NOT labels)
    set(labels unit)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${labels}" TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "ELEVSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};ELEVSIM_BINARY_DIR=${PROJECT_BINARY_DIR};OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
  # OMP_WAIT_POLICY=passive: a test that sets 2 threads itself spins at every barrier while the
  # other thread waits for a core; on a loaded machine that made dem.energy 250 s instead of 0.7 s.
  # VALGRIND: the same test once more under memcheck (plain builds only; ASan and valgrind
  # do not mix). Any error or definite leak fails it.
  if(T_VALGRIND AND VALGRIND_EXE AND NOT ELEVSIM_SANITIZE)
    add_test(NAME ${name}.valgrind
      COMMAND ${VALGRIND_EXE} --error-exitcode=3 --leak-check=full --errors-for-leak-kinds=definite
              --quiet $<TARGET_FILE:${exe}> ${T_ARGS}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(${name}.valgrind PROPERTIES LABELS "valgrind" TIMEOUT 600
      ENVIRONMENT "ELEVSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};ELEVSIM_BINARY_DIR=${PROJECT_BINARY_DIR};OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
  endif()
endfunction()
find_program(VALGRIND_EXE valgrind)

# Every public header compiles alone (docs/style.md §5).
file(GLOB_RECURSE PUBLIC_HEADERS CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/dem/include/*.h ${PROJECT_SOURCE_DIR}/drive/include/*.h
  ${PROJECT_SOURCE_DIR}/models/include/*.h ${PROJECT_SOURCE_DIR}/coupling/include/*.h)
set(HDR_SRCS)
foreach(h ${PUBLIC_HEADERS})
  string(MAKE_C_IDENTIFIER "${h}" hid)
  set(f ${CMAKE_CURRENT_BINARY_DIR}/hdr/${hid}.c)
  file(WRITE ${f}.in "#include \"${h}\"\n")
  configure_file(${f}.in ${f} COPYONLY)
  list(APPEND HDR_SRCS ${f})
endforeach()
add_library(header_selfcontained OBJECT ${HDR_SRCS})
target_link_libraries(header_selfcontained PRIVATE elevsim_models elevsim_dem elevsim_drive elevsim_coupling)

# Test folders, one per library or theme. Each holds its own CMakeLists.txt.
file(GLOB TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${TEST_DIRS})
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
