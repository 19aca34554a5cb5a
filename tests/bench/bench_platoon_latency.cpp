// V2V latency on the platoon network: a truck's state, published by one process, delivered to
// a subscriber in another, over Cyclone DDS on loopback with the platoon's QoS and the built-in
// loopback configuration. Latency is the subscriber's wall clock at delivery minus the
// publisher's stamp (one machine, one clock). 2000 states at 500 Hz after discovery.
// Prints BENCH lines: the median, p99 and max in microseconds, and the samples lost. With
// credentials the two are LV and FV1 of a secured platoon (DDS Security as the governance
// says, encrypted by default) and each state is signed and verified as the trucks do; the
// figures are named _secure.
//
//   usage: bench_platoon_latency [domain (default 220)] [credentials directory]
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "cyclops/comms/platoon/credentials.hpp"
#include "cyclops/comms/platoon/dds_transport.hpp"

namespace {

using cyclops::comms::platoon::DdsOptions;
using cyclops::comms::platoon::PlatoonCredentials;
using cyclops::comms::platoon::PlatoonNode;
using cyclops::comms::platoon::WallClockNs;
using cyclops::comms::platoon::WireState;

constexpr std::uint32_t kSamples = 2000;
constexpr auto kPeriod = std::chrono::microseconds(2000);
constexpr std::uint32_t kLastMarker = 0xFFFF'FFFFu;

using Credentials = std::shared_ptr<const PlatoonCredentials>;

// The member `self` of the platoon in `dir` (none without a directory), and its options.
bool Member(const std::string& dir, const char* self, DdsOptions& options,
            Credentials& credentials) {
  if (dir.empty()) {
    return true;
  }
  auto loaded = PlatoonCredentials::Load(dir, self);
  if (!loaded.ok()) {
    std::fprintf(stderr, "bench_platoon_latency: %s\n", loaded.status().message().c_str());
    return false;
  }
  credentials = *loaded;
  options = cyclops::comms::platoon::Secured(options, *credentials);
  return true;
}

// The child: every latency, in nanoseconds, to the pipe.
int Subscribe(DdsOptions options, const std::string& dir, int out) {
  Credentials credentials;
  if (!Member(dir, "FV1", options, credentials)) {
    return 1;
  }
  auto node = PlatoonNode::Create(options);
  if (!node.ok()) {
    std::fprintf(stderr, "subscriber: %s\n", node.status().message().c_str());
    return 1;
  }
  std::vector<std::int64_t> latencies;
  latencies.reserve(kSamples);
  bool done = false;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!done && std::chrono::steady_clock::now() < give_up) {
    (*node)->WaitForData(std::chrono::milliseconds(100));
    for (const auto& r : (*node)->TakeStates()) {
      if (r.data.sequence_number == kLastMarker) {
        done = true;
        continue;
      }
      if (credentials && !cyclops::comms::platoon::Authentic(*credentials, r.data)) {
        continue;  // counted as lost
      }
      latencies.push_back(WallClockNs() - r.source_ns);  // verified: its cost counts
    }
  }
  const auto bytes = static_cast<ssize_t>(latencies.size() * sizeof(std::int64_t));
  return write(out, latencies.data(), static_cast<std::size_t>(bytes)) == bytes ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  DdsOptions options;
  options.domain_id = argc > 1 ? static_cast<std::uint32_t>(std::stoul(argv[1])) : 220;
  const std::string dir = argc > 2 ? argv[2] : "";
  const char* suffix = dir.empty() ? "" : "_secure";
  int fds[2];
  if (pipe(fds) != 0) {
    return 1;
  }
  // Forked before any DDS entity exists: the child is a participant of its own process.
  const pid_t child = fork();
  if (child == 0) {
    close(fds[0]);
    _exit(Subscribe(options, dir, fds[1]));
  }
  close(fds[1]);
  Credentials credentials;
  if (!Member(dir, "LV", options, credentials)) {
    return 1;
  }
  auto node = PlatoonNode::Create(options);
  if (!node.ok()) {
    std::fprintf(stderr, "bench_platoon_latency: %s\n", node.status().message().c_str());
    return 1;
  }
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while ((*node)->matched().state_readers == 0 && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if ((*node)->matched().state_readers == 0) {
    std::fprintf(stderr, "bench_platoon_latency: the subscriber was not discovered\n");
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // discovery settles
  WireState s{};
  s.truck_id = 0;
  auto next = std::chrono::steady_clock::now();
  for (std::uint32_t i = 1; i <= kSamples; ++i) {
    std::this_thread::sleep_until(next);
    next += kPeriod;
    s.sequence_number = i;
    s.stamp_ns = WallClockNs();
    if (credentials) {
      cyclops::comms::platoon::SignInPlace(*credentials, s);
    }
    (void)(*node)->Write(s);
  }
  // The marker, a few times: the topic is best effort.
  for (int k = 0; k < 20; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    s.sequence_number = kLastMarker;
    s.stamp_ns = WallClockNs();
    (void)(*node)->Write(s);
  }
  std::vector<std::int64_t> latencies;
  std::int64_t value = 0;
  while (read(fds[0], &value, sizeof value) == static_cast<ssize_t>(sizeof value)) {
    latencies.push_back(value);
  }
  int status = 0;
  waitpid(child, &status, 0);
  if (latencies.empty() || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "bench_platoon_latency: the subscriber failed\n");
    return 1;
  }
  std::sort(latencies.begin(), latencies.end());
  const auto at = [&](double q) {
    const auto i = static_cast<std::size_t>(q * static_cast<double>(latencies.size() - 1));
    return static_cast<double>(latencies[i]) * 1e-3;
  };
  std::printf("BENCH platoon_state_latency_median%s %.1f us\n", suffix, at(0.5));
  std::printf("BENCH platoon_state_latency_p99%s %.1f us\n", suffix, at(0.99));
  std::printf("BENCH platoon_state_latency_max%s %.1f us\n", suffix, at(1.0));
  std::printf("BENCH platoon_state_lost%s %zu samples\n", suffix, kSamples - latencies.size());
  return 0;
}
