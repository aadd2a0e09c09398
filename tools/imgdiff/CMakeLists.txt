# flexode-imgdiff: compares two PNGs (image regression, tests/image).
add_executable(flexode-imgdiff imgdiff.c)
target_link_libraries(flexode-imgdiff PRIVATE fx_png m)
