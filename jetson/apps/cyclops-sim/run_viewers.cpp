#include "run_viewers.hpp"

#include <cstdio>
#include <filesystem>
#include <vector>

namespace cyclops::apps {

namespace viewer = comms::viewer;

Result<std::unique_ptr<RunViewers>> RunViewers::Open(
    const std::string& mcap, const std::string& foxglove,
    const std::map<std::string, std::string>& metadata) {
  std::unique_ptr<RunViewers> v(new RunViewers());
  std::vector<viewer::ViewerSink*> sinks;
  if (!mcap.empty()) {
    auto opened = viewer::McapWriter::Open(mcap, {});
    if (!opened.ok()) {
      return opened.status();
    }
    v->mcap_ = std::move(opened).value();
    v->mcap_->AddMetadata("cyclops.run", metadata);
    v->mcap_path_ = mcap;
    sinks.push_back(v->mcap_.get());
  }
  if (!foxglove.empty()) {
    viewer::FoxgloveServerOptions options;
    const auto colon = foxglove.rfind(':');
    int port = -1;
    if (colon != std::string::npos) {
      try {
        port = std::stoi(foxglove.substr(colon + 1));
      } catch (const std::exception&) {
        port = -1;
      }
    }
    if (colon == std::string::npos || port <= 0 || port > 65535) {
      return Status(StatusCode::kInvalidArgument, "--foxglove " + foxglove + ": HOST:PORT");
    }
    options.host = foxglove.substr(0, colon);
    options.port = static_cast<std::uint16_t>(port);
    options.name = "cyclops-sim";
    auto started = viewer::FoxgloveServer::Start(options);
    if (!started.ok()) {
      return started.status();
    }
    v->foxglove_ = std::move(started).value();
    sinks.push_back(v->foxglove_.get());
  }
  if (!sinks.empty()) {
    v->sink_ = std::make_unique<viewer::FanOutSink>(sinks);
  }
  return v;
}

Status RunViewers::Close() {
  if (foxglove_) {
    foxglove_->Stop();
  }
  return mcap_ ? mcap_->Close() : Status::Ok();
}

std::string RunViewers::Describe() const {
  std::string out;
  if (mcap_) {
    const viewer::McapStats s = mcap_->stats();
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(mcap_path_, ec);
    char line[256];
    std::snprintf(line, sizeof line, "MCAP %s: %llu messages in %llu chunks, %.1f MB",
                  mcap_path_.c_str(), static_cast<unsigned long long>(s.messages),
                  static_cast<unsigned long long>(s.chunks),
                  ec ? 0.0 : static_cast<double>(bytes) / 1e6);
    out += line;
  }
  if (foxglove_) {
    const viewer::FoxgloveServerStats s = foxglove_->stats();
    char line[256];
    std::snprintf(line, sizeof line, "%sFoxglove: %llu clients, %llu messages sent, %llu dropped",
                  out.empty() ? "" : "\n", static_cast<unsigned long long>(s.clients_connected),
                  static_cast<unsigned long long>(s.messages_sent),
                  static_cast<unsigned long long>(s.messages_dropped));
    out += line;
  }
  return out;
}

}  // namespace cyclops::apps
