// One platoon member for the DDS Security tests (security_test.cpp), in a process of its own:
// Cyclone DDS takes one security identity a domain and process, so each member the tests pit
// against another runs here. It does one thing for a while and prints what came of it.
//
//   security_member --domain N (--credentials DIR --self NAME [--dds-only] | --open)
//                   [--seconds S] ACTION
//     --dds-only: give Cyclone the member's files without this program's own checks of them
//     (what a stranger's own program would do)
//     create [--any-writer]   open the node (--any-writer: every writer, whatever the role)
//     command                 write e-stops, a command every 10 ms
//     state --as ID           write states of truck ID, signed with this member's key
//     listen --truck ID       be truck ID's transport: count e-stops, states by truck, refusals
//     overhear                count the states that reach this node at all
// Every state and command carries kMarker as its speed, which the capture test looks for.

#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "cyclops/comms/platoon/credentials.hpp"
#include "cyclops/comms/platoon/dds_transport.hpp"

namespace {

using namespace cyclops;
using namespace cyclops::comms::platoon;

constexpr double kMarker = 1.2345678901234567;

struct Args {
  std::uint32_t domain = 0;
  std::string credentials;
  std::string self;
  bool open = false;
  bool dds_only = false;
  double seconds = 2.0;
  std::string action;
  bool any_writer = false;
  std::uint32_t as = 0;
  std::uint32_t truck = 0;
};

std::optional<Args> Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    const auto value = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (k == "--domain") {
      a.domain = static_cast<std::uint32_t>(std::stoul(value()));
    } else if (k == "--credentials") {
      a.credentials = value();
    } else if (k == "--self") {
      a.self = value();
    } else if (k == "--open") {
      a.open = true;
    } else if (k == "--dds-only") {
      a.dds_only = true;
    } else if (k == "--seconds") {
      a.seconds = std::stod(value());
    } else if (k == "--any-writer") {
      a.any_writer = true;
    } else if (k == "--as") {
      a.as = static_cast<std::uint32_t>(std::stoul(value()));
    } else if (k == "--truck") {
      a.truck = static_cast<std::uint32_t>(std::stoul(value()));
    } else if (a.action.empty()) {
      a.action = k;
    } else {
      return std::nullopt;
    }
  }
  if (a.action.empty() || (a.open == !a.credentials.empty())) {
    return std::nullopt;
  }
  return a;
}

template <class F>
void For(double seconds, F&& each) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    each();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

int Run(const Args& a) {
  std::shared_ptr<const PlatoonCredentials> credentials;
  DdsOptions options;
  options.domain_id = a.domain;
  if (a.dds_only) {
    auto files = SecurityFilesIn(a.credentials, a.self);
    if (!files.ok()) {
      std::printf("refused: %s\n", files.status().message().c_str());
      return 1;
    }
    options.security = *files;
    options.role = RoleOf(a.self);
  } else if (!a.open) {
    auto loaded = PlatoonCredentials::Load(a.credentials, a.self);
    if (!loaded.ok()) {
      std::printf("refused: %s\n", loaded.status().message().c_str());
      return 1;
    }
    credentials = *loaded;
    options = Secured(options, *credentials);
  }
  if (a.any_writer) {
    options.role = MemberRole::kAny;
  }
  auto node = PlatoonNode::Create(options);
  if (!node.ok()) {
    std::printf("refused: %s\n", node.status().message().c_str());
    return 1;
  }
  SteadyClock clock;
  if (a.action == "create") {
    std::printf("created\n");
  } else if (a.action == "command") {
    CenterCommand c;
    c.emergency_stop = true;
    c.target_speed_mps = kMarker;
    std::uint64_t written = 0;
    std::uint64_t failed = 0;
    For(a.seconds, [&] {
      c.sequence += 1;
      ((*node)->Write(ToWire(c, "security_member", WallClockNs())).ok() ? written : failed) += 1;
    });
    std::printf("written %llu failed %llu\n", static_cast<unsigned long long>(written),
                static_cast<unsigned long long>(failed));
  } else if (a.action == "state") {
    PlatoonState s;
    s.truck_id = a.as;
    s.speed_mps = kMarker;
    std::uint64_t written = 0;
    For(a.seconds, [&] {
      s.sequence += 1;
      WireState wire = ToWire(s, WallClockNs());
      if (credentials) {
        SignInPlace(*credentials, wire);
      }
      if ((*node)->Write(wire).ok()) {
        ++written;
      }
    });
    std::printf("written %llu\n", static_cast<unsigned long long>(written));
  } else if (a.action == "listen") {
    DdsPlatoonTransport transport(**node, clock, a.truck, credentials);
    std::uint64_t estops = 0;
    std::map<std::uint32_t, std::uint64_t> states;
    For(a.seconds, [&] {
      for (const auto& m : transport.Receive()) {
        if (const auto* c = std::get_if<CenterCommand>(&m)) {
          estops += c->emergency_stop ? 1 : 0;
        } else if (const auto* s = std::get_if<PlatoonState>(&m)) {
          ++states[s->truck_id];
        }
      }
    });
    std::printf("estops %llu unauthenticated %llu states", static_cast<unsigned long long>(estops),
                static_cast<unsigned long long>(transport.counters().unauthenticated));
    for (const auto& [id, n] : states) {
      std::printf(" %u:%llu", id, static_cast<unsigned long long>(n));
    }
    std::printf("\n");
  } else if (a.action == "overhear") {
    std::uint64_t heard = 0;
    For(a.seconds, [&] { heard += (*node)->TakeStates().size(); });
    std::printf("overheard %llu\n", static_cast<unsigned long long>(heard));
  } else {
    std::fprintf(stderr, "security_member: no action '%s'\n", a.action.c_str());
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::optional<Args> args = Parse(argc, argv);
  if (!args) {
    std::fprintf(stderr,
                 "usage: security_member --domain N (--credentials DIR --self NAME [--dds-only] | "
                 "--open) "
                 "[--seconds S] (create [--any-writer] | command | state --as ID | listen "
                 "--truck ID | overhear)\n");
    return 2;
  }
  return Run(*args);
}
