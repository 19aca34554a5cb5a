# OpenCR 1.0 images: behind the stock ROBOTIS bootloader (0x08040000, the default for users)
# and bare (0x08000000, replacing it). Each gives ELF, BIN, HEX and a map, prints its size,
# and fails to link above the budgets in bsp/opencr/opencr_memory.ld.
set(_bsp "${CMAKE_CURRENT_SOURCE_DIR}/../../bsp")
set(_opencr_sources
  main.cpp
  ${_bsp}/cortex_m/runtime.cpp
  ${_bsp}/opencr/flash_param_store.cpp
  ${_bsp}/opencr/micros_clock.cpp
  ${_bsp}/opencr/pwm.cpp
  ${_bsp}/opencr/startup.cpp
  ${_bsp}/opencr/system.cpp
  ${_bsp}/opencr/uart_link.cpp
  ${_bsp}/opencr/watchdogs.cpp
  ${_bsp}/opencr/wheel_encoder.cpp)

find_program(DFU_UTIL dfu-util)

function(cyclops_opencr_image name linker_script behind_bootloader flash_address)
  add_executable(${name} ${_opencr_sources})
  target_link_libraries(${name} PRIVATE cyclops_fw_core cyclops_build_info)
  target_compile_definitions(${name} PRIVATE CYCLOPS_BEHIND_BOOTLOADER=${behind_bootloader})
  target_link_options(${name} PRIVATE "-L${_bsp}/opencr" "-T${_bsp}/opencr/${linker_script}"
    "-Wl,-Map=$<TARGET_FILE:${name}>.map")
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" LINK_DEPENDS
    "${_bsp}/opencr/${linker_script};${_bsp}/opencr/opencr_memory.ld;${_bsp}/opencr/opencr_sections.ld")
  cyclops_set_warnings(${name})
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND "${CMAKE_OBJCOPY}" -O binary "$<TARGET_FILE:${name}>" "$<TARGET_FILE_DIR:${name}>/${name}.bin"
    COMMAND "${CMAKE_OBJCOPY}" -O ihex "$<TARGET_FILE:${name}>" "$<TARGET_FILE_DIR:${name}>/${name}.hex"
    COMMAND "${CMAKE_SIZE}" "$<TARGET_FILE:${name}>"
    VERBATIM)
  if(DFU_UTIL)
    # The STM32 ROM bootloader (hold BOOT, press RESET: 0483:df11); docs/firmware.md.
    add_custom_target(flash-${name}
      COMMAND "${DFU_UTIL}" -d 0483:df11 -a 0 -s "${flash_address}:leave"
              -D "$<TARGET_FILE_DIR:${name}>/${name}.bin"
      DEPENDS ${name}
      USES_TERMINAL)
  endif()
endfunction()

cyclops_opencr_image(cyclops-opencr opencr_app.ld 1 0x08040000)
cyclops_opencr_image(cyclops-opencr-bare opencr_bare.ld 0 0x08000000)
if(DFU_UTIL)
  add_custom_target(flash DEPENDS flash-cyclops-opencr)
endif()
