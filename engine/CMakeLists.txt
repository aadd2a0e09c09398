# engine/: world, bodies, thrusters, step loop, configuration, recorders, plots.
set(FX_ENGINE_SOURCES fx.c world.c shaper.c config.c cli.c record.c run.c vtk.c numfmt.c)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/plot.c)
  list(APPEND FX_ENGINE_SOURCES plot.c)
endif()
add_library(fx_engine STATIC ${FX_ENGINE_SOURCES})
target_include_directories(fx_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(fx_engine PRIVATE ${PROJECT_SOURCE_DIR}/flex) # vtk.c reads fx_tether fields
target_link_libraries(fx_engine PUBLIC PkgConfig::ODE PkgConfig::CCD PkgConfig::LIBCONFIG
                      PkgConfig::CJSON PkgConfig::CAIRO m)
