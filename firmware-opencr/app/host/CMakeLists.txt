find_package(CLI11 REQUIRED)
add_executable(cyclops-opencr-host main.cpp)
target_link_libraries(cyclops-opencr-host PRIVATE cyclops_fw_core cyclops_fw_bsp_host
  cyclops_fw_plant cyclops_build_info CLI11::CLI11)
cyclops_set_warnings(cyclops-opencr-host)
