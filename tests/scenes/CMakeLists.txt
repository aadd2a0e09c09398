# Scenes (docs/scenes.md): byte identity with the front-ends, the file's
# round trip and errors, conservation with every element kind, the new
# scenes' oracles, the generated key reference.
set(FX_SCENES ${CMAKE_SOURCE_DIR}/scenarios/scenes)
add_test(NAME scene_identity COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/identity.sh
         $<TARGET_FILE:flexode-run> $<TARGET_FILE:flexode-tow> ${FX_SCENES} 20)
set_tests_properties(scene_identity PROPERTIES LABELS cli TIMEOUT 600)

add_test(NAME scene_sweeper_identity COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweeper_identity.sh
         $<TARGET_FILE:flexode-run> $<TARGET_FILE:flexode-sweeper> ${FX_SCENES} 40)
set_tests_properties(scene_sweeper_identity PROPERTIES LABELS cli TIMEOUT 600)

add_test(NAME scene_errors COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/errors.sh $<TARGET_FILE:flexode-run> ${FX_SCENES}/sweeper.cfg)
set_tests_properties(scene_errors PROPERTIES LABELS cli TIMEOUT 300)
add_test(NAME scene_roundtrip COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/roundtrip.sh $<TARGET_FILE:flexode-run>
         ${FX_SCENES}/tow_case2.cfg tethers.main.ct=1558.123456789012 "ct = 1558.1234567890119;"
         ${FX_SCENES}/sweeper.cfg controllers.control.debris_speed=0.1234567891234567 "debris_speed = 0.1234567891234567;")
set_tests_properties(scene_roundtrip PROPERTIES LABELS cli TIMEOUT 300)

fx_test(test_scene_momentum SOURCES test_scene_momentum.c LABEL physics
        ARGS ${CMAKE_CURRENT_SOURCE_DIR}/all_kinds.cfg)

add_test(NAME scene_oracles COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/oracles.sh $<TARGET_FILE:flexode-run> ${FX_SCENES} ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(scene_oracles PROPERTIES LABELS physics TIMEOUT 300)

add_test(NAME scene_docs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.sh $<TARGET_FILE:flexode-run>
         ${CMAKE_SOURCE_DIR}/docs/scenes.md)
set_tests_properties(scene_docs PROPERTIES LABELS unit TIMEOUT 60)

add_test(NAME scene_net_catch COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/net_catch.sh $<TARGET_FILE:flexode-run>
         ${FX_SCENES}/net_catch.cfg)
set_tests_properties(scene_net_catch PROPERTIES LABELS physics TIMEOUT 120)

fx_test(test_scene_frame SOURCES test_scene_frame.c LABEL unit ARGS ${FX_SCENES}/net_catch.cfg)
fx_test(test_key_missing SOURCES test_key_missing.c LABEL unit)
fx_test(test_scene_solid SOURCES test_scene_solid.c LABEL unit)
fx_test(test_capsule SOURCES test_capsule.c LABEL physics)
add_test(NAME scene_channels COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/channels.sh $<TARGET_FILE:flexode-run>)
set_tests_properties(scene_channels PROPERTIES LABELS cli TIMEOUT 120)

fx_scale_timeouts()
