# coupling/: the co-simulation loop and the `elevsim` command.
file(GLOB CPL_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/lib/*.c)
if(CPL_LIB_SOURCES)
  add_library(elevsim_coupling ${CPL_LIB_SOURCES})
else()
  add_library(elevsim_coupling INTERFACE)
endif()
if(CPL_LIB_SOURCES)
  target_include_directories(elevsim_coupling PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/elevsim>
                                              PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/dem/src/common)
  target_link_libraries(elevsim_coupling PUBLIC elevsim_models elevsim_dem elevsim_drive
                                         PRIVATE PkgConfig::HDF5 PkgConfig::GSL PkgConfig::PLPLOT)
else()
  target_include_directories(elevsim_coupling INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(elevsim_coupling INTERFACE elevsim_models elevsim_dem elevsim_drive)
endif()

file(GLOB CPL_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cmd/*.c)
add_executable(elevsim ${CPL_CMD_SOURCES})
target_include_directories(elevsim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/cmd ${PROJECT_BINARY_DIR}
                                   ${PROJECT_SOURCE_DIR}/dem/src/common)
add_dependencies(elevsim elevsim_version)
target_link_libraries(elevsim PRIVATE elevsim_coupling elevsim_models elevsim_dem elevsim_drive
                              PkgConfig::GSL PkgConfig::PLPLOT ${MATH_LIB})
set_target_properties(elevsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
