#pragma once

// Reading YAML configuration with errors that name the file, the key and the reason, and with
// every unknown key refused (a typo must not silently leave a default in force).
//
//   Result<ConfigNode> root = ConfigNode::Load("config/tracks/k_track_oval.yaml");
//   ConfigReader r(*root);
//   double length = r.Number("length_m", 0.1, 100.0);
//   ...
//   Status status = r.Finish();   // the first error, or unknown keys

#include <yaml-cpp/yaml.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cyclops/common/status.hpp"

namespace cyclops {

// A YAML node and where it came from ("file.yaml: roads[0].segments[2]").
class ConfigNode {
 public:
  static Result<ConfigNode> Load(const std::string& path);
  static Result<ConfigNode> Parse(const std::string& text, const std::string& name);

  // YAML::Node is a shared handle: copying it is cheap and shares the document.
  ConfigNode(const YAML::Node& node, std::shared_ptr<const std::string> file, std::string path)
      : node_(node), file_(std::move(file)), path_(std::move(path)) {}

  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return *file_; }
  // The key path inside the file, empty at the root.
  const std::string& path() const { return path_; }
  std::string Where(const std::string& key = "") const;
  ConfigNode Child(const std::string& key) const;
  ConfigNode Element(std::size_t index) const;

 private:
  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
};

// Reads the keys of one mapping, remembers the first error, and at Finish refuses keys it was
// never asked for. Accessors return a usable value even after an error, so callers can read
// straight through and check once.
class ConfigReader {
 public:
  explicit ConfigReader(ConfigNode node);

  double Number(const std::string& key, double min, double max);
  std::optional<double> OptionalNumber(const std::string& key, double min, double max);
  double NumberOr(const std::string& key, double fallback, double min, double max) {
    return OptionalNumber(key, min, max).value_or(fallback);
  }
  std::string String(const std::string& key);
  std::optional<std::string> OptionalString(const std::string& key);
  bool BoolOr(const std::string& key, bool fallback);
  // A mapping or sequence child (empty node if missing and not required).
  std::optional<ConfigNode> Child(const std::string& key, bool required);
  std::vector<ConfigNode> Sequence(const std::string& key, bool required);
  bool Has(const std::string& key) const;

  // Records an error about `key` found by the caller (a value out of relation with another).
  void Fail(const std::string& key, const std::string& reason);
  // Adopts the error of a nested reader or a called function.
  void Absorb(const Status& status);
  bool ok() const { return status_.ok(); }
  Status Finish();

 private:
  std::optional<YAML::Node> Get(const std::string& key, bool required);

  ConfigNode node_;
  std::vector<std::string> seen_;
  Status status_;
};

}  // namespace cyclops
