# cyclops-calibrate: the calibration tools (the front camera's intrinsics from chessboard photos,
# the lane detector's bird's-eye calibration checked on photos).
find_package(CLI11 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(cyclops-calibrate main.cpp image_paths.cpp lane_command.cpp)
target_link_libraries(cyclops-calibrate PRIVATE cyclops_perception_calibration
  cyclops_perception_lane opencv_imgproc opencv_imgcodecs CLI11::CLI11)
cyclops_set_warnings(cyclops-calibrate)

if(BUILD_TESTING)
  set(_tool $<TARGET_FILE:cyclops-calibrate>)
  add_test(NAME cyclops_calibrate_help COMMAND sh -c "\"$0\" --help && \"$0\" camera --help && \"$0\" lane --help"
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
endif()
