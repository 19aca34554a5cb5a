find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
add_executable(cyclops-truck main.cpp truck_config.cpp rplidar_source.cpp truck_devices.cpp
  replay_command.cpp event_log.cpp)
target_link_libraries(cyclops-truck PRIVATE cyclops_truck_program cyclops_truck_perception
  cyclops_truck_stack cyclops_rplidar cyclops_platoon
  cyclops_camera cyclops_serial cyclops_common CLI11::CLI11 spdlog::spdlog)
cyclops_set_warnings(cyclops-truck)
