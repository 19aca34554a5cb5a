# Cross-module tests: protocol golden frames, the pty link, fuzz harnesses, benchmarks.
add_library(cyclops_pty_shim SHARED support/pty_shim.c)
target_link_libraries(cyclops_pty_shim PRIVATE ${CMAKE_DL_LIBS})
# The shim runs inside sanitized test processes but must not itself be instrumented.
target_compile_options(cyclops_pty_shim PRIVATE -fno-sanitize=all)
target_link_options(cyclops_pty_shim PRIVATE -fno-sanitize=all)
cyclops_set_warnings(cyclops_pty_shim)

cyclops_add_gtest(golden_frames_test
  SOURCES protocol/golden_test.cpp
  LIBS cyclops_opencr_link cyclops_fw_core cyclops_fw_fakes
  LABELS protocol)
target_compile_definitions(golden_frames_test PRIVATE
  CYCLOPS_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/protocol/golden")

cyclops_add_gtest(pty_link_test
  SOURCES protocol/pty_link_test.cpp
  LIBS cyclops_opencr_link cyclops_serial
  LABELS protocol
  ENVIRONMENT "LD_PRELOAD=$<TARGET_FILE:cyclops_pty_shim>;ASAN_OPTIONS=verify_asan_link_order=0")
target_compile_definitions(pty_link_test PRIVATE
  CYCLOPS_OPENCR_HOST="$<TARGET_FILE:cyclops-opencr-host>")
add_dependencies(pty_link_test cyclops-opencr-host)
