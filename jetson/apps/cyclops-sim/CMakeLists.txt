find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# `serve`'s parts: the truck processes' endpoints (served_platoon.hpp).
add_library(cyclops_sim_serve STATIC served_platoon.cpp frame_server.cpp world_scan_source.cpp)
target_include_directories(cyclops_sim_serve PUBLIC .)
target_link_libraries(cyclops_sim_serve PUBLIC cyclops_sim_runner cyclops_platoon
  cyclops_rplidar_emulator cyclops_pty_link)
cyclops_set_warnings(cyclops_sim_serve)

add_executable(cyclops-sim main.cpp progress.cpp sweep_command.cpp live_platoon.cpp)
target_link_libraries(cyclops-sim PRIVATE cyclops_sim_serve cyclops_sim_runner cyclops_platoon
  CLI11::CLI11 Threads::Threads)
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
