# The tow's oracles (docs/model.md §1-2) and its command-line contract.
fx_test(test_modal SOURCES test_modal.c LABEL physics)
fx_test(test_conservation SOURCES test_conservation.c LABEL physics)
fx_test(test_tow_cases SOURCES test_tow_cases.c LABEL physics)
fx_test(test_tow_energy SOURCES test_tow_energy.c LABEL physics)
add_test(NAME tow_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:flexode-tow>)
set_tests_properties(tow_cli PROPERTIES LABELS cli TIMEOUT 300)

fx_scale_timeouts()
