# The MCAP file writer (no C++ MCAP library is packaged in Debian): records, chunks compressed
# with zstd on a worker thread, message and chunk indexes, the summary. zlib for its CRC-32.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)  # its CRC-32
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

add_library(cyclops_mcap STATIC
  src/chunk_builder.cpp
  src/chunk_pipeline.cpp
  src/mcap_output.cpp
  src/mcap_records.cpp
  src/mcap_writer.cpp)
target_include_directories(cyclops_mcap PUBLIC include)
target_link_libraries(cyclops_mcap PUBLIC cyclops_viewer_sink cyclops_common
  PRIVATE PkgConfig::ZSTD ZLIB::ZLIB Threads::Threads)
cyclops_set_warnings(cyclops_mcap)

if(BUILD_TESTING)
  cyclops_add_gtest(mcap_writer_test
    SOURCES test/mcap_writer_test.cpp test/mcap_test_reader.cpp
    LIBS cyclops_mcap PkgConfig::ZSTD
    LABELS unit)
  # Its own program: it replaces the global operator new to count allocations.
  cyclops_add_gtest(mcap_allocation_test
    SOURCES test/mcap_allocation_test.cpp
    LIBS cyclops_mcap
    LABELS unit)

  # A file with known channels and counts, read by an independent reader (@mcap/core in Node).
  add_executable(mcap_sample test/mcap_sample.cpp)
  target_link_libraries(mcap_sample PRIVATE cyclops_mcap)
  cyclops_set_warnings(mcap_sample)

  find_program(CYCLOPS_NODE node)
  if(NOT CYCLOPS_NODE OR NOT EXISTS "${PROJECT_SOURCE_DIR}/node_modules/@mcap/core/package.json")
    message(FATAL_ERROR "node or ${PROJECT_SOURCE_DIR}/node_modules is missing (the MCAP reader "
      "test runs @mcap/core in Node): run scripts/setup.sh")
  endif()
  cyclops_program(_mcap_sample mcap_sample)
  add_test(NAME mcap_read_by_mcap_core
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test/read_by_mcap_core.sh" "${_mcap_sample}"
            "${CYCLOPS_NODE}" "${PROJECT_SOURCE_DIR}/tests/viewers/mcap_check.mjs"
            "${CMAKE_CURRENT_BINARY_DIR}/mcap_read_by_mcap_core")
  set_tests_properties(mcap_read_by_mcap_core PROPERTIES LABELS unit)
endif()

if(CYCLOPS_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_mcap_writer bench/bench_mcap_writer.cpp)
  target_link_libraries(bench_mcap_writer PRIVATE cyclops_mcap benchmark::benchmark)
  cyclops_set_warnings(bench_mcap_writer)
endif()
