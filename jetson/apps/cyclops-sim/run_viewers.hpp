#pragma once

// `cyclops-sim run`'s viewers: an MCAP file (--mcap) and, on a live run, a Foxglove server
// (--foxglove), both fed the same channels (docs/viewers.md).

#include <memory>
#include <optional>
#include <string>

#include "cyclops/common/status.hpp"
#include "cyclops/comms/viewer/fan_out_sink.hpp"
#include "cyclops/comms/viewer/foxglove_server.hpp"
#include "cyclops/comms/viewer/mcap_writer.hpp"

namespace cyclops::apps {

class RunViewers {
 public:
  // `mcap`: the file, or empty; `foxglove`: HOST:PORT, or empty. `metadata`: the run's
  // scenario and seed, for the file.
  static Result<std::unique_ptr<RunViewers>> Open(
      const std::string& mcap, const std::string& foxglove,
      const std::map<std::string, std::string>& metadata);

  // The sink a run writes to; null without any viewer.
  comms::viewer::ViewerSink* sink() { return sink_.get(); }
  // Closes the file (its summary, index and footer); says what it wrote.
  Status Close();
  std::string Describe() const;

 private:
  std::string mcap_path_;
  std::unique_ptr<comms::viewer::McapWriter> mcap_;
  std::unique_ptr<comms::viewer::FoxgloveServer> foxglove_;
  std::unique_ptr<comms::viewer::FanOutSink> sink_;
};

}  // namespace cyclops::apps
