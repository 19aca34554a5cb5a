#include "cyclops/common/config.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace cyclops {

Result<ConfigNode> ConfigNode::Load(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    return Status(StatusCode::kNotFound, path + ": cannot read the file");
  }
  std::stringstream text;
  text << in.rdbuf();
  return Parse(text.str(), path);
}

Result<ConfigNode> ConfigNode::Parse(const std::string& text, const std::string& name) {
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) {
      return Status(StatusCode::kInvalidArgument, name + ": expected a mapping at the top level");
    }
    return ConfigNode(root, std::make_shared<const std::string>(name), "");
  } catch (const YAML::Exception& e) {
    return Status(StatusCode::kInvalidArgument,
                  name + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

std::string ConfigNode::Where(const std::string& key) const {
  std::string where = path_;
  if (!key.empty()) {
    where += (where.empty() ? "" : ".") + key;
  }
  return *file_ + ": " + (where.empty() ? "(top level)" : where);
}

ConfigNode ConfigNode::Child(const std::string& key) const {
  return ConfigNode(node_[key], file_, path_.empty() ? key : path_ + "." + key);
}

ConfigNode ConfigNode::Element(std::size_t index) const {
  return ConfigNode(node_[index], file_, path_ + "[" + std::to_string(index) + "]");
}

ConfigReader::ConfigReader(ConfigNode node) : node_(std::move(node)) {
  if (!node_.node().IsMap()) {
    status_ = Status(StatusCode::kInvalidArgument, node_.Where() + ": expected a mapping");
  }
}

bool ConfigReader::Has(const std::string& key) const {
  return node_.node().IsMap() && node_.node()[key].IsDefined() && !node_.node()[key].IsNull();
}

std::optional<YAML::Node> ConfigReader::Get(const std::string& key, bool required) {
  seen_.push_back(key);
  if (!status_.ok() || !node_.node().IsMap()) {
    return std::nullopt;
  }
  const YAML::Node value = node_.node()[key];
  if (!value.IsDefined() || value.IsNull()) {
    if (required) {
      Fail(key, "missing");
    }
    return std::nullopt;
  }
  return value;
}

double ConfigReader::Number(const std::string& key, double min, double max) {
  const std::optional<double> v = OptionalNumber(key, min, max);
  if (!v && status_.ok()) {
    Fail(key, "missing");
  }
  return v.value_or(min);
}

std::optional<double> ConfigReader::OptionalNumber(const std::string& key, double min, double max) {
  const std::optional<YAML::Node> value = Get(key, false);
  if (!value) {
    return std::nullopt;
  }
  double number = 0.0;
  if (!value->IsScalar() || !YAML::convert<double>::decode(*value, number) ||
      !std::isfinite(number)) {
    Fail(key, "expected a number");
    return std::nullopt;
  }
  if (number < min || number > max) {
    std::ostringstream reason;
    reason << number << " is out of range [" << min << ", " << max << "]";
    Fail(key, reason.str());
    return std::nullopt;
  }
  return number;
}

std::string ConfigReader::String(const std::string& key) {
  const std::optional<std::string> v = OptionalString(key);
  if (!v && status_.ok()) {
    Fail(key, "missing");
  }
  return v.value_or("");
}

std::optional<std::string> ConfigReader::OptionalString(const std::string& key) {
  const std::optional<YAML::Node> value = Get(key, false);
  if (!value) {
    return std::nullopt;
  }
  if (!value->IsScalar()) {
    Fail(key, "expected a string");
    return std::nullopt;
  }
  return value->as<std::string>();
}

bool ConfigReader::BoolOr(const std::string& key, bool fallback) {
  const std::optional<YAML::Node> value = Get(key, false);
  bool b = fallback;
  if (value && (!value->IsScalar() || !YAML::convert<bool>::decode(*value, b))) {
    Fail(key, "expected true or false");
  }
  return b;
}

std::optional<ConfigNode> ConfigReader::Child(const std::string& key, bool required) {
  if (!Get(key, required)) {
    return std::nullopt;
  }
  return node_.Child(key);
}

std::vector<ConfigNode> ConfigReader::Sequence(const std::string& key, bool required) {
  std::vector<ConfigNode> out;
  const std::optional<YAML::Node> value = Get(key, required);
  if (!value) {
    return out;
  }
  if (!value->IsSequence()) {
    Fail(key, "expected a list");
    return out;
  }
  const ConfigNode list = node_.Child(key);
  for (std::size_t i = 0; i < value->size(); ++i) {
    out.push_back(list.Element(i));
  }
  return out;
}

void ConfigReader::Fail(const std::string& key, const std::string& reason) {
  if (status_.ok()) {
    status_ = Status(StatusCode::kInvalidArgument, node_.Where(key) + ": " + reason);
  }
}

void ConfigReader::Absorb(const Status& status) {
  if (status_.ok() && !status.ok()) {
    status_ = status;
  }
}

Status ConfigReader::Finish() {
  if (status_.ok() && node_.node().IsMap()) {
    for (const auto& entry : node_.node()) {
      const std::string key = entry.first.as<std::string>();
      if (std::find(seen_.begin(), seen_.end(), key) == seen_.end()) {
        Fail(key, "unknown key");
        break;
      }
    }
  }
  return status_;
}

}  // namespace cyclops
