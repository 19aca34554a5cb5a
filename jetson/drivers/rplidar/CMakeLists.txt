# The Slamtec RPLidar A3: the protocol codec and sequencing (portable), the driver over a
# ByteStream, and the emulated device's byte state machine (the program that serves it on a pty
# is apps/cyclops-rplidar-emu).
add_library(cyclops_rplidar_protocol STATIC
  src/rplidar_protocol.cpp src/rplidar_stream.cpp src/rplidar_sequencer.cpp)
target_include_directories(cyclops_rplidar_protocol PUBLIC include)
cyclops_set_warnings(cyclops_rplidar_protocol)

add_library(cyclops_rplidar STATIC src/rplidar.cpp src/rplidar_revolution.cpp)
target_include_directories(cyclops_rplidar PUBLIC include)
target_link_libraries(cyclops_rplidar PUBLIC cyclops_rplidar_protocol cyclops_common)
cyclops_set_warnings(cyclops_rplidar)

# The emulated device without I/O: the emulator program's core, and a lock-step peer in tests.
add_library(cyclops_rplidar_emulator STATIC emulator/emulated_rplidar.cpp emulator/csv_scan.cpp)
target_include_directories(cyclops_rplidar_emulator PUBLIC emulator)
target_link_libraries(cyclops_rplidar_emulator PUBLIC cyclops_rplidar_protocol cyclops_common)
cyclops_set_warnings(cyclops_rplidar_emulator)

# An emulated device's end of the cable (a pty): the emulator program's, and the served
# simulator's for its trucks' lidars and OpenCR links.
add_library(cyclops_pty_link STATIC emulator/pty_link.cpp)
target_include_directories(cyclops_pty_link PUBLIC emulator)
target_link_libraries(cyclops_pty_link PUBLIC cyclops_common)
cyclops_set_warnings(cyclops_pty_link)

if(BUILD_TESTING)
  cyclops_add_gtest(rplidar_protocol_test
    SOURCES test/rplidar_protocol_test.cpp test/rplidar_sequencer_test.cpp
    LIBS cyclops_rplidar_protocol
    LABELS unit protocol)
  cyclops_add_gtest(rplidar_driver_test
    SOURCES test/rplidar_revolution_test.cpp test/rplidar_driver_test.cpp
            test/rplidar_emulated_device_test.cpp
    LIBS cyclops_rplidar cyclops_rplidar_emulator
    LABELS unit)
endif()
