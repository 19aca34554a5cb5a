add_library(cyclops_sim_vehicle STATIC src/tractor_trailer.cpp)
target_include_directories(cyclops_sim_vehicle PUBLIC include)
target_link_libraries(cyclops_sim_vehicle PUBLIC cyclops_interfaces cyclops_common)
cyclops_set_warnings(cyclops_sim_vehicle)

if(BUILD_TESTING)
  cyclops_add_gtest(sim_vehicle_test
    SOURCES test/tractor_trailer_test.cpp
    LIBS cyclops_sim_vehicle cyclops_fw_plant
    LABELS unit)
endif()
