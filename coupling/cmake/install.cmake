# Installation (`cmake --install <build> --prefix P`):
#   P/bin/elevsim
#   P/lib/libelevsim_{dem,drive,models,coupling}.a (.so with -DBUILD_SHARED_LIBS=ON)
#   P/include/elevsim/{dem,drive,mdl,cpl}/*.h     (#include <dem/dem.h> with -I P/include/elevsim)
#   P/share/elevsim/                              materials and machines (mdl/data.h)
#   P/lib/cmake/elevsim/                          find_package(elevsim): elevsim::dem, ::drive,
#                                                 ::models, ::coupling with their dependencies
#   P/lib/pkgconfig/elevsim.pc                    the same for pkg-config
#   P/share/man/man1/elevsim*.1                   a page per command, from its --help
#   P/share/bash-completion/completions/elevsim
# Both package files locate the tree from their own place, so P can be moved as a whole.
set(ELEVSIM_LIBS elevsim_dem elevsim_drive elevsim_models elevsim_coupling)
# -DELEVSIM_SHARED_LIBS=ON: the shared libraries as well, beside the static ones (the same
# sources compiled once more as position-independent code; libelevsim_dem.so next to .a),
# imported as elevsim::dem_shared, ... The static ones stay what `elevsim` and the tests link.
option(ELEVSIM_SHARED_LIBS "Also build and install the shared libraries" OFF)
set(ELEVSIM_ALL_LIBS ${ELEVSIM_LIBS})
if(ELEVSIM_SHARED_LIBS AND NOT BUILD_SHARED_LIBS)
  foreach(t ${ELEVSIM_LIBS})
    get_target_property(src ${t} SOURCES)
    get_target_property(dir ${t} SOURCE_DIR)
    set(abs)
    foreach(f ${src})
      if(IS_ABSOLUTE "${f}")
        list(APPEND abs "${f}")
      else()
        list(APPEND abs "${dir}/${f}")
      endif()
    endforeach()
    add_library(${t}_shared SHARED ${abs})
    foreach(prop INCLUDE_DIRECTORIES INTERFACE_INCLUDE_DIRECTORIES COMPILE_DEFINITIONS
                 COMPILE_OPTIONS)
      get_target_property(v ${t} ${prop})
      if(v)
        set_target_properties(${t}_shared PROPERTIES ${prop} "${v}")
      endif()
    endforeach()
    # the same dependencies, with the shared variants of elevsim's own libraries; a static
    # library's private ones ($<LINK_ONLY:..>) are the shared one's private ones
    get_target_property(libs ${t} LINK_LIBRARIES)
    get_target_property(ilibs ${t} INTERFACE_LINK_LIBRARIES)
    set(priv)
    set(pub)
    foreach(l ${libs})
      if(TARGET ${l}_shared AND l MATCHES "^elevsim_")
        set(l ${l}_shared)
      endif()
      list(APPEND priv ${l})
    endforeach()
    foreach(l ${ilibs})
      if(NOT l MATCHES "LINK_ONLY")
        if(TARGET ${l}_shared AND l MATCHES "^elevsim_")
          set(l ${l}_shared)
        endif()
        list(APPEND pub ${l})
      endif()
    endforeach()
    set_target_properties(${t}_shared PROPERTIES LINK_LIBRARIES "${priv}"
                          INTERFACE_LINK_LIBRARIES "${pub}" OUTPUT_NAME ${t}
                          POSITION_INDEPENDENT_CODE ON)
    list(APPEND ELEVSIM_ALL_LIBS ${t}_shared)
  endforeach()
endif()
foreach(t ${ELEVSIM_ALL_LIBS})
  string(REPLACE "elevsim_" "" short ${t})
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${short})
endforeach()
install(TARGETS ${ELEVSIM_ALL_LIBS} EXPORT elevsimTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/elevsim)
install(TARGETS elevsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(h dem/include/dem drive/include/drive models/include/mdl coupling/include/cpl)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/elevsim
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/elevsim)

include(CMakePackageConfigHelpers)
set(ELEVSIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/elevsim)
install(EXPORT elevsimTargets NAMESPACE elevsim:: DESTINATION ${ELEVSIM_CMAKE_DIR})
set(ELEVSIM_DATA_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/elevsim)
configure_package_config_file(${PROJECT_SOURCE_DIR}/coupling/cmake/elevsimConfig.cmake.in
  ${PROJECT_BINARY_DIR}/elevsimConfig.cmake INSTALL_DESTINATION ${ELEVSIM_CMAKE_DIR}
  PATH_VARS ELEVSIM_DATA_INSTALL_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/elevsimConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/elevsimConfig.cmake
              ${PROJECT_BINARY_DIR}/elevsimConfigVersion.cmake DESTINATION ${ELEVSIM_CMAKE_DIR})

# pkg-config: static libraries need every dependency on the link line, shared ones only
# their own names (the rest stays private)
set(PC_SUNDIALS "-lsundials_cvodes -lsundials_nvecserial -lsundials_sunlinsolband -lsundials_sunmatrixband -lsundials_sunlinsolklu -lsundials_sunmatrixsparse -lklu")
if(BUILD_SHARED_LIBS)
  set(PC_PRIVATE ".private")
  set(PC_LIBS "-Wl,-rpath,\${libdir}")
  set(PC_LIBS_PRIVATE "${PC_SUNDIALS}")
elseif(ELEVSIM_SHARED_LIBS)
  # both kinds installed: -l picks the shared ones, which then need their directory at run
  # time; the static dependencies stay on the line for a --static link
  set(PC_PRIVATE "")
  set(PC_LIBS "${PC_SUNDIALS} -Wl,-rpath,\${libdir}")
  set(PC_LIBS_PRIVATE "")
else()
  set(PC_PRIVATE "")
  set(PC_LIBS "${PC_SUNDIALS}")
  set(PC_LIBS_PRIVATE "")
endif()
configure_file(${PROJECT_SOURCE_DIR}/coupling/cmake/elevsim.pc.in ${PROJECT_BINARY_DIR}/elevsim.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/elevsim.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# man pages: one per command, written from the built binary's --help at build time
set(ELEVSIM_MAN_CMDS "" dem calibrate synth run drive sweep "sweep discharge" fill
    calibrate-material)
set(ELEVSIM_MAN_PAGES)
foreach(c IN LISTS ELEVSIM_MAN_CMDS)
  if(c STREQUAL "")
    set(page ${PROJECT_BINARY_DIR}/man/elevsim.1)
  else()
    string(REPLACE " " "-" n "${c}")
    set(page ${PROJECT_BINARY_DIR}/man/elevsim-${n}.1)
  endif()
  # detect_leaks=0: a sanitized build runs the same binary here, outside ctest's suppressions
  add_custom_command(OUTPUT ${page}
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
            ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:elevsim> "-DCMD=${c}" -DOUT=${page}
            -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/coupling/cmake/manpage.cmake
    DEPENDS elevsim ${PROJECT_SOURCE_DIR}/coupling/cmake/manpage.cmake VERBATIM)
  list(APPEND ELEVSIM_MAN_PAGES ${page})
endforeach()
add_custom_target(elevsim_man ALL DEPENDS ${ELEVSIM_MAN_PAGES})
install(FILES ${ELEVSIM_MAN_PAGES} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${PROJECT_SOURCE_DIR}/coupling/cmake/elevsim.bash
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME elevsim)
