# The live Foxglove WebSocket server (foxglove.websocket.v1) on Boost.Beast: the protocol's
# messages (foxglove_encode/decode.cpp), a client's session and bounded queue, the hub that
# holds channels, services and subscriptions, and the server's thread.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(cyclops_foxglove_ws STATIC
  src/foxglove_encode.cpp src/foxglove_decode.cpp src/send_queue.cpp src/client_session.cpp
  src/server_hub.cpp src/foxglove_server.cpp)
target_include_directories(cyclops_foxglove_ws PUBLIC include PRIVATE src)
target_link_libraries(cyclops_foxglove_ws
  PUBLIC cyclops_viewer_sink cyclops_common
  PRIVATE Boost::headers Threads::Threads nlohmann_json::nlohmann_json)
cyclops_set_warnings(cyclops_foxglove_ws)

if(BUILD_TESTING)
  cyclops_add_gtest(foxglove_server_test
    SOURCES test/foxglove_protocol_test.cpp test/send_queue_test.cpp
      test/foxglove_server_test.cpp test/ws_test_client.cpp
    LIBS cyclops_foxglove_ws Boost::headers Threads::Threads nlohmann_json::nlohmann_json
    LABELS unit)
  target_include_directories(foxglove_server_test PRIVATE src)
  set_tests_properties(foxglove_server_test PROPERTIES TIMEOUT 120)

  # A server with a few channels and a service, for checks that speak the protocol from outside
  # (tests/viewers/foxglove_live_check.mjs with Foxglove's own client).
  add_executable(foxglove_sample_server test/foxglove_sample_server.cpp)
  target_link_libraries(foxglove_sample_server PRIVATE cyclops_foxglove_ws)
  cyclops_set_warnings(foxglove_sample_server)

  find_program(CYCLOPS_NODE node)
  if(NOT CYCLOPS_NODE OR NOT EXISTS "${PROJECT_SOURCE_DIR}/node_modules/@foxglove/ws-protocol")
    message(FATAL_ERROR "node or node_modules/@foxglove/ws-protocol not found: run "
      "scripts/setup.sh (it installs Node and runs npm ci)")
  endif()
  cyclops_program(_sample_server foxglove_sample_server)
  add_test(NAME foxglove_live_by_ws_protocol
    COMMAND bash "${PROJECT_SOURCE_DIR}/tests/viewers/foxglove_live_by_ws_protocol.sh"
            "${_sample_server}" "${CYCLOPS_NODE}" "${PROJECT_SOURCE_DIR}")
  set_tests_properties(foxglove_live_by_ws_protocol PROPERTIES LABELS unit TIMEOUT 60)
endif()

if(CYCLOPS_BENCHMARKS)
  # Write()'s cost to the caller and a local viewer's delivery rate (BENCH lines).
  add_executable(bench_foxglove_write test/bench_foxglove_write.cpp test/ws_test_client.cpp)
  target_link_libraries(bench_foxglove_write PRIVATE cyclops_foxglove_ws Boost::headers
    Threads::Threads nlohmann_json::nlohmann_json)
  cyclops_set_warnings(bench_foxglove_write)
endif()
