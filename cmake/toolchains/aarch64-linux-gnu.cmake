# The trucks' Jetson (aarch64, NEON): Debian's aarch64-linux-gnu cross GCC against an arm64
# Debian 12 sysroot that scripts/jetson_sysroot.sh extracts (build/sysroot/arm64 unless
# CYCLOPS_JETSON_SYSROOT names another, e.g. a copy of a Jetson's own root). Tests run under
# qemu-aarch64 (user-mode emulation), which loads the sysroot's dynamic loader and libraries.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

if(NOT CYCLOPS_JETSON_SYSROOT)
  if(DEFINED ENV{CYCLOPS_JETSON_SYSROOT})
    set(_sysroot "$ENV{CYCLOPS_JETSON_SYSROOT}")
  else()
    get_filename_component(_sysroot "${CMAKE_CURRENT_LIST_DIR}/../../build/sysroot/arm64" ABSOLUTE)
  endif()
  set(CYCLOPS_JETSON_SYSROOT "${_sysroot}" CACHE PATH "The arm64 sysroot (scripts/jetson_sysroot.sh)")
endif()
if(NOT EXISTS "${CYCLOPS_JETSON_SYSROOT}/usr/include/aarch64-linux-gnu")
  message(FATAL_ERROR "no arm64 sysroot at '${CYCLOPS_JETSON_SYSROOT}': run "
    "scripts/jetson_sysroot.sh (or set CYCLOPS_JETSON_SYSROOT)")
endif()
set(CMAKE_SYSROOT "${CYCLOPS_JETSON_SYSROOT}")
# Try-compiles run in their own projects; the sysroot must reach them too.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES CYCLOPS_JETSON_SYSROOT)

# Programs (protoc, nanopb's generator, idlc) are the build machine's; everything linked is the
# sysroot's.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# pkg-config (libserialport, cpp-httplib) reads the sysroot's .pc files and prefixes their paths.
set(ENV{PKG_CONFIG_SYSROOT_DIR} "${CMAKE_SYSROOT}")
set(ENV{PKG_CONFIG_LIBDIR}
    "${CMAKE_SYSROOT}/usr/lib/aarch64-linux-gnu/pkgconfig:${CMAKE_SYSROOT}/usr/share/pkgconfig")

find_program(CYCLOPS_QEMU_AARCH64 qemu-aarch64)
if(CYCLOPS_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR "${CYCLOPS_QEMU_AARCH64};-L;${CMAKE_SYSROOT}")
endif()
