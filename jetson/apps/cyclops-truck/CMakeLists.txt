find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(cyclops-truck main.cpp truck_config.cpp rplidar_source.cpp truck_devices.cpp
  replay_command.cpp event_log.cpp camera_preview.cpp)
target_link_libraries(cyclops-truck PRIVATE cyclops_truck_program cyclops_truck_params
  cyclops_truck_perception
  cyclops_truck_stack cyclops_rplidar cyclops_platoon
  cyclops_camera cyclops_serial cyclops_common CLI11::CLI11 spdlog::spdlog opencv_imgproc
  opencv_imgcodecs)
cyclops_set_warnings(cyclops-truck)

# docs/params.md from the modules' spec tables, and the test that it is up to date.
add_executable(cyclops-params-doc params_doc.cpp)
target_link_libraries(cyclops-params-doc PRIVATE cyclops_truck_params)
cyclops_set_warnings(cyclops-params-doc)
if(BUILD_TESTING)
  add_test(NAME params_doc_current
    COMMAND cyclops-params-doc --check ${CMAKE_SOURCE_DIR}/docs/params.md)
  set_tests_properties(params_doc_current PROPERTIES LABELS unit)
endif()
