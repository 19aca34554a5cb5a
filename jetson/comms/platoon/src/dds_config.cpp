#include "cyclops/comms/platoon/dds_config.hpp"

#include <fstream>
#include <sstream>

#include "loopback_xml.hpp"

namespace cyclops::comms::platoon {

const std::string& LoopbackConfig() {
  static const std::string xml(kLoopbackXml);
  return xml;
}

Result<std::string> ResolveConfig(const DdsOptions& options) {
  const std::string& c = options.config;
  if (c.empty()) {
    return LoopbackConfig();
  }
  if (c.find('<') != std::string::npos) {
    return c;
  }
  const std::string path = c.starts_with("file://") ? c.substr(7) : c;
  std::ifstream in(path);
  if (!in) {
    return Status{StatusCode::kNotFound, "dds config " + path + ": cannot be read"};
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

Status ValidateDomain(std::uint32_t domain_id) {
  if (domain_id > 232) {
    return {StatusCode::kInvalidArgument,
            "dds domain " + std::to_string(domain_id) + " is outside 0..232"};
  }
  return Status::Ok();
}

}  // namespace cyclops::comms::platoon
