#pragma once

// cyclops-truck's log: one event per line, "event=name k=v ..." as text, or a JSON object for
// log shippers.

#include <spdlog/spdlog.h>

#include <initializer_list>
#include <memory>
#include <string>
#include <utility>

namespace cyclops::apps {

// To stdout, flushed at every event; `format`: text or json.
std::shared_ptr<spdlog::logger> MakeLogger(const std::string& format);

class EventLog {
 public:
  using Fields = std::initializer_list<std::pair<const char*, std::string>>;

  EventLog(std::shared_ptr<spdlog::logger> logger, bool json)
      : logger_(std::move(logger)), json_(json) {}
  void Info(const std::string& event, Fields fields) { logger_->info(Format(event, fields)); }
  void Warn(const std::string& event, Fields fields) { logger_->warn(Format(event, fields)); }

 private:
  std::string Format(const std::string& event, Fields fields) const;

  std::shared_ptr<spdlog::logger> logger_;
  bool json_;
};

}  // namespace cyclops::apps
