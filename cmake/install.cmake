# cmake/install.cmake — `cmake --install build --prefix P` (included last by
# CMakeLists.txt): libflexode (shared + static), its headers under
# include/flexode/, flexode.pc, the CMake package, the executables, the shipped
# sweep specs, scenes and campaign files, man pages (help2man, from --help) and bash completion
# (options from --help, --set keys from --help-keys).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# ---- the core library and its package files ----
foreach(t flexode flexode_static)
  target_include_directories(${t} INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endforeach()
install(TARGETS flexode flexode_static EXPORT flexodeTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
# the public headers: include/flexode/ in the tree and installed
set(FX_PUBLIC_HEADERS fx.h world.h shaper.h flex.h contact.h membrane.h)
list(TRANSFORM FX_PUBLIC_HEADERS PREPEND ${PROJECT_SOURCE_DIR}/include/flexode/)
install(FILES ${FX_PUBLIC_HEADERS} ${PROJECT_SOURCE_DIR}/include/flexode/flexode.h ${FX_GEN_INCLUDE}/flexode/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flexode)
configure_file(${PROJECT_SOURCE_DIR}/cmake/flexode.pc.in ${CMAKE_BINARY_DIR}/flexode.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/flexode.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
set(FX_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/flexode)
install(EXPORT flexodeTargets NAMESPACE flexode:: DESTINATION ${FX_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/flexodeConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/flexodeConfig.cmake INSTALL_DESTINATION ${FX_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/flexodeConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/flexodeConfig.cmake ${CMAKE_BINARY_DIR}/flexodeConfigVersion.cmake
        DESTINATION ${FX_CMAKE_DIR})

# ---- executables: every flexode-* target of the tree ----
function(fx_collect_exes dir out)
  get_property(ts DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  set(found "")
  foreach(t ${ts})
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "EXECUTABLE" AND t MATCHES "^flexode-")
      list(APPEND found ${t})
    endif()
  endforeach()
  get_property(subs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(s ${subs})
    fx_collect_exes(${s} sub)
    list(APPEND found ${sub})
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()
fx_collect_exes(${PROJECT_SOURCE_DIR} FX_EXES)
list(SORT FX_EXES)
install(TARGETS ${FX_EXES} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# ---- data: sweep specs, scenes, campaign files ----
foreach(d sweeps scenes campaigns)
  if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/${d})
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/${d} DESTINATION ${CMAKE_INSTALL_DATADIR}/flexode)
  endif()
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${PROJECT_SOURCE_DIR}/docs/api.md ${PROJECT_SOURCE_DIR}/docs/model.md DESTINATION ${CMAKE_INSTALL_DOCDIR} OPTIONAL)

# ---- man pages and bash completion, generated at install from the installed programs ----
find_program(FX_HELP2MAN help2man)
foreach(e ${FX_EXES})
  install(CODE "
    set(fx_exe \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/${e}\")
    set(fx_man \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_MANDIR}/man1\")
    set(fx_comp \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/bash-completion/completions\")
    file(MAKE_DIRECTORY \${fx_man} \${fx_comp})
    if(EXISTS \"${FX_HELP2MAN}\")
      execute_process(COMMAND ${FX_HELP2MAN} --no-info --no-discard-stderr --section 1
                              --source \"flexode ${PROJECT_VERSION}\" --output \${fx_man}/${e}.1 \${fx_exe}
                      RESULT_VARIABLE rc)
      if(rc)
        message(FATAL_ERROR \"help2man ${e}: \${rc}\")
      endif()
      message(STATUS \"Installing: \${fx_man}/${e}.1\")
    else()
      message(WARNING \"help2man not found: no man page for ${e}\")
    endif()
    execute_process(COMMAND bash ${PROJECT_SOURCE_DIR}/tools/completion.sh \${fx_exe} ${e}
                    OUTPUT_FILE \${fx_comp}/${e} RESULT_VARIABLE rc)
    if(rc)
      message(FATAL_ERROR \"completion for ${e}: \${rc}\")
    endif()
    message(STATUS \"Installing: \${fx_comp}/${e}\")
  ")
endforeach()
