// Write runs on the simulator's thread for every message: once warmed up it must not touch the
// heap per message, only append to the open chunk. Counts operator new calls on the calling
// thread (the worker's own, compressing and writing chunks, are not the caller's cost).

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <new>
#include <string>

#include "cyclops/comms/viewer/mcap_writer.hpp"

namespace {
thread_local long t_allocations = 0;
}  // namespace

// Replacing the global allocation functions is what the standard allows for counting; they
// forward to malloc/free so the sanitizers still see matched pairs.
void* operator new(std::size_t size) {
  ++t_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) {
    return p;
  }
  throw std::bad_alloc();
}
// gcc's optimiser pairs the std::free below with the standard operator new it replaces, and
// warns of a mismatch that is not there: this operator new is malloc.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t /*size*/) noexcept {
  std::free(p);
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace cyclops::comms::viewer {
namespace {

TEST(McapWriter, NoHeapAllocationPerMessageAfterWarmUp) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("mcap_allocation_test_" + std::to_string(getpid()) + ".mcap"))
                               .string();
  McapOptions options;
  options.chunk_size_bytes = 64 * 1024;
  auto opened = McapWriter::Open(path, options);
  ASSERT_TRUE(opened.ok());
  McapWriter& writer = **opened;
  ChannelSpec spec;
  spec.topic = "/state";
  const ChannelId a = writer.AddChannel(spec);
  spec.topic = "/blob";
  const ChannelId b = writer.AddChannel(spec);
  const std::string json(300, 'j');
  const std::string blob(20'000, 'b');
  const auto write = [&](int i) {
    const bool big = i % 50 == 0;
    const std::string& data = big ? blob : json;
    // Out of time order now and then, as the simulator's channels may be.
    writer.Write(big ? b : a, 1'000'000LL * i + (i % 3) * 500'000, 0,
                 {reinterpret_cast<const std::uint8_t*>(data.data()), data.size()});
  };

  int i = 0;
  for (; i < 20'000; ++i) {  // the chunk pool, index vectors and buffers reach their sizes
    write(i);
  }
  const std::uint64_t chunks_before = writer.stats().chunks;
  const long allocations_before = t_allocations;
  for (; i < 60'000; ++i) {
    write(i);
  }
  const long allocations = t_allocations - allocations_before;
  ASSERT_TRUE(writer.Close().ok());
  const std::uint64_t chunks = writer.stats().chunks - chunks_before;

  // 40,000 messages in about 400 chunks: none per message; at most one per chunk handed to the
  // worker (its queue's storage).
  EXPECT_GT(chunks, 200u);
  EXPECT_LE(allocations, static_cast<long>(chunks)) << allocations << " allocations";
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace cyclops::comms::viewer
