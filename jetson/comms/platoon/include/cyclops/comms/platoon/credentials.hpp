#pragma once

// A platoon's credentials (scripts/platoon-credentials.sh): its CA, this node's Ed25519 key,
// and the certificates of the centre and the trucks, each checked against the CA on loading
// and known by its common name ("cyclops center", "cyclops LV", "cyclops FV1", ...). Nodes sign
// what they publish; a receiver accepts a truck's state only under that truck's certificate
// and a command only under the centre's, so a stranger on the network, or a truck posing as
// another, can neither move nor stop anyone.
//
// This authenticates, it does not encrypt: anyone on the network can still read the platoon.
// DDS Security would do both, but Debian 12 ships none of its plugins (docs/platoon-network.md).

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "cyclops/common/status.hpp"
#include "cyclops/comms/platoon/wire.hpp"

namespace cyclops::comms::platoon {

using Signature = std::array<std::uint8_t, 64>;

class PlatoonCredentials {
 public:
  // `dir`: ca.pem, <self>.key, and every <name>.pem the CA signed (others are refused with the
  // reason). `self`: "center", "LV", "FV1", ...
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

 private:
  PlatoonCredentials() = default;
  struct Key;
  std::string self_;
  std::unique_ptr<Key> own_;
  std::map<std::string, std::unique_ptr<Key>> peers_;
};

// What is signed: every field but the signature, little-endian, after a tag that keeps a
// state's signature from passing for a command's.
std::vector<std::uint8_t> SignedBytes(const WireState& state);
std::vector<std::uint8_t> SignedBytes(const WireCommand& command);

void SignInPlace(const PlatoonCredentials& credentials, WireState& state);
void SignInPlace(const PlatoonCredentials& credentials, WireCommand& command);
// The state must be its truck's (TruckName(truck_id)), the command the centre's.
bool Authentic(const PlatoonCredentials& credentials, const WireState& state);
bool Authentic(const PlatoonCredentials& credentials, const WireCommand& command);

}  // namespace cyclops::comms::platoon
