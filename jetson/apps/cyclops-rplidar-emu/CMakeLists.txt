# An emulated RPLidar A3 on a pty: the drivers' emulated device, serving a CSV recording or a
# box scene cast by the simulator's lidar ray caster.
find_package(CLI11 REQUIRED)
add_executable(cyclops-rplidar-emu main.cpp box_scene.cpp)
target_link_libraries(cyclops-rplidar-emu PRIVATE cyclops_rplidar_emulator cyclops_pty_link
  cyclops_sim_sensors CLI11::CLI11)
cyclops_set_warnings(cyclops-rplidar-emu)

if(BUILD_TESTING)
  target_compile_definitions(rplidar_emulator_test PRIVATE
    CYCLOPS_RPLIDAR_EMU="$<TARGET_FILE:cyclops-rplidar-emu>")
  add_dependencies(rplidar_emulator_test cyclops-rplidar-emu)
endif()
