add_executable(bench-sweeper bench_sweeper.c)
target_link_libraries(bench-sweeper PRIVATE fx_sweeper)
