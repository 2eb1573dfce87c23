# Builds drop.c against an installed elevsim:
#   cmake -S examples/c-api -B b -DCMAKE_PREFIX_PATH=<prefix> && cmake --build b && b/drop
cmake_minimum_required(VERSION 3.18)
project(elevsim_c_api_example LANGUAGES C)
find_package(elevsim 0.1 REQUIRED CONFIG)
option(DROP_SHARED "Link the shared libraries (an elevsim installed with ELEVSIM_SHARED_LIBS)" OFF)
add_executable(drop drop.c)
# elevsim::coupling brings the other three libraries and every dependency with it
if(DROP_SHARED)
  target_link_libraries(drop PRIVATE elevsim::coupling_shared)
else()
  target_link_libraries(drop PRIVATE elevsim::coupling)
endif()
