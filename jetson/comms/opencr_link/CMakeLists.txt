add_library(cyclops_opencr_link STATIC src/opencr_link.cpp src/param_names.cpp
  src/param_replies.cpp)
target_include_directories(cyclops_opencr_link PUBLIC include)
target_link_libraries(cyclops_opencr_link PUBLIC cyclops_common cyclops_link)
cyclops_set_warnings(cyclops_opencr_link)

if(BUILD_TESTING)
  cyclops_add_gtest(opencr_link_test
    SOURCES test/opencr_link_test.cpp test/param_names_test.cpp
    LIBS cyclops_opencr_link cyclops_fw_core cyclops_fw_fakes
    LABELS unit protocol)
endif()
