# render/: OSMesa frames of a world (reads a world, never steps it).
# PNG in and out is engine/png_io.c (fx_engine: the plots use it too); fx_png
# is the name the tools (flexode-imgdiff) and tests link for it, without GL.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
pkg_check_modules(WEBP REQUIRED IMPORTED_TARGET libwebp libwebpmux)
find_package(Threads REQUIRED)

add_library(fx_png INTERFACE)
target_link_libraries(fx_png INTERFACE fx_engine)

file(GLOB FX_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(fx_render STATIC ${FX_RENDER_SOURCES})
target_include_directories(fx_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fx_render PUBLIC fx_png fx_engine PkgConfig::OSMESA PkgConfig::FREETYPE PkgConfig::WEBP Threads::Threads m)
# The box filter is a byte loop that GCC vectorizes only at -O3 (4x faster
# than -O2 at 640x480, aa 2; bench/render). Later flags win, so this holds in
# every build type.
set_source_files_properties(downsample.c PROPERTIES COMPILE_OPTIONS "-O3")
