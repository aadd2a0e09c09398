# Issue 3's free-tether benchmark: lumped tether vs the typical ODE-body chain.
add_executable(bench-tether bench_tether.c)
target_link_libraries(bench-tether PRIVATE fx_scen fx_flex fx_engine)
