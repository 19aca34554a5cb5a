# cyclops-center: the control centre (platoon network, dashboard, command line).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# The dashboard page and the plotting library it loads (uPlot, from the npm packages
# scripts/setup.sh installs) are built in, so that the program serves them from anywhere and
# the page needs nothing from the internet.
include(CyclopsEmbed)
set(_uplot_dist "${PROJECT_SOURCE_DIR}/node_modules/uplot/dist")
foreach(_file uPlot.iife.min.js uPlot.min.css)
  if(NOT EXISTS "${_uplot_dist}/${_file}")
    message(FATAL_ERROR "${_uplot_dist}/${_file} is missing: the dashboard serves uPlot from the "
      "npm packages; run scripts/setup.sh (it runs npm ci)")
  endif()
endforeach()
set(_embedded "${CMAKE_CURRENT_BINARY_DIR}/generated")
cyclops_embed_file(INPUT "${CMAKE_CURRENT_SOURCE_DIR}/dashboard/index.html"
  OUTPUT "${_embedded}/dashboard_html.hpp" NAME kDashboardHtml NAMESPACE cyclops::apps)
cyclops_embed_file(INPUT "${_uplot_dist}/uPlot.iife.min.js"
  OUTPUT "${_embedded}/uplot_js.hpp" NAME kUplotJs NAMESPACE cyclops::apps)
cyclops_embed_file(INPUT "${_uplot_dist}/uPlot.min.css"
  OUTPUT "${_embedded}/uplot_css.hpp" NAME kUplotCss NAMESPACE cyclops::apps)

add_library(cyclops_center STATIC center_service.cpp center_viewer.cpp http_api.cpp
  foxglove_services.cpp
  "${_embedded}/dashboard_html.hpp" "${_embedded}/uplot_js.hpp" "${_embedded}/uplot_css.hpp")
target_include_directories(cyclops_center PUBLIC . PRIVATE "${_embedded}")
target_link_libraries(cyclops_center PUBLIC cyclops_platoon cyclops_viewer_channels
  cyclops_foxglove_ws cyclops_sim_track_scene nlohmann_json::nlohmann_json PkgConfig::HTTPLIB)
cyclops_set_warnings(cyclops_center)

add_executable(cyclops-center main.cpp)
target_link_libraries(cyclops-center PRIVATE cyclops_center CLI11::CLI11)
cyclops_set_warnings(cyclops-center)

if(BUILD_TESTING)
  cyclops_add_gtest(center_service_test
    SOURCES test/center_service_test.cpp test/http_api_test.cpp
    LIBS cyclops_center
    LABELS unit distributed
    ENVIRONMENT CYCLOPS_TEST_DDS_DOMAIN=202)
  target_compile_definitions(center_service_test PRIVATE
    CYCLOPS_DASHBOARD_HTML_FILE="${CMAKE_CURRENT_SOURCE_DIR}/dashboard/index.html"
    CYCLOPS_UPLOT_JS_FILE="${_uplot_dist}/uPlot.iife.min.js"
    CYCLOPS_UPLOT_CSS_FILE="${_uplot_dist}/uPlot.min.css")
endif()
