find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)

add_library(cyclops_sim_sensors STATIC src/lidar.cpp src/paint_map.cpp src/floor_texture.cpp
  src/camera_renderer.cpp)
target_include_directories(cyclops_sim_sensors PUBLIC include)
target_link_libraries(cyclops_sim_sensors
  PUBLIC cyclops_common cyclops_camera_model cyclops_sim_track opencv_core
  PRIVATE opencv_imgproc)
target_include_directories(cyclops_sim_sensors SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
cyclops_set_warnings(cyclops_sim_sensors)
# The floor's and the exposure's vector kernels must give the one-point path's bits: no multiply
# and add fused into one FMA (GCC fuses them, intrinsics included, wherever the target has FMA,
# as AVX-512 and AArch64 do).
cyclops_vector_kernels(cyclops_sim_sensors
  OPERATIONS src/floor_texture src/camera_renderer
  COMPILE_OPTIONS -ffp-contract=off)

if(BUILD_TESTING)
  cyclops_add_gtest(sim_sensors_test
    SOURCES test/lidar_test.cpp test/paint_map_test.cpp test/floor_texture_test.cpp
      test/camera_renderer_test.cpp
    LIBS cyclops_sim_sensors cyclops_common_testing
    LABELS unit)
endif()
