#pragma once

// Small builders for the channels' JSON Schemas, so that each schema reads as the message it
// describes: an object of named, described fields.

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace cyclops::comms::viewer::schema {

using nlohmann::json;

inline json Number(const char* description) {
  return {{"type", "number"}, {"description", description}};
}
inline json Integer(const char* description) {
  return {{"type", "integer"}, {"description", description}};
}
inline json Boolean(const char* description) {
  return {{"type", "boolean"}, {"description", description}};
}
inline json String(const char* description) {
  return {{"type", "string"}, {"description", description}};
}
// A number that may be unknown (null).
inline json NumberOrNull(const char* description) {
  return {{"type", json::array({"number", "null"})}, {"description", description}};
}
inline json ArrayOf(json items, const char* description) {
  return {{"type", "array"}, {"items", std::move(items)}, {"description", description}};
}

struct Field {
  std::string name;
  json schema;
};

// Every field is required: the encoders always write all of them.
inline json Object(const std::vector<Field>& fields, const char* description = nullptr,
                   const char* title = nullptr) {
  json properties = json::object();
  json required = json::array();
  for (const Field& f : fields) {
    properties[f.name] = f.schema;
    required.push_back(f.name);
  }
  json o = {{"type", "object"}, {"properties", properties}, {"required", required}};
  if (description != nullptr) {
    o["description"] = description;
  }
  if (title != nullptr) {
    o["title"] = title;
  }
  return o;
}

inline json Time(const char* description) {
  json t = Object({{"sec", Integer("seconds")}, {"nsec", Integer("nanoseconds, 0..999999999")}},
                  description);
  t["title"] = "time";
  return t;
}
inline json Vector3(const char* description) {
  return Object({{"x", Number("x, m")}, {"y", Number("y, m")}, {"z", Number("z, m")}}, description,
                "foxglove.Vector3");
}
inline json Quaternion(const char* description) {
  return Object({{"x", Number("x")}, {"y", Number("y")}, {"z", Number("z")}, {"w", Number("w")}},
                description, "foxglove.Quaternion");
}
inline json Pose(const char* description) {
  return Object({{"position", Vector3("position")}, {"orientation", Quaternion("orientation")}},
                description, "foxglove.Pose");
}
inline json Color(const char* description) {
  return Object({{"r", Number("red, 0..1")},
                 {"g", Number("green, 0..1")},
                 {"b", Number("blue, 0..1")},
                 {"a", Number("alpha, 0..1")}},
                description, "foxglove.Color");
}

inline std::string Text(json root, const char* title) {
  root["title"] = title;
  root["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  return root.dump();
}

}  // namespace cyclops::comms::viewer::schema
