#include "event_log.hpp"

#include <spdlog/sinks/stdout_sinks.h>

#include <array>
#include <cstdio>

namespace cyclops::apps {
namespace {

// JSON string escaping: quotes, backslashes and control characters (a device's error message
// may hold a newline).
std::string Escaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      std::array<char, 8> hex{};
      std::snprintf(hex.data(), hex.size(), "\\u%04x", static_cast<unsigned>(c));
      out += hex.data();
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

std::shared_ptr<spdlog::logger> MakeLogger(const std::string& format) {
  auto logger = spdlog::stdout_logger_st("cyclops-truck");
  logger->set_pattern(format == "json" ? R"({"t":"%Y-%m-%dT%H:%M:%S.%e","level":"%l",%v})"
                                       : "%Y-%m-%d %H:%M:%S.%e %l %v");
  logger->flush_on(spdlog::level::info);
  return logger;
}

std::string EventLog::Format(const std::string& event, Fields fields) const {
  std::string out = json_ ? "\"event\":\"" + event + "\"" : "event=" + event;
  for (const auto& [key, value] : fields) {
    out += json_ ? ",\"" + std::string(key) + "\":\"" + Escaped(value) + "\""
                 : " " + std::string(key) + "=" + (value.empty() ? "-" : value);
  }
  return out;
}

}  // namespace cyclops::apps
