# flexode-fidelity: one tow (or the free tether) with every tether model.
add_library(fx_fid STATIC fid_run.c fid_report.c spectrum.c)
target_include_directories(fx_fid PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fx_fid PUBLIC fx_scen)

add_executable(flexode-fidelity fid_main.c)
target_link_libraries(flexode-fidelity PRIVATE fx_fid)
