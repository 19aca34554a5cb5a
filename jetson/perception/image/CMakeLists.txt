# cv::Mat <-> Image without a copy, for the camera drivers and the truck program.
add_library(cyclops_perception_mat_image INTERFACE)
target_include_directories(cyclops_perception_mat_image INTERFACE include)
target_include_directories(cyclops_perception_mat_image SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(cyclops_perception_mat_image INTERFACE cyclops_interfaces opencv_core)
