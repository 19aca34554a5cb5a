# cyclops-calibrate: the calibration tools (the front camera's intrinsics from chessboard photos,
# the lane detector's bird's-eye calibration checked on photos, the motor map from a speed
# sweep over the firmware link, the steering servo's trim from a run).
find_package(CLI11 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# The motor map's fit and sweep (over any OpencrLink) and the steering trim: no I/O but the link.
add_library(cyclops_calibration STATIC motor_map_fit.cpp motor_report.cpp motor_sweep.cpp
  speed_ladder.cpp steering_trim.cpp text_format.cpp)
target_include_directories(cyclops_calibration PUBLIC .)
target_link_libraries(cyclops_calibration PUBLIC cyclops_opencr_link cyclops_interfaces cyclops_common
  PRIVATE Eigen3::Eigen)
cyclops_set_warnings(cyclops_calibration)

# The same sweep against a simulated truck, in lock step.
add_library(cyclops_calibration_sim STATIC sim_motor_bench.cpp)
target_link_libraries(cyclops_calibration_sim PUBLIC cyclops_calibration cyclops_sim_world)
cyclops_set_warnings(cyclops_calibration_sim)

add_executable(cyclops-calibrate main.cpp image_paths.cpp lane_command.cpp motor_command.cpp
  steering_command.cpp)
# cyclops_link_commands: cyclops-link's port session (open, handshake, Ctrl-C).
target_link_libraries(cyclops-calibrate PRIVATE cyclops_link_commands cyclops_perception_calibration
  cyclops_perception_lane cyclops_calibration_sim cyclops_serial opencv_imgproc opencv_imgcodecs
  CLI11::CLI11)
cyclops_set_warnings(cyclops-calibrate)

if(BUILD_TESTING)
  cyclops_program(_tool cyclops-calibrate)
  add_test(NAME cyclops_calibrate_help COMMAND sh -c
    "\"$0\" --help && \"$0\" camera --help && \"$0\" lane --help && \"$0\" motor --help \
     && \"$0\" steering --help"
    ${_tool})
  # A directory that is not there: a usage error (2) naming it.
  add_test(NAME cyclops_calibrate_missing_dir COMMAND sh -c
    "out=$(\"$0\" camera --images \"$1\" --out \"$2\" 2>&1); rc=$?; echo \"$out\"; \
     [ $rc -eq 2 ] && echo \"$out\" | grep -q \"$1: no such file\""
    ${_tool} ${CMAKE_CURRENT_BINARY_DIR}/no-such-dir ${CMAKE_CURRENT_BINARY_DIR}/never.yaml)
  # The Udacity set: 17 of 20 boards, and a YAML that a truck's configuration can read.
  add_test(NAME cyclops_calibrate_udacity COMMAND sh -c
    "[ -d \"$1\" ] || { echo \"skipped: $1 is absent\"; exit 77; }; \
     out=$(\"$0\" camera --images \"$1\" --out \"$2\" --report-undistorted \"$3\") || exit 1; \
     echo \"$out\"; echo \"$out\" | grep -q \"board found on 17 of 20\" && grep -q \"^fx_px: \" \"$2\" \
     && [ $(ls \"$3\" | wc -l) -eq 20 ]"
    ${_tool} ${CYCLOPS_SHARED_DATA}/udacity/camera_cal ${CMAKE_CURRENT_BINARY_DIR}/udacity.yaml
    ${CMAKE_CURRENT_BINARY_DIR}/udacity-undistorted)
  # The lane detector of the Udacity camera's calibration on its 8 road photos.
  add_test(NAME cyclops_calibrate_lane COMMAND sh -c
    "[ -d \"$1\" ] || { echo \"skipped: $1 is absent\"; exit 77; }; \
     out=$(\"$0\" lane --calibration \"$2\" --images \"$1\" --out \"$3\") || exit 1; \
     echo \"$out\"; echo \"$out\" | grep -q \"lane found on 8 of 8\" \
     && [ $(ls \"$3\" | wc -l) -eq 16 ]"
    ${_tool} ${CYCLOPS_SHARED_DATA}/udacity/test_images
    ${PROJECT_SOURCE_DIR}/config/perception/udacity_dashcam.yaml ${CMAKE_CURRENT_BINARY_DIR}/lane)
  set_tests_properties(cyclops_calibrate_help cyclops_calibrate_missing_dir
    cyclops_calibrate_udacity cyclops_calibrate_lane PROPERTIES LABELS unit)
  set_tests_properties(cyclops_calibrate_udacity cyclops_calibrate_lane
    PROPERTIES SKIP_RETURN_CODE 77)

  cyclops_add_gtest(calibration_test
    SOURCES test/motor_map_fit_test.cpp test/motor_report_test.cpp test/speed_ladder_test.cpp
      test/steering_trim_test.cpp
    LIBS cyclops_calibration
    LABELS unit)
  # The sweep's state machine against the real firmware core on the simulated truck: aborts,
  # a cut cable, refusals, --apply and --save.
  cyclops_add_gtest(calibration_motor_sweep_test
    SOURCES test/motor_sweep_test.cpp
    LIBS cyclops_calibration_sim
    LABELS unit)
  # The steering trim's premise on the real firmware and the simulator's servo.
  cyclops_add_gtest(calibration_steering_sim_test
    SOURCES test/steering_trim_sim_test.cpp
    LIBS cyclops_calibration_sim
    LABELS unit scenario)
  # Table II recovered from a noisy sweep, one ctest test per truck.
  add_executable(calibration_motor_sim_test test/motor_sweep_sim_test.cpp)
  target_link_libraries(calibration_motor_sim_test PRIVATE cyclops_calibration_sim
    GTest::gtest_main)
  cyclops_set_warnings(calibration_motor_sim_test)
  foreach(_truck LV FV1 FV2)
    add_test(NAME calibration_motor_sim_${_truck}
      COMMAND calibration_motor_sim_test --gtest_brief=1 --gtest_filter=*/${_truck})
    set_tests_properties(calibration_motor_sim_${_truck} PROPERTIES LABELS "unit;scenario")
  endforeach()
  # The command line end to end: the simulated sweep, its report and parameter file.
  add_test(NAME cyclops_calibrate_motor_sim COMMAND sh -c
    "out=$(\"$0\" motor --sim fv1 --speeds 0.2:1.7:0.15 --settle-s 1.5 --measure-s 1.5 \
       --out \"$1\" --apply --save) || { echo \"$out\"; exit 1; }; echo \"$out\"; \
     echo \"$out\" | grep -q 'parameters restored' && grep -q '^motor_b_mps_per_us: ' \"$1\" \
     && echo \"$out\" | grep -q 'and has saved it'"
    ${_tool} ${CMAKE_CURRENT_BINARY_DIR}/fv1-params.yaml)
  set_tests_properties(cyclops_calibrate_motor_sim PROPERTIES LABELS "unit;scenario")
  # Usage errors: exit 2 with the reason.
  add_test(NAME cyclops_calibrate_motor_usage COMMAND sh -c
    "out=$(\"$0\" motor --sim lv --speeds 0.3:x:0.1 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 2 ] \
     && echo \"$out\" | grep -q \"'x' is not a number\" \
     && { out=$(\"$0\" motor 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 2 ]; } \
     && echo \"$out\" | grep -q 'give --port PORT or --sim TRUCK' \
     && { \"$0\" motor --sim lv --save >/dev/null 2>&1; [ $? -eq 2 ]; } \
     && { \"$0\" steering --csv /nonexistent.csv >/dev/null 2>&1; [ $? -eq 2 ]; }"
    ${_tool})
  set_tests_properties(cyclops_calibrate_motor_usage PROPERTIES LABELS "unit")
  # Over a real port: the virtual OpenCR on a pty through libserialport, in real time.
  cyclops_program(_opencr_host cyclops-opencr-host)
  cyclops_program(_link cyclops-link)
  add_test(NAME cyclops_calibrate_motor_port
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/test/motor_port.sh" ${_tool}
            "${_opencr_host}" "${_link}")
  set_tests_properties(cyclops_calibrate_motor_port PROPERTIES LABELS "protocol" TIMEOUT 60
    RESOURCE_LOCK real_time_processes
    ENVIRONMENT "${CYCLOPS_PTY_SHIM_ENV}")
endif()
