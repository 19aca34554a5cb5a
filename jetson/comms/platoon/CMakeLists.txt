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
  src/wire.cpp src/dds_node.cpp src/dds_transport.cpp src/peer_table.cpp src/dds_config.cpp
  src/dds_security.cpp src/credentials.cpp)
target_include_directories(cyclops_platoon PUBLIC include)
# DDS Security's plugins: Debian ships them in a private folder of libddsc0debian, which no
# loader searches; the programs name them by path (CYCLOPS_DDS_SECURITY_DIR overrides it).
find_path(CYCLOPS_DDS_SECURITY_DIR libdds_security_auth.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/libddsc0debian
  NO_DEFAULT_PATH)
if(NOT CYCLOPS_DDS_SECURITY_DIR)
  message(FATAL_ERROR "Cyclone DDS's security plugins (libdds_security_auth.so) not found: "
    "Debian's libddsc0debian has them; set CYCLOPS_DDS_SECURITY_DIR to their folder")
endif()
# A cross build finds them in its sysroot; the program loads them from the target's own root.
set(_dds_security_dir "${CYCLOPS_DDS_SECURITY_DIR}")
if(CMAKE_SYSROOT)
  string(REGEX REPLACE "^${CMAKE_SYSROOT}" "" _dds_security_dir "${_dds_security_dir}")
endif()
target_compile_definitions(cyclops_platoon PRIVATE
  CYCLOPS_DDS_SECURITY_DIR="${_dds_security_dir}")
target_link_libraries(cyclops_platoon
  PUBLIC cyclops_interfaces cyclops_common cyclops_platoon_types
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
  # DDS Security with Debian's plugins: each member a process of its own (security_member).
  add_executable(security_member test/security_member.cpp)
  target_link_libraries(security_member PRIVATE cyclops_platoon)
  cyclops_set_warnings(security_member)
  cyclops_add_gtest(platoon_security_test
    SOURCES test/security_test.cpp
    LIBS cyclops_platoon
    LABELS distributed
    ENVIRONMENT CYCLOPS_TEST_DDS_DOMAIN=203)
  cyclops_program(_member security_member)
  target_compile_definitions(platoon_security_test PRIVATE
    CYCLOPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CYCLOPS_SECURITY_MEMBER="${_member}")
  add_dependencies(platoon_security_test security_member)
endif()
