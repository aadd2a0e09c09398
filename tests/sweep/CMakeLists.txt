# tests/sweep: flexode-sweep (issue 6). Label sweep; the Slurm cluster test also
# has label slurm; the tow safety-map test (label physics too) needs flexode-tow.
# Each shell test prints "N passed, M failed" and names its oracle in a comment.
add_executable(sweep_fake_scenario fake_scenario.c)
target_link_libraries(sweep_fake_scenario PRIVATE PkgConfig::LIBCONFIG m)
set_target_properties(sweep_fake_scenario PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

add_executable(test_sweep_unit test_sweep_unit.c)
target_link_libraries(test_sweep_unit PRIVATE fx_sweep)
target_include_directories(test_sweep_unit PRIVATE ${PROJECT_SOURCE_DIR}/tests)
set_target_properties(test_sweep_unit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME sweep_unit COMMAND test_sweep_unit)
set_tests_properties(sweep_unit PROPERTIES LABELS "sweep;unit" TIMEOUT 60)

set(SW_ARGS $<TARGET_FILE:flexode-sweep> $<TARGET_FILE:sweep_fake_scenario>)
foreach(t grid resume failing montecarlo spec_errors large)
  add_test(NAME sweep_${t}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_${t}.sh ${SW_ARGS} ${CMAKE_CURRENT_BINARY_DIR}/work_${t})
  set_tests_properties(sweep_${t} PROPERTIES LABELS "sweep" TIMEOUT 180 SKIP_RETURN_CODE 77)
endforeach()

# Physics: needs the real tow. Without the flexode-tow target the test still
# exists and reports SKIP, so a missing scenario is visible, not silent.
if(TARGET flexode-tow)
  set(SW_TOW $<TARGET_FILE:flexode-tow>)
else()
  set(SW_TOW ${CMAKE_BINARY_DIR}/bin/flexode-tow)
endif()
add_test(NAME sweep_physics_map
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_physics_map.sh ${SW_ARGS} ${CMAKE_CURRENT_BINARY_DIR}/work_physics_map ${SW_TOW})
set_tests_properties(sweep_physics_map PROPERTIES LABELS "sweep;physics" TIMEOUT 600 SKIP_RETURN_CODE 77)

# A real single-node Slurm cluster (munged, slurmctld, slurmd) started and
# stopped by the test itself with tools/slurm/.
add_test(NAME sweep_slurm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm.sh ${SW_ARGS} ${CMAKE_CURRENT_BINARY_DIR}/work_slurm
                 ${PROJECT_SOURCE_DIR}/tools)
set_tests_properties(sweep_slurm PROPERTIES LABELS "sweep;slurm" TIMEOUT 600 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)

fx_scale_timeouts()
