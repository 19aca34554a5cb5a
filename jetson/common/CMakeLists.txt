find_package(yaml-cpp REQUIRED)

add_library(cyclops_common STATIC
  src/config.cpp src/cpu_features.cpp src/frame_wire.cpp src/param_spec.cpp src/status.cpp)
cyclops_vector_kernels(cyclops_common OPERATIONS src/cpu_features)
target_include_directories(cyclops_common PUBLIC include)
target_link_libraries(cyclops_common PUBLIC yaml-cpp)
cyclops_set_warnings(cyclops_common)

# Lens models: Eigen only, so that control-free code (renderer, lane detector, tools) shares them.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
add_library(cyclops_camera_model STATIC src/camera_model.cpp src/camera_config.cpp)
target_include_directories(cyclops_camera_model PUBLIC include)
target_link_libraries(cyclops_camera_model PUBLIC cyclops_common Eigen3::Eigen)
cyclops_set_warnings(cyclops_camera_model)

if(BUILD_TESTING)
  # Test support shared by modules' unit tests (the vector paths' parameterised tests).
  add_library(cyclops_common_testing INTERFACE)
  target_include_directories(cyclops_common_testing INTERFACE test/include)
  target_link_libraries(cyclops_common_testing INTERFACE cyclops_common GTest::gtest)
  cyclops_add_gtest(common_test
    SOURCES test/config_test.cpp test/frame_wire_test.cpp test/geometry_test.cpp
      test/param_spec_test.cpp test/status_test.cpp
    LIBS cyclops_common
    LABELS unit)
  # Checked against OpenCV's own projection of the same models.
  find_package(OpenCV 4 REQUIRED COMPONENTS core calib3d)
  cyclops_add_gtest(camera_model_test
    SOURCES test/camera_model_test.cpp test/camera_config_test.cpp
    LIBS cyclops_camera_model opencv_core opencv_calib3d
    LABELS unit)
endif()
