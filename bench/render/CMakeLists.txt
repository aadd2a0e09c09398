# bench/render: ms per frame by stage, and PNG encoder settings (never a test).
add_executable(bench-render bench_render.c)
target_link_libraries(bench-render PRIVATE fx_scen fx_render fx_flex fx_engine)
