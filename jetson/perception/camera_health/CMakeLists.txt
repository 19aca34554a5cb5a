# Camera health (ARCHITECTURE 3, step 2): frozen, black, saturated and low-contrast frames and
# frame timeouts, each after its own latency. Pure computation on borrowed frames: no I/O.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)

add_library(cyclops_perception_camera_health STATIC src/camera_health.cpp
  src/camera_health_params.cpp)
target_include_directories(cyclops_perception_camera_health PUBLIC include)
target_link_libraries(cyclops_perception_camera_health PUBLIC cyclops_common opencv_core)
target_include_directories(cyclops_perception_camera_health SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
cyclops_set_warnings(cyclops_perception_camera_health)
# Its sums over the grid are written to be vectorised, which GCC does at -O3 (not in Debug), for
# the baseline and for the CPU family's wider vectors.
cyclops_vector_kernels(cyclops_perception_camera_health
  OPERATIONS src/camera_health
  COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-O3>")

if(BUILD_TESTING)
  cyclops_add_gtest(perception_camera_health_test
    SOURCES test/camera_health_test.cpp test/camera_health_params_test.cpp
    LIBS cyclops_perception_camera_health opencv_imgproc
    LABELS unit)
endif()

if(CYCLOPS_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_camera_health bench/bench_camera_health.cpp)
  target_link_libraries(bench_camera_health PRIVATE cyclops_perception_camera_health
    opencv_imgproc benchmark::benchmark)
  cyclops_set_warnings(bench_camera_health)
endif()
