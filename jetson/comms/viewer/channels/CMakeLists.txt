# The channels Cyclops gives the field's viewers: Foxglove's well-known types (transforms, the
# 3D scene, lidar scans, camera images) and its own (truck states, events, the centre's command
# and view), each with its schema and a JSON encoder. The simulator's run files and the live
# servers use the same ones, so that a layout made for one opens the other.
find_package(nlohmann_json REQUIRED)
add_library(cyclops_viewer_channels STATIC
  src/foxglove_messages.cpp src/platoon_channels.cpp src/base64.cpp)
target_include_directories(cyclops_viewer_channels PUBLIC include)
target_link_libraries(cyclops_viewer_channels
  PUBLIC cyclops_viewer_sink cyclops_interfaces PRIVATE nlohmann_json::nlohmann_json)
cyclops_set_warnings(cyclops_viewer_channels)

if(BUILD_TESTING)
  cyclops_add_gtest(viewer_channels_test
    SOURCES test/channels_test.cpp
    LIBS cyclops_viewer_channels nlohmann_json::nlohmann_json
    LABELS unit)
endif()
