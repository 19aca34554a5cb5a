# What the layers exchange (ARCHITECTURE.md section 2): the camera, lidar and platoon-network
# interfaces, the truck and V2V messages, modes and faults, and the truck's geometry and the
# platoon's limits. No OpenCV, DDS or device code, so that every layer above may depend on it.
add_library(cyclops_interfaces STATIC src/modes.cpp src/truck_geometry.cpp)
target_include_directories(cyclops_interfaces PUBLIC include)
target_link_libraries(cyclops_interfaces PUBLIC cyclops_common)
cyclops_set_warnings(cyclops_interfaces)
