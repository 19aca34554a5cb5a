#pragma once

// DDS Security for a platoon node: the files a member loads (scripts/platoon-credentials.sh
// makes them) and what Cyclone DDS is told, so that it loads Debian's three OMG plugins
// (libddsc0debian's dds_security_auth, _ac and _crypto) with them. With them a participant
// joins only a platoon whose identity CA issued its certificate, may write and read only what
// its permissions grant (the centre writes commands; the trucks write states and events), and
// its traffic is encrypted as the governance says.

#include <string>
#include <vector>

#include "cyclops/common/status.hpp"

namespace cyclops::comms::platoon {

// Which writers a member opens: DDS Security refuses a writer its permissions do not grant.
enum class MemberRole {
  kAny,     // every writer (no security: a test, the simulator's loopback platoon)
  kCenter,  // the platoon's commands
  kTruck,   // states and events
};

struct SecurityFiles {
  std::string identity_ca;           // identity_ca.pem
  std::string identity_certificate;  // <self>.pem
  std::string private_key;           // <self>.key
  std::string permissions_ca;        // permissions_ca.pem
  std::string governance;            // governance.p7s
  std::string permissions;           // <self>.permissions.p7s
};

// The files of member `self` (center, LV, FV1, ...) in `dir`; a missing or unreadable one is
// an error that names it.
Result<SecurityFiles> SecurityFilesIn(const std::string& dir, const std::string& self);

// The member's role by its name: the centre, or a truck.
MemberRole RoleOf(const std::string& self);

// Where the plugins are: CYCLOPS_DDS_SECURITY_DIR when set, else the folder this build found
// them in (Debian's multiarch libddsc0debian/).
std::string SecurityPluginDir();

// The participant properties (name, value) that enable DDS Security with `files`: the
// plugins' libraries and entry points, the CAs, the identity, the governance and permissions.
std::vector<std::pair<std::string, std::string>> SecurityProperties(const SecurityFiles& files);

}  // namespace cyclops::comms::platoon
