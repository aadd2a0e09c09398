# bench-numfmt: engine/numfmt.c's fx_fmt_double against the two formatters
# before it (tests/numfmt_ref.h, bench/numfmt/numfmt_prev.h) and glibc's
# %.17g, ns per value, interleaved.
add_executable(bench-numfmt bench_numfmt.c)
target_include_directories(bench-numfmt PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(bench-numfmt PRIVATE fx_engine m)
