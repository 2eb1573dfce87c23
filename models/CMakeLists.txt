# models/: file formats (YAML via libyaml), machine and material descriptions, the measurement loop.
file(GLOB_RECURSE MDL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
add_library(elevsim_models ${MDL_SOURCES})
target_include_directories(elevsim_models PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/elevsim>
                                      
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/dem/src/common)
target_link_libraries(elevsim_models PUBLIC elevsim_dem elevsim_drive
                                     PRIVATE PkgConfig::YAML PkgConfig::GSL ${MATH_LIB})
# Where the shipped data files (materials, machines) live when neither ELEVSIM_DATA nor the
# command says (mdl/data.h): the sources' copy in a build tree, else the installed one.
target_compile_definitions(elevsim_models PRIVATE
  ELEVSIM_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  ELEVSIM_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/elevsim")
