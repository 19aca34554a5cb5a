// The tracker must not touch the heap per scan once warmed up (a 10-15 Hz loop on the Jetson
// next to the camera pipeline). Counts global operator new calls around steady-state scans.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "cyclops/perception/lidar_tracker.hpp"
#include "scan_fixture.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// Replacing the global allocation functions is what the standard allows for counting; they
// forward to malloc/free so the sanitizers still see matched pairs.
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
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

namespace cyclops::perception {
namespace {

TEST(LidarTracker, NoHeapAllocationPerScanAfterWarmUp) {
  // Rendered beforehand: the scenes allocate, the tracker must not. The trailer surges and
  // weaves a little, the next lane and a barrier add clutter.
  std::vector<lidar_test::SyntheticScan> scans;
  for (int k = 0; k < 60; ++k) {
    std::vector<sim::Segment2> world =
        lidar_test::Box({0.8 + 0.05 * std::sin(0.2 * k), 0.02 * std::cos(0.3 * k)}, 0.0);
    lidar_test::Append(world, lidar_test::Box({0.5, 0.35}, 0.2));
    lidar_test::Append(world, {{{0.2, -0.5}, {5.0, -0.5}}});
    scans.push_back(lidar_test::Render(world, 1600));
  }
  const long at_start = g_allocations.load();
  LidarTracker tracker;
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(tracker.Update(scans[static_cast<std::size_t>(k)].View(0.1 * k)).ok());
  }
  const long before = g_allocations.load();
  ASSERT_GT(before - at_start, 0);  // the counter does count: warm-up sizes the buffers
  for (int k = 10; k < 60; ++k) {
    const Result<TrailerTrack> r = tracker.Update(scans[static_cast<std::size_t>(k)].View(0.1 * k));
    ASSERT_TRUE(r.ok());
    ASSERT_TRUE(r->valid);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace cyclops::perception
