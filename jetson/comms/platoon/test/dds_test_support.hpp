#pragma once

// Helpers for the tests that run real Cyclone DDS nodes over loopback: a domain of the test's
// own (CYCLOPS_TEST_DDS_DOMAIN, set per test by CMake, so that tests running side by side do
// not hear each other) and waiting, with a deadline, for discovery or delivery.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <thread>

#include "cyclops/comms/platoon/dds_node.hpp"

namespace cyclops::comms::platoon::testing {

inline DdsOptions TestDomain() {
  DdsOptions o;
  const char* domain = std::getenv("CYCLOPS_TEST_DDS_DOMAIN");
  o.domain_id = domain != nullptr ? static_cast<std::uint32_t>(std::stoul(domain)) : 201;
  return o;
}

// Polls `done` every 5 ms until it holds or `limit` passes; returns whether it held.
inline bool WaitFor(const std::function<bool()>& done,
                    std::chrono::milliseconds limit = std::chrono::seconds(5)) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (done()) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return done();
}

// A node on the test's domain, or null with the reason on stderr.
inline std::unique_ptr<PlatoonNode> MakeNode() {
  auto node = PlatoonNode::Create(TestDomain());
  if (!node.ok()) {
    std::fprintf(stderr, "MakeNode: %s\n", node.status().message().c_str());
    return nullptr;
  }
  return std::move(node).value();
}

}  // namespace cyclops::comms::platoon::testing
