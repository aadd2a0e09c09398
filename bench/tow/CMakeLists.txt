add_executable(bench-tow bench_tow.c)
target_link_libraries(bench-tow PRIVATE fx_scen)
