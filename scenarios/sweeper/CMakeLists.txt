# scenarios/sweeper/: flexode-sweeper (seed 001, docs/model.md §5) and flexode-mission.
add_library(fx_sweeper STATIC sweeper_model.c control.c sweeper_out.c sweeper_scene.c) # orbit.c: in fx_scen
target_include_directories(fx_sweeper PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fx_sweeper PUBLIC fx_scen)

add_executable(flexode-sweeper sweeper_main.c)
target_link_libraries(flexode-sweeper PRIVATE fx_sweeper)
# flexode-run has the sweeper controller (scenarios/scenes/sweeper.cfg)
target_link_libraries(flexode-run PRIVATE fx_sweeper)

add_library(fx_mission STATIC mission.c)
target_include_directories(fx_mission PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fx_mission PUBLIC fx_engine)
add_executable(flexode-mission mission_main.c)
target_link_libraries(flexode-mission PRIVATE fx_mission)
