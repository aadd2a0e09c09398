# tools/sweep: flexode-sweep, parameter sweeps and Monte Carlo of any scenario
# executable (docs/sweep.md). The library part is shared with the unit tests.
add_library(fx_sweep STATIC spec.c plan.c expr.c local.c slurm.c collect.c plots.c util.c)
target_include_directories(fx_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET fx_engine)
  target_link_libraries(fx_sweep PUBLIC fx_engine)
else() # before engine/ has its target: the three files the sweep needs
  target_sources(fx_sweep PRIVATE ${PROJECT_SOURCE_DIR}/engine/fx.c ${PROJECT_SOURCE_DIR}/engine/plot.c
                 ${PROJECT_SOURCE_DIR}/engine/numfmt.c)
  target_include_directories(fx_sweep PUBLIC ${PROJECT_SOURCE_DIR}/engine)
endif()
target_link_libraries(fx_sweep PUBLIC PkgConfig::LIBCONFIG PkgConfig::CJSON PkgConfig::GSL PkgConfig::CAIRO m)

add_executable(flexode-sweep main.c)
target_link_libraries(flexode-sweep PRIVATE fx_sweep)

# The tests live in tests/sweep; tests/CMakeLists.txt adds them when it exists.
if(NOT EXISTS ${PROJECT_SOURCE_DIR}/tests/CMakeLists.txt AND EXISTS ${PROJECT_SOURCE_DIR}/tests/sweep/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/sweep ${CMAKE_BINARY_DIR}/tests/sweep)
endif()
