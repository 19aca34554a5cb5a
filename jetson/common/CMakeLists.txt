add_library(cyclops_common STATIC src/status.cpp)
target_include_directories(cyclops_common PUBLIC include)
cyclops_set_warnings(cyclops_common)

if(BUILD_TESTING)
  cyclops_add_gtest(common_test
    SOURCES test/status_test.cpp
    LIBS cyclops_common
    LABELS unit)
endif()
