# Images for QEMU's mps2-an500 (Cortex-M7): the firmware serving the link on UART0 for the
# firmware-in-the-loop tests, an in-guest closed-loop self-test, and the per-tick cost bench.
set(_qemu_bsp
  ../../bsp/cortex_m/runtime.cpp
  ../../bsp/qemu/startup.cpp
  ../../bsp/qemu/semihosting.cpp
  ../../bsp/qemu/timer_clock.cpp)

function(cyclops_qemu_image name)
  add_executable(${name} ${_qemu_bsp} ${ARGN})
  target_link_libraries(${name} PRIVATE cyclops_fw_core cyclops_fw_plant cyclops_build_info)
  target_link_options(${name} PRIVATE "-T${CMAKE_CURRENT_SOURCE_DIR}/../../bsp/qemu/mps2_an500.ld"
    "-Wl,-Map=$<TARGET_FILE:${name}>.map")
  set_target_properties(${name} PROPERTIES SUFFIX ".elf"
    LINK_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/../../bsp/qemu/mps2_an500.ld")
  cyclops_set_warnings(${name})
endfunction()

cyclops_qemu_image(cyclops-fw-qemu main.cpp ../../bsp/qemu/uart_channel.cpp
  ../../bsp/qemu/cmsdk_watchdog.cpp)
cyclops_qemu_image(cyclops-fw-qemu-selftest selftest.cpp)
cyclops_qemu_image(cyclops-fw-qemu-tick-cost tick_cost.cpp)
