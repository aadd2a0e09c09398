# scenarios/: one executable per scenario family, plus the scene builders they share.
# app/: the scene builder, the generic recorder and the skeleton every main runs.
set(FX_APP_DIR ${CMAKE_SOURCE_DIR}/app)
# (sweeper/orbit.c is here: a scene's LVLH frame uses it, as the sweeper does)
add_library(fx_scen STATIC series.c tow_model.c tow_out.c sweeper/orbit.c
            ${FX_APP_DIR}/scene_build.c ${FX_APP_DIR}/scene_out.c ${FX_APP_DIR}/app.c)
target_include_directories(fx_scen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${FX_APP_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/sweeper)
target_link_libraries(fx_scen PUBLIC fx_flex fx_render fx_engine)

add_executable(flexode-tow tow_main.c)
target_link_libraries(flexode-tow PRIVATE fx_scen)

add_executable(flexode-run ${FX_APP_DIR}/run_main.c)
target_link_libraries(flexode-run PRIVATE fx_scen)
# the skeleton of a study that runs several worlds (flexode-fidelity)
target_sources(fx_scen PRIVATE ${FX_APP_DIR}/app_study.c)

foreach(extra fidelity sweeper campaign)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${extra}/CMakeLists.txt)
    add_subdirectory(${extra})
  endif()
endforeach()
