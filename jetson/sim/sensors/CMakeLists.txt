add_library(cyclops_sim_sensors STATIC src/lidar.cpp)
target_include_directories(cyclops_sim_sensors PUBLIC include)
target_link_libraries(cyclops_sim_sensors PUBLIC cyclops_common)
cyclops_set_warnings(cyclops_sim_sensors)

if(BUILD_TESTING)
  cyclops_add_gtest(sim_sensors_test
    SOURCES test/lidar_test.cpp
    LIBS cyclops_sim_sensors
    LABELS unit)
endif()
