# scenarios/: one executable per scenario family, plus the scene builders they share.
add_library(fx_scen STATIC series.c tow_model.c tow_out.c)
target_include_directories(fx_scen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fx_scen PUBLIC fx_flex fx_render fx_engine)

add_executable(flexode-tow tow_main.c)
target_link_libraries(flexode-tow PRIVATE fx_scen)

foreach(extra fidelity sweeper campaign)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${extra}/CMakeLists.txt)
    add_subdirectory(${extra})
  endif()
endforeach()
