find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSERIALPORT REQUIRED IMPORTED_TARGET libserialport)

add_library(cyclops_serial STATIC src/serial_port.cpp)
target_include_directories(cyclops_serial PUBLIC include)
target_link_libraries(cyclops_serial PUBLIC cyclops_common PRIVATE PkgConfig::LIBSERIALPORT)
cyclops_set_warnings(cyclops_serial)

if(BUILD_TESTING)
  # Ptys stand in for serial ports; Debian's libserialport needs the test shim to open them.
  cyclops_add_gtest(serial_port_test
    SOURCES test/serial_port_test.cpp
    LIBS cyclops_serial
    LABELS unit
    ENVIRONMENT "${CYCLOPS_PTY_SHIM_ENV}")
endif()
