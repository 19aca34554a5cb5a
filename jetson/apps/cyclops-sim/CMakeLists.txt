find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
# `serve`'s parts: the truck processes' endpoints (served_platoon.hpp).
add_library(cyclops_sim_serve STATIC served_platoon.cpp frame_server.cpp world_scan_source.cpp)
target_include_directories(cyclops_sim_serve PUBLIC .)
target_link_libraries(cyclops_sim_serve PUBLIC cyclops_sim_runner cyclops_platoon
  cyclops_rplidar_emulator cyclops_pty_link)
cyclops_set_warnings(cyclops_sim_serve)

add_executable(cyclops-sim main.cpp progress.cpp sweep_command.cpp live_platoon.cpp
  run_viewers.cpp)
target_link_libraries(cyclops-sim PRIVATE cyclops_sim_serve cyclops_sim_runner cyclops_platoon
  cyclops_mcap cyclops_foxglove_ws CLI11::CLI11 Threads::Threads opencv_imgproc opencv_imgcodecs)
# Where `cyclops-sim list` looks when not told: the scenarios shipped in this tree.
target_compile_definitions(cyclops-sim PRIVATE
  CYCLOPS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/config/scenarios")
cyclops_set_warnings(cyclops-sim)

if(BUILD_TESTING)
  cyclops_add_gtest(sim_serve_test
    SOURCES test/served_parts_test.cpp
    LIBS cyclops_sim_serve cyclops_camera
    LABELS unit)
endif()
