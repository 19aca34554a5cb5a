# Firmware for the OpenCR 1.0 (STM32F746). core/ is portable and builds for every target; each
# bsp/ implements core/hal for one board and app/ composes them.
add_subdirectory(core)
add_subdirectory(bsp/sim)

if(CYCLOPS_BARE_METAL)
  # Everything the firmware image will link, checked for what bare metal must not have.
  set(_fw_libs cyclops_fw_core cyclops_link cyclops_framing cyclops_link_proto cyclops_nanopb)
  set(_fw_lib_files "")
  foreach(lib IN LISTS _fw_libs)
    list(APPEND _fw_lib_files "$<TARGET_FILE:${lib}>")
  endforeach()
  add_custom_target(fw-freestanding-check ALL
    COMMAND "${CMAKE_COMMAND}" "-DNM=${CMAKE_NM}" "-DLIBS=${_fw_lib_files}"
            -P "${CMAKE_SOURCE_DIR}/cmake/CheckFreestanding.cmake"
    COMMAND "${CMAKE_SIZE}" --totals ${_fw_lib_files}
    DEPENDS ${_fw_libs}
    COMMENT "Checking the firmware libraries are freestanding"
    VERBATIM)
endif()

if(CYCLOPS_BARE_METAL)
  add_subdirectory(app/opencr)
  add_subdirectory(app/qemu)
else()
  add_subdirectory(bsp/host)
  add_subdirectory(app/host)
endif()
