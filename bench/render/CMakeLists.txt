# bench/render: ms per frame by stage, and PNG encoder settings (never a test).
add_executable(bench-render bench_render.c)
target_link_libraries(bench-render PRIVATE fx_scen fx_render fx_flex fx_engine)
# issue 10 goal 3: flexode's frames against a plain OSMesa floor, in one process
add_executable(bench-render-floor bench_render_floor.c)
target_link_libraries(bench-render-floor PRIVATE fx_scen fx_render fx_flex fx_engine)
