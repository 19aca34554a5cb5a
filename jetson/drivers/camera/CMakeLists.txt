# The front camera: OpenCV's video I/O (V4L2, GStreamer, files), recorded image sequences and
# the simulator's frames on a Unix socket.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs videoio)
add_library(cyclops_camera STATIC src/camera.cpp src/sim_camera.cpp)
target_include_directories(cyclops_camera PUBLIC include)
target_link_libraries(cyclops_camera
  PUBLIC cyclops_interfaces cyclops_perception_mat_image cyclops_common opencv_core opencv_videoio
  PRIVATE opencv_imgcodecs)
cyclops_set_warnings(cyclops_camera)

if(BUILD_TESTING)
  cyclops_add_gtest(camera_test
    SOURCES test/camera_test.cpp test/sim_camera_test.cpp
    LIBS cyclops_camera opencv_imgcodecs
    LABELS unit)
endif()
