# tests/campaign/: flexode-campaign (issue 13). Oracles in docs/campaign.md.
fx_test(test_camp_unit SOURCES test_campaign_unit.c LABEL unit)
target_link_libraries(test_camp_unit PRIVATE fx_campaign)
add_executable(test_camp_runs test_campaign.c)
target_link_libraries(test_camp_runs PRIVATE fx_engine)
target_include_directories(test_camp_runs PRIVATE ${FX_TESTS_DIR})
foreach(mode fuel momentum stop)
  add_test(NAME test_camp_${mode} COMMAND test_camp_runs $<TARGET_FILE:flexode-campaign> ${CMAKE_CURRENT_BINARY_DIR}/work_${mode} ${mode})
  set_tests_properties(test_camp_${mode} PROPERTIES LABELS physics TIMEOUT 300)
endforeach()
add_test(NAME test_camp_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:flexode-campaign> $<TARGET_FILE:flexode-sweeper>)
set_tests_properties(test_camp_cli PROPERTIES LABELS cli TIMEOUT 300)

fx_scale_timeouts()
