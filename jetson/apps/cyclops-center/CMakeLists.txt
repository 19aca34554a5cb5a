# cyclops-center: the control centre (platoon network, dashboard, command line).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# The dashboard page is built in, so that the program serves it from anywhere.
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/dashboard/index.html" CYCLOPS_DASHBOARD_HTML)
configure_file(dashboard_html.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/generated/dashboard_html.hpp"
  @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/dashboard/index.html")

add_library(cyclops_center STATIC center_service.cpp center_viewer.cpp http_api.cpp
  foxglove_services.cpp)
target_include_directories(cyclops_center PUBLIC . PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(cyclops_center PUBLIC cyclops_platoon cyclops_viewer_channels
  cyclops_foxglove_ws cyclops_sim_track_scene nlohmann_json::nlohmann_json PkgConfig::HTTPLIB)
cyclops_set_warnings(cyclops_center)

add_executable(cyclops-center main.cpp)
target_link_libraries(cyclops-center PRIVATE cyclops_center CLI11::CLI11)
cyclops_set_warnings(cyclops-center)

if(BUILD_TESTING)
  cyclops_add_gtest(center_service_test
    SOURCES test/center_service_test.cpp
    LIBS cyclops_center
    LABELS unit distributed
    ENVIRONMENT CYCLOPS_TEST_DDS_DOMAIN=202)
endif()
