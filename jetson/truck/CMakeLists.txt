# The truck stack: what cyclops-truck runs between perception and the firmware link, as a
# library so that the on-truck program and the lock-step simulator run the same code.
add_library(cyclops_truck_stack STATIC src/truck_stack.cpp)
target_include_directories(cyclops_truck_stack PUBLIC include)
target_link_libraries(cyclops_truck_stack PUBLIC cyclops_control cyclops_opencr_link cyclops_common)
cyclops_set_warnings(cyclops_truck_stack)

# Its perception: the lane detector, camera health and the lidar tracker, turned into the
# stack's estimates. Apart, so that the stack itself needs no OpenCV.
add_library(cyclops_truck_perception STATIC src/truck_perception.cpp)
target_include_directories(cyclops_truck_perception PUBLIC include)
target_link_libraries(cyclops_truck_perception
  PUBLIC cyclops_truck_stack cyclops_perception_lane cyclops_perception_lidar
    cyclops_perception_camera_health)
cyclops_set_warnings(cyclops_truck_perception)

# Every module's parameters from one `params:` mapping, and docs/params.md from their tables.
add_library(cyclops_truck_params STATIC src/params_loader.cpp)
target_include_directories(cyclops_truck_params PUBLIC include)
target_link_libraries(cyclops_truck_params PUBLIC cyclops_truck_perception)
cyclops_set_warnings(cyclops_truck_params)

# The program: perception and the stack behind one set of inputs, with recording and a
# bit-exact replay of what was recorded.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
add_library(cyclops_truck_program STATIC
  src/truck_program.cpp src/recording.cpp src/record_payloads.cpp src/replay.cpp
  src/file_record_sink.cpp)
target_include_directories(cyclops_truck_program PUBLIC include)
target_link_libraries(cyclops_truck_program
  PUBLIC cyclops_truck_perception cyclops_common
  PRIVATE cyclops_framing opencv_imgcodecs)
cyclops_set_warnings(cyclops_truck_program)

if(BUILD_TESTING)
  cyclops_add_gtest(truck_stack_test
    SOURCES test/truck_stack_test.cpp
    LIBS cyclops_truck_stack cyclops_sim_world
    LABELS unit)
  cyclops_add_gtest(truck_perception_test
    SOURCES test/truck_perception_test.cpp
    LIBS cyclops_truck_perception cyclops_sim_sensors
    LABELS unit)
  cyclops_add_gtest(truck_recording_test
    SOURCES test/recording_test.cpp test/replay_test.cpp
    LIBS cyclops_truck_program cyclops_sim_world opencv_imgcodecs
    LABELS unit)
endif()
