# Command-line tools beside the scenarios: each in its own folder.
foreach(dir sweep imgdiff)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
