# An emulated RPLidar A3 on a pty: the drivers' emulated device, serving a CSV recording or a
# box scene cast by the simulator's lidar ray caster.
find_package(CLI11 REQUIRED)
add_executable(cyclops-rplidar-emu main.cpp box_scene.cpp)
target_link_libraries(cyclops-rplidar-emu PRIVATE cyclops_rplidar_emulator cyclops_pty_link
  cyclops_sim_sensors CLI11::CLI11)
cyclops_set_warnings(cyclops-rplidar-emu)

if(BUILD_TESTING)
  # The program on a pty, read through libserialport (with the test shim) and the driver: the
  # path a truck runs, with a pty for the USB adapter.
  cyclops_add_gtest(rplidar_emulator_test
    SOURCES test/rplidar_emulator_test.cpp
    LIBS cyclops_rplidar cyclops_serial
    LABELS protocol distributed
    ENVIRONMENT "${CYCLOPS_PTY_SHIM_ENV}")
  # Real-time processes: one at a time (tests/CMakeLists.txt).
  set_tests_properties(rplidar_emulator_test PROPERTIES RESOURCE_LOCK real_time_processes)
  cyclops_program(_emulator cyclops-rplidar-emu)
  target_compile_definitions(rplidar_emulator_test PRIVATE CYCLOPS_RPLIDAR_EMU="${_emulator}")
  add_dependencies(rplidar_emulator_test cyclops-rplidar-emu)
endif()
