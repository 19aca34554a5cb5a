# Intrinsic calibration of the front camera from chessboard views (Brown or Kannala-Brandt).
# Pure computation: cyclops-calibrate reads and writes the files.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d imgcodecs)

add_library(cyclops_perception_calibration STATIC src/calibration.cpp)
target_include_directories(cyclops_perception_calibration PUBLIC include)
target_link_libraries(cyclops_perception_calibration
  PUBLIC cyclops_common cyclops_camera_model opencv_core
  PRIVATE opencv_imgproc opencv_calib3d)
target_include_directories(cyclops_perception_calibration SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
cyclops_set_warnings(cyclops_perception_calibration)

if(BUILD_TESTING)
  cyclops_add_gtest(perception_calibration_test
    SOURCES test/synthetic_board_test.cpp test/udacity_calibration_test.cpp
    LIBS cyclops_perception_calibration opencv_imgproc opencv_calib3d opencv_imgcodecs
    LABELS unit)
  target_compile_definitions(perception_calibration_test PRIVATE
    CYCLOPS_SHARED_DATA="${CYCLOPS_SHARED_DATA}")
endif()
