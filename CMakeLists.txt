cmake_minimum_required(VERSION 3.25)
project(cyclops VERSION 0.1.0 DESCRIPTION "Scale-truck platooning research platform" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

# A warm rebuild (CI's second run, a developer's edit loop) reuses objects where ccache is installed.
find_program(CYCLOPS_CCACHE ccache)
if(CYCLOPS_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER "${CYCLOPS_CCACHE}")
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CYCLOPS_CCACHE}")
endif()

# The opencr preset builds bare-metal firmware; every other build (the host's, and the jetson
# preset's cross build for Linux on aarch64) has an OS, and builds the Jetson tier and its tests.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(CYCLOPS_BARE_METAL ON)
else()
  set(CYCLOPS_BARE_METAL OFF)
endif()

option(CYCLOPS_WERROR "Treat warnings as errors (CI)" OFF)
set(CYCLOPS_SANITIZE "" CACHE STRING "Sanitizers for host builds, e.g. address,undefined")
option(CYCLOPS_FUZZ "Build libFuzzer harnesses (clang only)" OFF)
option(CYCLOPS_BENCHMARKS "Build the bench_* programs" OFF)

include(CyclopsWarnings)
include(CyclopsSanitizers)
include(CyclopsBuildInfo)
include(CyclopsNanopb)
include(CyclopsVectorKernels)

if(CYCLOPS_BARE_METAL)
  # The opencr preset: the firmware and what it links, nothing of the Jetson tier.
  add_subdirectory(proto)
  add_subdirectory(firmware-opencr)
  return()
endif()

include(CTest)
include(CyclopsTesting)
add_subdirectory(proto)
add_subdirectory(firmware-opencr)
add_subdirectory(jetson)
add_subdirectory(tests)
