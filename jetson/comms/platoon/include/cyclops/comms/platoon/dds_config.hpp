#pragma once

// Where a platoon node's Cyclone DDS configuration comes from.

#include <cstdint>
#include <optional>
#include <string>

#include "cyclops/common/status.hpp"
#include "cyclops/comms/platoon/dds_security.hpp"

namespace cyclops::comms::platoon {

struct DdsOptions {
  // Every truck and the centre of one platoon share a domain; two platoons on one network (or
  // two tests on one machine) use two.
  std::uint32_t domain_id = 0;
  // A Cyclone DDS configuration: XML text, or a file path. Empty: config/dds/loopback.xml
  // (built in), the platoon on one machine.
  std::string config;
  // DDS Security with this member's files (PlatoonCredentials::security()); none: the open
  // platoon of a first try on one machine.
  std::optional<SecurityFiles> security;
  // The writers this node opens (a secured member may open only what its permissions grant).
  MemberRole role = MemberRole::kAny;
  // Whether this node reads the topics only a viewer needs (the trucks' poses and camera
  // previews): the control centre does, a truck does not (they are not its inputs, and a
  // camera preview is large).
  bool read_viewer_topics = false;
};

// config/dds/loopback.xml, as built in.
const std::string& LoopbackConfig();

// The configuration to give Cyclone: the built-in loopback one, the XML text as it is, or the
// file's contents. An unreadable file is an error that names it.
Result<std::string> ResolveConfig(const DdsOptions& options);

// 0..232: the domains whose ports fit below 65536.
Status ValidateDomain(std::uint32_t domain_id);

}  // namespace cyclops::comms::platoon
