# The independent reference model of the tow (docs/verification.md): its own
# executable, GSL and libm only — it must not link fx_flex or fx_engine.
add_executable(tow_ref tow_ref.c)
target_link_libraries(tow_ref PRIVATE PkgConfig::GSL m)
# flexode-tow cases 1-3 (panels unbreakable) at h = 2 ms and 1 ms against the
# reference over 0-100 s; ~10 s in all, so it runs in `make test` too.
add_test(NAME tow_reference COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reference_test.sh
         $<TARGET_FILE:flexode-tow> $<TARGET_FILE:tow_ref>)
set_tests_properties(tow_reference PROPERTIES LABELS "physics;reference" TIMEOUT 300)

fx_scale_timeouts()
