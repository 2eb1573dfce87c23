# drive/: the drive train (VFD, motor, gearbox, drums, belt, take-up, effects), CVODE-integrated.
# The sparse direct solver needs SUNDIALS' KLU interface and SuiteSparse's KLU (both in Debian).
if(NOT TARGET SUNDIALS::sunlinsolklu_shared OR NOT TARGET SUNDIALS::sunmatrixsparse_shared)
  message(FATAL_ERROR "SUNDIALS was built without KLU (no SUNDIALS::sunlinsolklu_shared): the drive "
                      "train's sparse direct solver needs it: apt-get install libsundials-dev "
                      "libsuitesparse-dev")
endif()
find_path(KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse)
find_library(KLU_LIBRARY klu)
if(NOT KLU_INCLUDE_DIR OR NOT KLU_LIBRARY)
  message(FATAL_ERROR "SuiteSparse KLU (klu.h, libklu) not found: the drive train's sparse direct "
                      "solver needs it: apt-get install libsuitesparse-dev libsundials-dev")
endif()
file(GLOB_RECURSE DRIVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
add_library(elevsim_drive ${DRIVE_SOURCES})
target_include_directories(elevsim_drive PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/elevsim>
                                      
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${KLU_INCLUDE_DIR}
                                                 ${PROJECT_SOURCE_DIR}/dem/src/common)
# CVODES, not CVODE: same integrator and API (the energy flows are states, not quadratures: see
# ctx.c).
target_link_libraries(elevsim_drive PRIVATE SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
                                    SUNDIALS::sunlinsolband_shared SUNDIALS::sunmatrixband_shared
                                    SUNDIALS::sunlinsolklu_shared SUNDIALS::sunmatrixsparse_shared
                                    ${KLU_LIBRARY}
                                    PkgConfig::HDF5 PkgConfig::GSL
                                    PUBLIC ${MATH_LIB})
