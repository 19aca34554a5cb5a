# Platoon control (paper III-C to III-E): longitudinal (gap control, the leader's speed profile),
# lateral (lane keeping), and the simplex supervisor that picks between them.
# Pure computation: no OpenCV, no I/O.
add_library(cyclops_control STATIC
  src/longitudinal/gap_controller.cpp
  src/longitudinal/speed_profile.cpp
  src/longitudinal/emergency_braking.cpp
  src/lateral/gain_schedule.cpp
  src/lateral/lane_keeping.cpp
  src/lateral/path_memory.cpp
  src/lateral/trailer_follow.cpp
  src/supervisor/link_latency.cpp
  src/supervisor/link_quality.cpp
  src/supervisor/supervisor.cpp)
target_include_directories(cyclops_control PUBLIC include)
target_link_libraries(cyclops_control PUBLIC cyclops_interfaces cyclops_common)
cyclops_set_warnings(cyclops_control)

if(BUILD_TESTING)
  cyclops_add_gtest(control_test
    SOURCES
      test/longitudinal/gap_controller_test.cpp
      test/longitudinal/speed_profile_test.cpp
      test/longitudinal/emergency_braking_test.cpp
      test/params_test.cpp
      test/lateral/gain_schedule_test.cpp
      test/lateral/lane_keeping_test.cpp
      test/lateral/path_memory_test.cpp
      test/lateral/trailer_follow_test.cpp
      test/supervisor/link_latency_test.cpp
      test/supervisor/link_quality_test.cpp
      test/supervisor/supervisor_test.cpp
    LIBS cyclops_control
    LABELS unit)
endif()
