# tests/fuzz: libFuzzer harnesses (docs/robustness.md). Each harness is built
# twice: <name>_replay (any compiler, a main that runs the harness on files),
# which replays tests/fuzz/regress/<name>/ (every crash the fuzzers found,
# fixed) and the seeds in every build (label unit); and, with -DFX_FUZZ=ON and
# clang (build-fuzz/, `make test-fuzz`), <name> under libFuzzer + ASan + UBSan,
# run for FX_FUZZ_SECONDS each from a copy of its seeds (label fuzz).
set(FX_FUZZ_SECONDS 25 CACHE STRING "seconds per harness in the fuzz label")
set(FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(SRC ${PROJECT_SOURCE_DIR})

# harness -> libraries, seed directories
set(fuzz_config_LIBS fx_scen)
set(fuzz_config_SEEDS ${FUZZ_DIR}/seeds/config)
set(fuzz_spec_LIBS fx_sweep)
set(fuzz_spec_SEEDS ${SRC}/scenarios/sweeps ${FUZZ_DIR}/seeds/plan)
set(fuzz_expr_LIBS fx_sweep)
set(fuzz_expr_SEEDS ${FUZZ_DIR}/seeds/expr)
# libconfig 1.5 leaks on a file that ends inside a string (tests/lsan.supp):
# LeakSanitizer would stop and symbolize at every such input, 8x slower, so the
# two libconfig harnesses run without leak checks (the ASan suite replays their
# regression inputs with them).
set(fuzz_config_FLAGS -detect_leaks=0)
set(fuzz_spec_FLAGS -detect_leaks=0)
set(fuzz_png_LIBS fx_png)
set(fuzz_png_SEEDS ${FUZZ_DIR}/seeds/png)
# the scene reader: the shipped scenes, and --set lines (tests/fuzz/seeds/scene)
set(fuzz_scene_LIBS fx_engine)
set(fuzz_scene_SEEDS ${SRC}/scenarios/scenes ${FUZZ_DIR}/seeds/scene)
set(fuzz_scene_FLAGS -detect_leaks=0)

foreach(h fuzz_config fuzz_spec fuzz_expr fuzz_png fuzz_scene)
  add_executable(${h}_replay ${h}.c replay_main.c)
  target_link_libraries(${h}_replay PRIVATE ${${h}_LIBS})
  target_include_directories(${h}_replay PRIVATE ${FUZZ_DIR})
  file(MAKE_DIRECTORY ${FUZZ_DIR}/regress/${h})
  add_test(NAME ${h}_regress COMMAND ${h}_replay ${FUZZ_DIR}/regress/${h} ${${h}_SEEDS})
  set_tests_properties(${h}_regress PROPERTIES LABELS unit TIMEOUT 300)
  if(FX_FUZZ)
    add_executable(${h} ${h}.c)
    target_link_libraries(${h} PRIVATE ${${h}_LIBS})
    target_include_directories(${h} PRIVATE ${FUZZ_DIR})
    target_link_options(${h} PRIVATE -fsanitize=fuzzer)
    set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${h})
    set(copy_seeds "")
    foreach(sd ${${h}_SEEDS})
      string(APPEND copy_seeds "cp -r '${sd}/.' '${corpus}/' && ")
    endforeach()
    add_test(NAME ${h}_run COMMAND sh -c
      "mkdir -p '${corpus}' && ${copy_seeds}\
       LSAN_OPTIONS=suppressions=${SRC}/tests/lsan.supp exec '$<TARGET_FILE:${h}>' -max_total_time=${FX_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048 ${${h}_FLAGS} \
         -print_final_stats=1 -artifact_prefix='${CMAKE_CURRENT_BINARY_DIR}/${h}-' '${corpus}' '${FUZZ_DIR}/regress/${h}'")
    set_tests_properties(${h}_run PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
endforeach()
