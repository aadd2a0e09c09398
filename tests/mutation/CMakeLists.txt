# The mutation harness (docs/verification.md, "Mutants"): label `mutation`,
# not part of `make test` (it rebuilds a scratch copy ~40 times: ~15 min on 2
# cores); `make test-mutation` runs it, .ci/run calls that. Not in the
# sanitizer builds (it builds its own RelWithDebInfo copy).
if(NOT FX_SANITIZE)
  add_test(NAME mutation COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh --work ${CMAKE_BINARY_DIR}/mutation-work)
  set_tests_properties(mutation PROPERTIES LABELS mutation TIMEOUT 2400)
endif()
