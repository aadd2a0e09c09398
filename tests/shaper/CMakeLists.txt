# Thrust shaping (docs/shaping.md): the designs' closed forms, the residual
# vibration of shaped steps on a two-mass spring and on the tow, the
# sensitivity curves, and flexode-tow's shaper keys.
fx_test(test_shaper SOURCES test_shaper.c LABEL physics TIMEOUT 300)
add_test(NAME shaper_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shaper_cli.sh $<TARGET_FILE:flexode-tow> $<TARGET_FILE:flexode-sweeper>)
set_tests_properties(shaper_cli PROPERTIES LABELS cli TIMEOUT 300)
# tests/sweep defines the fake scenario (later in the alphabetical order: a
# generator expression resolves it at generate time)
if(EXISTS ${FX_TESTS_DIR}/sweep/CMakeLists.txt)
  add_test(NAME sweep_curves COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_curves.sh
           $<TARGET_FILE:flexode-sweep> $<TARGET_FILE:sweep_fake_scenario>)
  set_tests_properties(sweep_curves PROPERTIES LABELS "sweep;image" TIMEOUT 120)
endif()
fx_scale_timeouts()
