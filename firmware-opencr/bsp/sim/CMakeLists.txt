# A bench plant (motor map with lag, wheel encoder) implementing the core's hal, shared by the
# host and QEMU boards so that the firmware closes its speed loop without a truck.
add_library(cyclops_fw_plant STATIC plant.cpp)
target_include_directories(cyclops_fw_plant PUBLIC .)
target_link_libraries(cyclops_fw_plant PUBLIC cyclops_fw_hal)
cyclops_set_warnings(cyclops_fw_plant)
