# engine/: the application layer on top of libflexode (flex/CMakeLists.txt
# builds the core from engine/fx.c, world.c, shaper.c and flex/): command
# line, configuration files, the run loop, recorders, plots, ParaView output, scenes
# (scene.c: the scene's key tables and checks, scene_file.c reads and writes it;
# app/scene_build.c builds the world from it).
# png_io.c: the PNG writer and reader (libpng) of the plots, the frames and
# the tools (flexode-imgdiff); no GL.
set(FX_APP_SOURCES config.c cli.c record.c run.c vtk.c numfmt.c scene.c scene_file.c png_io.c)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/plot.c)
  list(APPEND FX_APP_SOURCES plot.c)
endif()
add_library(fx_engine STATIC ${FX_APP_SOURCES})
set_target_properties(fx_engine PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(fx_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fx_engine PUBLIC flexode_static PkgConfig::CCD PkgConfig::LIBCONFIG
                      PkgConfig::CJSON PkgConfig::CAIRO PkgConfig::LIBPNG m)
# scene.c takes the render.* key rows (a macro of render/render.h) for the scene's render section
target_include_directories(fx_engine PRIVATE ${CMAKE_SOURCE_DIR}/render)
