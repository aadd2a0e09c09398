# tests/image/: image regression (label image). Golden frames of the tow are
# re-rendered and compared with flexode-imgdiff; negative controls must fail
# the comparison; frames must be byte-identical run to run.
add_executable(render_tow_shots render_tow_shots.c)
target_link_libraries(render_tow_shots PRIVATE fx_scen fx_render fx_flex fx_engine)

set(IMG_TEST ${CMAKE_CURRENT_SOURCE_DIR}/image_test.sh)
set(IMG_ARGS ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/out)
foreach(g tow_t0 tow_deflect tow_broken tow_auto tow_lumped sweeper_burn)
  add_test(NAME image_${g} COMMAND bash ${IMG_TEST} compare ${IMG_ARGS} ${g})
endforeach()
add_test(NAME image_neg_camera COMMAND bash ${IMG_TEST} neg-camera ${IMG_ARGS} tow_deflect)
add_test(NAME image_neg_deflect COMMAND bash ${IMG_TEST} neg-deflect ${IMG_ARGS} tow_deflect)
add_test(NAME image_determinism COMMAND bash ${IMG_TEST} determinism ${IMG_ARGS})
add_test(NAME image_imgdiff_cli COMMAND bash ${IMG_TEST} imgdiff-cli ${IMG_ARGS})
get_property(IMG_TESTS DIRECTORY PROPERTY TESTS)
set_tests_properties(${IMG_TESTS} PROPERTIES LABELS image TIMEOUT 120)

add_executable(test_render_pose test_render_pose.c)
target_link_libraries(test_render_pose PRIVATE fx_render fx_engine)
target_include_directories(test_render_pose PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_test(NAME test_render_pose COMMAND test_render_pose)
set_tests_properties(test_render_pose PROPERTIES LABELS image TIMEOUT 60)

# a generic scene's frame body drawn as its bars (net_catch.cfg, no controller)
add_executable(test_render_frame test_render_frame.c)
target_link_libraries(test_render_frame PRIVATE fx_scen fx_render fx_flex fx_engine)
target_include_directories(test_render_frame PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_test(NAME test_render_frame COMMAND test_render_frame ${PROJECT_SOURCE_DIR}/scenarios/scenes/net_catch.cfg)
set_tests_properties(test_render_frame PROPERTIES LABELS image TIMEOUT 60)

# multisampling (the bench's msaa frame) antialiases edges like aa 2, text untouched
add_executable(test_render_msaa test_render_msaa.c)
target_link_libraries(test_render_msaa PRIVATE fx_render fx_engine)
target_include_directories(test_render_msaa PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_test(NAME test_render_msaa COMMAND test_render_msaa)
set_tests_properties(test_render_msaa PROPERTIES LABELS image TIMEOUT 60)

fx_scale_timeouts()
