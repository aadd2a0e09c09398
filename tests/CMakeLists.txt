# tests/: physics oracles (label physics), unit tests (unit), command-line
# contract (cli), image regression (image), long runs (long).
set(FX_TESTS_DIR ${CMAKE_CURRENT_SOURCE_DIR})
function(fx_test name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "SOURCES;ARGS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE fx_scen fx_flex fx_engine)
  target_include_directories(${name} PRIVATE ${FX_TESTS_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME ${name} COMMAND ${name} ${T_ARGS})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABEL}" TIMEOUT ${T_TIMEOUT})
endfunction()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_plot.c)
  fx_test(test_plot SOURCES test_plot.c LABEL unit)
endif()

foreach(dir tow image fidelity sweeper sweep)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
