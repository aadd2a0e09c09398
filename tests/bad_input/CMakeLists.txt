# tests/bad_input: the bad-input contract over every executable (exit 2, one
# stderr line naming the option or key, the value and the reason, nothing
# created) and the fault cases (full disk, SIGTERM, reruns; docs/robustness.md).
set(BI_BINS $<TARGET_FILE:flexode-tow> $<TARGET_FILE:flexode-sweeper> $<TARGET_FILE:flexode-fidelity>
            $<TARGET_FILE:flexode-mission> $<TARGET_FILE:flexode-sweep> $<TARGET_FILE:flexode-imgdiff>)
add_test(NAME bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh ${BI_BINS})
set_tests_properties(bad_input PROPERTIES LABELS cli TIMEOUT 600)
add_test(NAME fault_cases COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/faults.sh ${BI_BINS})
set_tests_properties(fault_cases PROPERTIES LABELS "cli;tsan" TIMEOUT 900)
fx_test(test_nonfinite SOURCES test_nonfinite.c LABEL unit)
fx_scale_timeouts()
