# tools/sweep: flexode-sweep, parameter sweeps and Monte Carlo of any scenario
# executable (docs/sweep.md). The library part is shared with the unit tests.
add_library(fx_sweep STATIC spec.c plan.c expr.c local.c slurm.c collect.c plots.c util.c)
target_include_directories(fx_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fx_sweep PUBLIC fx_engine) # the top CMakeLists adds engine/ before tools/
target_link_libraries(fx_sweep PUBLIC PkgConfig::LIBCONFIG PkgConfig::CJSON PkgConfig::GSL PkgConfig::CAIRO m)

add_executable(flexode-sweep main.c)
target_link_libraries(flexode-sweep PRIVATE fx_sweep)

# The tests live in tests/sweep; tests/CMakeLists.txt adds them when it exists.
if(NOT EXISTS ${PROJECT_SOURCE_DIR}/tests/CMakeLists.txt AND EXISTS ${PROJECT_SOURCE_DIR}/tests/sweep/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/sweep ${CMAKE_BINARY_DIR}/tests/sweep)
endif()
