add_library(cyclops_framing STATIC
  src/cobs.cpp
  src/crc32.cpp
  src/frame.cpp
  src/frame_decoder.cpp
  src/sequence.cpp)
target_include_directories(cyclops_framing PUBLIC include)
cyclops_set_warnings(cyclops_framing)

if(BUILD_TESTING AND NOT CYCLOPS_BARE_METAL)
  cyclops_add_gtest(framing_test
    SOURCES test/crc32_test.cpp test/cobs_test.cpp test/frame_test.cpp
            test/frame_decoder_test.cpp test/sequence_test.cpp
    LIBS cyclops_framing
    LABELS unit protocol)
endif()
