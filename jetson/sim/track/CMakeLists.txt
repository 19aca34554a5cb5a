add_library(cyclops_sim_track STATIC src/road.cpp src/track.cpp)
target_include_directories(cyclops_sim_track PUBLIC include)
target_link_libraries(cyclops_sim_track PUBLIC cyclops_common)
cyclops_set_warnings(cyclops_sim_track)

# The track drawn for the viewers (the simulator's runs, the centre's map).
add_library(cyclops_sim_track_scene STATIC src/track_scene.cpp)
target_link_libraries(cyclops_sim_track_scene PUBLIC cyclops_sim_track cyclops_viewer_channels)
cyclops_set_warnings(cyclops_sim_track_scene)

if(BUILD_TESTING)
  cyclops_add_gtest(sim_track_test
    SOURCES test/track_test.cpp
    LIBS cyclops_sim_track
    LABELS unit)
  target_compile_definitions(sim_track_test PRIVATE
    CYCLOPS_TRACK_DIR="${CMAKE_SOURCE_DIR}/config/tracks")
endif()
