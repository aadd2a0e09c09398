# bench/: benchmarks (never part of the test pass/fail). Each folder builds its
# programs; bench/run.sh runs them all and prints the tables for the README.
foreach(dir tow render tether sweeper sweep numfmt)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
