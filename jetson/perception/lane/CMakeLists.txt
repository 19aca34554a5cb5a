# The lane detector: camera frame -> metric bird's-eye view -> lane lines -> the centre path's
# preview error, heading and curvature, with a confidence and a lost state.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_library(cyclops_perception_lane STATIC src/bilinear_remap.cpp src/birds_eye.cpp
  src/lane_detector.cpp src/roi_mode.cpp src/row_scan.cpp src/view_binariser.cpp
  src/lane_config.cpp src/lane_overlay.cpp src/lane_params.cpp src/baseline_lane_detector.cpp)
target_include_directories(cyclops_perception_lane PUBLIC include)
target_include_directories(cyclops_perception_lane SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(cyclops_perception_lane
  PUBLIC cyclops_common cyclops_camera_model opencv_core Eigen3::Eigen
  PRIVATE opencv_imgproc)
cyclops_set_warnings(cyclops_perception_lane)

if(BUILD_TESTING)
  # Checked against the simulator's renderer (ground truth) and on real road frames.
  find_package(OpenCV 4 REQUIRED COMPONENTS imgcodecs)
  cyclops_add_gtest(perception_lane_test
    SOURCES test/bilinear_remap_test.cpp test/row_scan_test.cpp test/view_binariser_test.cpp test/birds_eye_test.cpp test/lane_detector_test.cpp test/lane_config_test.cpp
      test/real_frames_test.cpp test/baseline_lane_detector_test.cpp
    LIBS cyclops_perception_lane cyclops_interfaces cyclops_sim_sensors cyclops_sim_track
      cyclops_common_testing opencv_imgproc
      opencv_imgcodecs
    LABELS unit)
  target_compile_definitions(perception_lane_test PRIVATE
    CYCLOPS_SHARED_DATA="${CYCLOPS_SHARED_DATA}"
    CYCLOPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CYCLOPS_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
endif()

if(CYCLOPS_BENCHMARKS)
  find_package(benchmark REQUIRED)
  find_package(OpenCV 4 REQUIRED COMPONENTS calib3d imgcodecs)
  add_executable(bench_lane_detector bench/bench_lane_detector.cpp)
  target_link_libraries(bench_lane_detector PRIVATE cyclops_perception_lane cyclops_interfaces cyclops_sim_sensors
    opencv_imgcodecs opencv_imgproc opencv_calib3d benchmark::benchmark)
  target_compile_definitions(bench_lane_detector PRIVATE
    CYCLOPS_SHARED_DATA="${CYCLOPS_SHARED_DATA}" CYCLOPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  cyclops_set_warnings(bench_lane_detector)
endif()

# The per-pixel loops, portable and the CPU family's: written to be vectorised, which GCC does
# at -O3 (its -O2 only vectorises loops whose trip count it knows). Not in Debug: sanitiser
# builds stay as they are.
cyclops_vector_kernels(cyclops_perception_lane
  OPERATIONS src/bilinear_remap src/row_scan src/view_binariser
  COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-O3>")
