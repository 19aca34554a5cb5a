find_package(CLI11 REQUIRED)
add_executable(cyclops-link main.cpp commands.cpp)
target_link_libraries(cyclops-link PRIVATE cyclops_opencr_link cyclops_serial CLI11::CLI11)
cyclops_set_warnings(cyclops-link)
