# Scenarios, the platoon network model, the lock-step runner and its reports.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_library(cyclops_sim_runner STATIC src/scenario.cpp src/fault_schedule.cpp src/obstacle_footprint.cpp
  src/platoon_network.cpp src/runner.cpp src/lockstep_run.cpp src/truck_setup.cpp
  src/fault_driver.cpp src/sensor_faults.cpp src/ground_truth.cpp src/camera_rig.cpp
  src/truck_inputs.cpp src/center_commands.cpp src/run_metrics.cpp src/run_recordings.cpp
  src/replay_recording.cpp src/run_viewer.cpp src/truck_viewer.cpp src/viewer_writer.cpp
  src/sweep.cpp src/campaign_report.cpp
  src/report.cpp src/figures.cpp)
target_include_directories(cyclops_sim_runner PUBLIC include)
target_link_libraries(cyclops_sim_runner
  PUBLIC cyclops_sim_world cyclops_truck_stack cyclops_truck_perception cyclops_truck_program
    cyclops_truck_params
    cyclops_common
    cyclops_perception_lane cyclops_perception_lidar cyclops_perception_camera_health
    cyclops_viewer_sink
  PRIVATE cyclops_viewer_channels cyclops_sim_track_scene Threads::Threads nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs)
cyclops_set_warnings(cyclops_sim_runner)

if(BUILD_TESTING)
  cyclops_add_gtest(sim_runner_test
    SOURCES test/scenario_test.cpp test/fault_schedule_test.cpp test/obstacle_footprint_test.cpp
      test/platoon_network_test.cpp
      test/runner_test.cpp test/sweep_test.cpp test/run_viewer_test.cpp
    LIBS cyclops_sim_runner nlohmann_json::nlohmann_json
    LABELS unit)
  target_compile_definitions(sim_runner_test PRIVATE
    CYCLOPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
