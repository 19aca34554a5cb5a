# The firmware core as a Linux process: a "virtual OpenCR" serving the link on a pty.
add_library(cyclops_fw_bsp_host STATIC file_param_store.cpp pty_channel.cpp)
target_include_directories(cyclops_fw_bsp_host PUBLIC .)
target_link_libraries(cyclops_fw_bsp_host PUBLIC cyclops_fw_hal)
cyclops_set_warnings(cyclops_fw_bsp_host)
