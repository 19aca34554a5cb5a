find_package(yaml-cpp REQUIRED)

add_library(cyclops_common STATIC src/config.cpp src/status.cpp)
target_include_directories(cyclops_common PUBLIC include)
target_link_libraries(cyclops_common PUBLIC yaml-cpp)
cyclops_set_warnings(cyclops_common)

if(BUILD_TESTING)
  cyclops_add_gtest(common_test
    SOURCES test/config_test.cpp test/geometry_test.cpp test/status_test.cpp
    LIBS cyclops_common
    LABELS unit)
endif()
