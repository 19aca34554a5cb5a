# The interfaces the core needs from a board; bsps implement them and depend on nothing else.
add_library(cyclops_fw_hal INTERFACE)
target_include_directories(cyclops_fw_hal INTERFACE hal/include)
target_link_libraries(cyclops_fw_hal INTERFACE cyclops_link_proto)

add_library(cyclops_fw_core STATIC
  src/command_gate.cpp
  src/encoder_speed.cpp
  src/firmware.cpp
  src/motor_map.cpp
  src/param_image.cpp
  src/params.cpp
  src/ram_param_store.cpp
  src/speed_controller.cpp
  src/steering_map.cpp)
target_include_directories(cyclops_fw_core PUBLIC include)
target_link_libraries(cyclops_fw_core PUBLIC cyclops_fw_hal cyclops_link)
cyclops_set_warnings(cyclops_fw_core)
if(CYCLOPS_BARE_METAL)
  # The F746 FPU is single precision: a double in the control path would be emulated.
  target_compile_options(cyclops_fw_core PRIVATE -Wdouble-promotion)
endif()

if(BUILD_TESTING AND NOT CYCLOPS_BARE_METAL)
  cyclops_add_gtest(fw_core_test
    SOURCES
      test/command_gate_test.cpp
      test/encoder_speed_test.cpp
      test/firmware_test.cpp
      test/motor_map_test.cpp
      test/param_image_test.cpp
      test/params_test.cpp
      test/speed_controller_test.cpp
      test/steering_map_test.cpp
    LIBS cyclops_fw_core cyclops_fw_fakes
    LABELS unit)
  add_library(cyclops_fw_fakes INTERFACE)
  target_include_directories(cyclops_fw_fakes INTERFACE test/include)
endif()
