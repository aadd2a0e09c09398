# Tether oracles (docs/model.md §3): frequencies, conservation, slack, the
# lumped -> spring limit and modal vs lumped agreement.
set(FID_SPECTRUM ${PROJECT_SOURCE_DIR}/scenarios/fidelity/spectrum.c)
fx_test(test_tether_freq SOURCES test_tether_freq.c LABEL physics)
target_include_directories(test_tether_freq PRIVATE ${PROJECT_SOURCE_DIR}/tests)
fx_test(test_tether_conservation SOURCES test_tether_conservation.c LABEL physics)
fx_test(test_tether_slack SOURCES test_tether_slack.c LABEL physics)
fx_test(test_tether_genalpha SOURCES test_tether_genalpha.c LABEL physics)
fx_test(test_tether_tow SOURCES test_tether_tow.c LABEL physics)
fx_test(test_tether_limits SOURCES test_tether_limits.c ${FID_SPECTRUM} LABEL physics)
target_include_directories(test_tether_limits PRIVATE ${PROJECT_SOURCE_DIR}/scenarios/fidelity)
add_test(NAME fidelity_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:flexode-fidelity>)
set_tests_properties(fidelity_cli PROPERTIES LABELS cli TIMEOUT 300)
add_test(NAME fidelity_same_world COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/same_world.sh $<TARGET_FILE:flexode-fidelity>
         $<TARGET_FILE:flexode-tow>)
set_tests_properties(fidelity_same_world PROPERTIES LABELS cli TIMEOUT 300)

fx_scale_timeouts()
