add_library(cyclops_link STATIC src/endpoint.cpp src/protocol.cpp)
target_include_directories(cyclops_link PUBLIC include)
target_link_libraries(cyclops_link PUBLIC cyclops_framing cyclops_link_proto)
cyclops_set_warnings(cyclops_link)

if(BUILD_TESTING AND NOT CYCLOPS_BARE_METAL)
  cyclops_add_gtest(link_codec_test
    SOURCES test/codec_test.cpp test/endpoint_test.cpp test/property_test.cpp
    LIBS cyclops_link
    LABELS unit protocol)
endif()
