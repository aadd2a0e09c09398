# Thrust shaping (docs/shaping.md): the designs' closed forms, the residual
# vibration of shaped steps on a two-mass spring and on the tow, the
# sensitivity curves, and flexode-tow's shaper keys.
fx_test(test_shaper SOURCES test_shaper.c LABEL physics TIMEOUT 300)
add_test(NAME shaper_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shaper_cli.sh $<TARGET_FILE:flexode-tow>)
set_tests_properties(shaper_cli PROPERTIES LABELS cli TIMEOUT 300)
fx_scale_timeouts()
