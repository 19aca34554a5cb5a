add_library(cyclops_sim_world STATIC src/link_pipe.cpp src/sim_truck.cpp src/world.cpp)
target_include_directories(cyclops_sim_world PUBLIC include)
target_link_libraries(cyclops_sim_world PUBLIC cyclops_sim_track cyclops_sim_vehicle
  cyclops_sim_sensors cyclops_fw_core cyclops_fw_plant cyclops_common)
cyclops_set_warnings(cyclops_sim_world)

if(BUILD_TESTING)
  cyclops_add_gtest(sim_world_test
    SOURCES test/world_test.cpp
    LIBS cyclops_sim_world cyclops_opencr_link
    LABELS unit)
endif()
