# The platoon network on Eclipse Cyclone DDS: proto/platoon.idl compiled by idlc, typed nodes
# with the topics' QoS, and cyclops-truck's PlatoonTransport over them.
find_package(CycloneDDS REQUIRED)
find_package(OpenSSL 3 REQUIRED)

idlc_generate(TARGET cyclops_platoon_idl FILES "${PROJECT_SOURCE_DIR}/proto/platoon.idl"
  DEFAULT_EXTENSIBILITY appendable)
# The generated C, compiled once, without our warnings (it is idlc's code, not ours).
add_library(cyclops_platoon_types STATIC)
target_link_libraries(cyclops_platoon_types PRIVATE cyclops_platoon_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(cyclops_platoon_types SYSTEM PUBLIC "${CMAKE_CURRENT_BINARY_DIR}")

add_library(cyclops_platoon STATIC
  src/wire.cpp src/dds_node.cpp src/dds_transport.cpp src/peer_table.cpp src/dds_config.cpp src/credentials.cpp)
target_include_directories(cyclops_platoon PUBLIC include)
target_link_libraries(cyclops_platoon
  PUBLIC cyclops_truck_perception cyclops_common cyclops_platoon_types
  PRIVATE OpenSSL::Crypto)
# The loopback configuration is built in, so that an installed program needs no file.
file(READ "${PROJECT_SOURCE_DIR}/config/dds/loopback.xml" CYCLOPS_LOOPBACK_XML)
configure_file(src/loopback_xml.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/generated/loopback_xml.hpp"
  @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  "${PROJECT_SOURCE_DIR}/config/dds/loopback.xml")
target_include_directories(cyclops_platoon PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
cyclops_set_warnings(cyclops_platoon)

if(BUILD_TESTING)
  cyclops_add_gtest(platoon_wire_test
    SOURCES test/wire_test.cpp test/peer_table_test.cpp
    LIBS cyclops_platoon
    LABELS unit)
  cyclops_add_gtest(platoon_dds_test
    SOURCES test/dds_node_test.cpp test/dds_transport_test.cpp test/credentials_test.cpp
    LIBS cyclops_platoon
    LABELS unit distributed
    ENVIRONMENT CYCLOPS_TEST_DDS_DOMAIN=201)
  target_compile_definitions(platoon_dds_test PRIVATE CYCLOPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
