# The installed tree works for a user: install, move, build examples/c-api against it.
add_test(NAME package.install_then_build_c_api_with_cmake_and_pkg_config
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install_build.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/install)
set_tests_properties(package.install_then_build_c_api_with_cmake_and_pkg_config PROPERTIES
  LABELS package TIMEOUT 300)
if(ELEVSIM_SANITIZE)
  # the example links the installed libraries without the sanitizer runtime
  set_tests_properties(package.install_then_build_c_api_with_cmake_and_pkg_config PROPERTIES
    LABELS "package;nosan")
endif()
