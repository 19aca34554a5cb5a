#include "cyclops/comms/param_names.hpp"

#include <cctype>
#include <cstring>

namespace cyclops::comms {

std::string ParamName(cyclops_link_ParamId id) {
  const char* full = cyclops_link_ParamId_name(id);
  static constexpr std::string_view kPrefix = "PARAM_";
  std::string_view name = full != nullptr ? full : "";
  if (name.substr(0, kPrefix.size()) == kPrefix) {
    name.remove_prefix(kPrefix.size());
  }
  std::string out(name);
  for (char& c : out) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

std::vector<cyclops_link_ParamId> AllParamIds() {
  std::vector<cyclops_link_ParamId> ids;
  for (int i = 1; i <= static_cast<int>(_cyclops_link_ParamId_MAX); ++i) {
    ids.push_back(static_cast<cyclops_link_ParamId>(i));
  }
  return ids;
}

std::optional<cyclops_link_ParamId> ParamIdFromName(std::string_view name) {
  for (const cyclops_link_ParamId id : AllParamIds()) {
    if (ParamName(id) == name) {
      return id;
    }
  }
  return std::nullopt;
}

}  // namespace cyclops::comms
