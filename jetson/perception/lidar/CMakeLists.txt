# The preceding trailer's tracker (paper III-B, issue 8 item 2): a scan in, the gap to the
# trailer's rear face, its lateral offset, bearing and closing speed out. Pure computation on
# a borrowed scan: no I/O, no ROS, no simulator.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_library(cyclops_perception_lidar STATIC
  src/lane_gate.cpp
  src/lidar_params.cpp
  src/lidar_tracker.cpp
  src/line_fit.cpp
  src/scan_segmenter.cpp
  src/swept_path.cpp
  src/track_filter.cpp)
target_include_directories(cyclops_perception_lidar PUBLIC include)
target_link_libraries(cyclops_perception_lidar PUBLIC cyclops_interfaces cyclops_common Eigen3::Eigen)
cyclops_set_warnings(cyclops_perception_lidar)

if(BUILD_TESTING)
  # The simulator's scanner is a test fixture here; the library itself never links it.
  cyclops_add_gtest(perception_lidar_test
    SOURCES test/geometry_test.cpp test/segmenter_test.cpp test/tracker_test.cpp
      test/sim_accuracy_test.cpp test/real_data_test.cpp test/params_test.cpp
      test/allocation_test.cpp test/swept_path_test.cpp
    LIBS cyclops_perception_lidar cyclops_sim_sensors
    LABELS unit)
  target_compile_definitions(perception_lidar_test PRIVATE
    CYCLOPS_SHARED_DATA="${CYCLOPS_SHARED_DATA}")
endif()

if(CYCLOPS_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_lidar_tracker bench/bench_lidar_tracker.cpp)
  target_link_libraries(bench_lidar_tracker PRIVATE cyclops_perception_lidar benchmark::benchmark)
  cyclops_set_warnings(bench_lidar_tracker)
endif()
