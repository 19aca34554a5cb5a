// net_delay: delays every packet of a network namespace's NFQUEUE queue by a fixed time plus
// uniform jitter, for the distributed simulation's --delay (scripts/distributed-sim.sh). This
// machine's kernel has no netem; it has NFQUEUE, whose packets wait in the kernel until a
// program gives each its verdict. This one accepts each packet once its time has come, in
// the order the times come (jitter reorders, as a real network's does).
//
// Fail-open: the queue is asked to accept what it cannot hold (NFQA_CFG_F_FAIL_OPEN), and the
// iptables rule that feeds it should carry --queue-bypass, so that the traffic flows undelayed
// if this program is not running. It stops on SIGINT or SIGTERM, accepting what it holds.
//
//   net_delay --queue N --delay-ms D [--jitter-ms J] [--seed S]
//   e.g. iptables -A OUTPUT -j NFQUEUE --queue-num 0 --queue-bypass   (and INPUT)

#include <arpa/inet.h>
#include <linux/netfilter.h>
#include <poll.h>
#include <unistd.h>

extern "C" {
#include <libnetfilter_queue/libnetfilter_queue.h>
}

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <queue>
#include <random>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

struct Held {
  Clock::time_point due;
  std::uint32_t id;
  bool operator>(const Held& o) const { return due > o.due; }
};

struct Delay {
  double delay_ms = 0.0;
  double jitter_ms = 0.0;
  std::mt19937_64 random;
  std::priority_queue<Held, std::vector<Held>, std::greater<>> held;
  std::uint64_t packets = 0;
  // Said at the end: a verdict the kernel refused, a read that failed (ENOBUFS: the queue
  // overflowed, and what it could not hold passed undelayed, by the fail-open flag).
  std::uint64_t verdicts_refused = 0;
  std::uint64_t reads_failed = 0;
};

volatile std::sig_atomic_t g_stop = 0;

void OnSignal(int) {
  g_stop = 1;
}

int OnPacket(nfq_q_handle* /*queue*/, nfgenmsg* /*message*/, nfq_data* data, void* context) {
  auto& d = *static_cast<Delay*>(context);
  const nfqnl_msg_packet_hdr* header = nfq_get_msg_packet_hdr(data);
  if (header == nullptr) {
    return 0;
  }
  std::uniform_real_distribution<double> spread(-d.jitter_ms, d.jitter_ms);
  const double ms = std::max(0.0, d.delay_ms + (d.jitter_ms > 0.0 ? spread(d.random) : 0.0));
  d.held.push({Clock::now() + std::chrono::microseconds(static_cast<long long>(ms * 1e3)),
               ntohl(header->packet_id)});
  ++d.packets;
  return 0;
}

void Release(nfq_q_handle* queue, Delay& d, bool all) {
  const Clock::time_point now = Clock::now();
  while (!d.held.empty() && (all || d.held.top().due <= now)) {
    if (nfq_set_verdict(queue, d.held.top().id, NF_ACCEPT, 0, nullptr) < 0) {
      ++d.verdicts_refused;
    }
    d.held.pop();
  }
}

std::optional<double> Number(const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  return end != text && *end == '\0' && v >= 0.0 ? std::optional(v) : std::nullopt;
}

int Usage() {
  std::fprintf(stderr,
               "usage: net_delay --queue N --delay-ms D [--jitter-ms J] [--seed S]\n"
               "  holds each packet of NFQUEUE queue N for D ms, plus or minus up to J ms\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  Delay d;
  std::optional<double> queue_number;
  std::optional<double> delay;
  std::uint64_t seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const std::optional<double> value = Number(argv[i + 1]);
    if (!value) {
      return Usage();
    }
    if (key == "--queue") {
      queue_number = value;
    } else if (key == "--delay-ms") {
      delay = value;
    } else if (key == "--jitter-ms") {
      d.jitter_ms = *value;
    } else if (key == "--seed") {
      seed = static_cast<std::uint64_t>(*value);
    } else {
      return Usage();
    }
  }
  if (!queue_number || !delay || argc % 2 == 0) {
    return Usage();
  }
  d.delay_ms = *delay;
  d.random.seed(seed);

  nfq_handle* handle = nfq_open();
  if (handle == nullptr) {
    std::fprintf(stderr, "net_delay: cannot open netfilter queue (root, in the namespace): %s\n",
                 std::strerror(errno));
    return 1;
  }
  nfq_q_handle* queue =
      nfq_create_queue(handle, static_cast<std::uint16_t>(*queue_number), &OnPacket, &d);
  if (queue == nullptr) {
    std::fprintf(stderr, "net_delay: cannot bind queue %.0f: %s\n", *queue_number,
                 std::strerror(errno));
    nfq_close(handle);
    return 1;
  }
  // Only the packet's id is needed: the kernel keeps the packet.
  nfq_set_mode(queue, NFQNL_COPY_META, 0);
  nfq_set_queue_maxlen(queue, 65536);
  nfq_set_queue_flags(queue, NFQA_CFG_F_FAIL_OPEN, NFQA_CFG_F_FAIL_OPEN);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::printf("net_delay: queue %.0f, %.1f ms +- %.1f ms\n", *queue_number, d.delay_ms,
              d.jitter_ms);
  std::fflush(stdout);

  const int fd = nfq_fd(handle);
  std::vector<char> buffer(0x10000);
  while (g_stop == 0) {
    int wait_ms = 100;
    if (!d.held.empty()) {
      // Rounded up: poll counts milliseconds, and waking early only spins.
      const auto until_us =
          std::chrono::duration_cast<std::chrono::microseconds>(d.held.top().due - Clock::now())
              .count();
      wait_ms = static_cast<int>(std::max<long long>(0, (until_us + 999) / 1000));
    }
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, wait_ms) > 0 && (p.revents & POLLIN) != 0) {
      const ssize_t n = ::recv(fd, buffer.data(), buffer.size(), MSG_DONTWAIT);
      if (n > 0) {
        nfq_handle_packet(handle, buffer.data(), static_cast<int>(n));
      } else if (n < 0 && errno != EAGAIN && errno != EINTR) {
        ++d.reads_failed;
      }
    }
    Release(queue, d, false);
  }
  Release(queue, d, true);
  std::printf("net_delay: %llu packets delayed, %llu verdicts refused, %llu reads failed\n",
              static_cast<unsigned long long>(d.packets),
              static_cast<unsigned long long>(d.verdicts_refused),
              static_cast<unsigned long long>(d.reads_failed));
  nfq_destroy_queue(queue);
  nfq_close(handle);
  return 0;
}
