# Cross-module tests: protocol golden frames, the pty link, fuzz harnesses, benchmarks.
add_library(cyclops_pty_shim SHARED support/pty_shim.c)
target_link_libraries(cyclops_pty_shim PRIVATE ${CMAKE_DL_LIBS})
# The shim runs inside sanitized test processes but must not itself be instrumented.
target_compile_options(cyclops_pty_shim PRIVATE -fno-sanitize=all)
target_link_options(cyclops_pty_shim PRIVATE -fno-sanitize=all)
cyclops_set_warnings(cyclops_pty_shim)
