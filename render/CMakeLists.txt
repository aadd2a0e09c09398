# render/: OSMesa frames of a world (reads a world, never steps it).
file(GLOB FX_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(fx_render STATIC ${FX_RENDER_SOURCES})
target_include_directories(fx_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fx_render PUBLIC fx_engine)
