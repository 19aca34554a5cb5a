# Platoon control (paper III-C to III-E): gap control, the leader's speed profile, lane keeping.
# Pure computation: no OpenCV, no I/O.
add_library(cyclops_control STATIC src/gain_schedule.cpp src/gap_controller.cpp
  src/lane_keeping.cpp src/speed_profile.cpp)
target_include_directories(cyclops_control PUBLIC include)
target_link_libraries(cyclops_control PUBLIC cyclops_common)
cyclops_set_warnings(cyclops_control)

if(BUILD_TESTING)
  cyclops_add_gtest(control_test
    SOURCES test/gain_schedule_test.cpp test/gap_controller_test.cpp test/lane_keeping_test.cpp
      test/speed_profile_test.cpp
    LIBS cyclops_control
    LABELS unit)
endif()
