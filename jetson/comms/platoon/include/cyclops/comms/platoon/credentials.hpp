#pragma once

// A platoon member's credentials (scripts/platoon-credentials.sh): DDS Security's files for
// this member (security(): authentication, access control, encryption, which DDS does), and
// the identity certificates of every member, checked against the identity CA on loading and
// known by their common names (center, LV, FV1, ...).
//
// One thing DDS Security does not do is tie a sample to its writer's identity inside a topic:
// its access control is per topic, so any truck allowed to write rt/cyclops/truck_state may
// write any truck's state. So each truck signs its states with its identity key (ECDSA P-256),
// and a receiver accepts a state only under the certificate of the truck it names: a genuine
// truck cannot pose as another. Commands need no signature: only the centre's permissions
// grant the command topic.

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "cyclops/common/status.hpp"
#include "cyclops/comms/platoon/dds_config.hpp"
#include "cyclops/comms/platoon/dds_security.hpp"
#include "cyclops/comms/platoon/wire.hpp"

namespace cyclops::comms::platoon {

// An ECDSA P-256 signature: r and s, 32 bytes each, big-endian.
using Signature = std::array<std::uint8_t, 64>;

class PlatoonCredentials {
 public:
  // `dir`: identity_ca.pem, <self>.key, every <name>.pem the identity CA signed (others are
  // refused with the reason), and this member's DDS Security files. `self`: "center", "LV",
  // "FV1", ...
  static Result<std::shared_ptr<const PlatoonCredentials>> Load(const std::string& dir,
                                                                const std::string& self);
  ~PlatoonCredentials();
  PlatoonCredentials(const PlatoonCredentials&) = delete;
  PlatoonCredentials& operator=(const PlatoonCredentials&) = delete;

  Signature Sign(std::span<const std::uint8_t> bytes) const;
  // True if `signer`'s certificate is known and the signature is its, over `bytes`.
  bool Verify(const std::string& signer, std::span<const std::uint8_t> bytes,
              const Signature& signature) const;

  const std::string& self() const { return self_; }
  std::vector<std::string> known() const;
  const SecurityFiles& security() const { return security_; }

 private:
  PlatoonCredentials() = default;
  struct Key;
  std::string self_;
  SecurityFiles security_;
  std::unique_ptr<Key> own_;
  std::map<std::string, std::unique_ptr<Key>> peers_;
};

// What is signed: every field but the signature, little-endian, after a tag naming the type
// (so that a state's signature never passes for an event's).
std::vector<std::uint8_t> SignedBytes(const WireState& state);
std::vector<std::uint8_t> SignedBytes(const WireEvent& event);

void SignInPlace(const PlatoonCredentials& credentials, WireState& state);
void SignInPlace(const PlatoonCredentials& credentials, WireEvent& event);
// The state or event must be its truck's (TruckName(truck_id)).
bool Authentic(const PlatoonCredentials& credentials, const WireState& state);
bool Authentic(const PlatoonCredentials& credentials, const WireEvent& event);

// The DDS options of the member these credentials are: security on, its role's writers.
DdsOptions Secured(DdsOptions options, const PlatoonCredentials& credentials);

}  // namespace cyclops::comms::platoon
