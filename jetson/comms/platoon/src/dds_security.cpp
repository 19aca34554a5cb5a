#include "cyclops/comms/platoon/dds_security.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace cyclops::comms::platoon {
namespace {

// Cyclone reads each of these as a URI.
std::string FileUri(const std::string& path) {
  return "file:" + std::filesystem::absolute(path).lexically_normal().string();
}

}  // namespace

Result<SecurityFiles> SecurityFilesIn(const std::string& dir, const std::string& self) {
  namespace fs = std::filesystem;
  SecurityFiles f;
  const std::pair<std::string*, std::string> wanted[] = {
      {&f.identity_ca, "identity_ca.pem"}, {&f.identity_certificate, self + ".pem"},
      {&f.private_key, self + ".key"},     {&f.permissions_ca, "permissions_ca.pem"},
      {&f.governance, "governance.p7s"},   {&f.permissions, self + ".permissions.p7s"},
  };
  for (const auto& [field, name] : wanted) {
    const std::string path = (fs::path(dir) / name).string();
    if (!std::ifstream(path).good()) {
      return Status(StatusCode::kNotFound, "credentials: " + path +
                                               ": cannot be read (scripts/platoon-credentials.sh "
                                               "makes every member's files)");
    }
    *field = path;
  }
  return f;
}

MemberRole RoleOf(const std::string& self) {
  return self == "center" ? MemberRole::kCenter : MemberRole::kTruck;
}

std::string SecurityPluginDir() {
  if (const char* dir = std::getenv("CYCLOPS_DDS_SECURITY_DIR"); dir != nullptr && *dir != 0) {
    return dir;
  }
  return CYCLOPS_DDS_SECURITY_DIR;
}

std::vector<std::pair<std::string, std::string>> SecurityProperties(const SecurityFiles& f) {
  const std::string dir = SecurityPluginDir();
  const auto library = [&](const char* name) {
    return (std::filesystem::path(dir) / (std::string("libdds_security_") + name + ".so")).string();
  };
  return {
      {"dds.sec.auth.library.path", library("auth")},
      {"dds.sec.auth.library.init", "init_authentication"},
      {"dds.sec.auth.library.finalize", "finalize_authentication"},
      {"dds.sec.access.library.path", library("ac")},
      {"dds.sec.access.library.init", "init_access_control"},
      {"dds.sec.access.library.finalize", "finalize_access_control"},
      {"dds.sec.crypto.library.path", library("crypto")},
      {"dds.sec.crypto.library.init", "init_crypto"},
      {"dds.sec.crypto.library.finalize", "finalize_crypto"},
      {"dds.sec.auth.identity_ca", FileUri(f.identity_ca)},
      {"dds.sec.auth.identity_certificate", FileUri(f.identity_certificate)},
      {"dds.sec.auth.private_key", FileUri(f.private_key)},
      {"dds.sec.access.permissions_ca", FileUri(f.permissions_ca)},
      {"dds.sec.access.governance", FileUri(f.governance)},
      {"dds.sec.access.permissions", FileUri(f.permissions)},
  };
}

}  // namespace cyclops::comms::platoon
