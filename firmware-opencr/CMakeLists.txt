# Firmware for the OpenCR 1.0 (STM32F746). core/ is portable and builds for every target; each
# bsp/ implements core/hal for one board and app/ composes them.
add_subdirectory(core)
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(bsp/host)
  add_subdirectory(app/host)
endif()
