# scenarios/campaign/: flexode-campaign (issue 13), the sweeper over a list of debris.
add_library(fx_campaign STATIC campaign.c campaign_run.c campaign_out.c)
target_include_directories(fx_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fx_campaign PUBLIC fx_sweeper fx_mission)

add_executable(flexode-campaign campaign_main.c)
target_link_libraries(flexode-campaign PRIVATE fx_campaign)
