#pragma once

// The writing end of a run's viewer channels: messages and camera frames in the order they are
// given, onto a sink, by a worker thread that also does the costly parts: encoding the messages
// (JSON), drawing the lane pictures and the frames' JPEG encoding. The caller's thread (the
// simulation's) only copies what a message says and waits only when `queue_limit` jobs are
// pending; the sink sees the same messages in the same order for the same run.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cyclops/comms/viewer/viewer_sink.hpp"
#include "cyclops/sim/run_record.hpp"

namespace cyclops::sim {

class ViewerWriter {
 public:
  ViewerWriter(comms::viewer::ViewerSink& sink, int queue_limit, int jpeg_quality);
  ~ViewerWriter();
  ViewerWriter(const ViewerWriter&) = delete;
  ViewerWriter& operator=(const ViewerWriter&) = delete;

  comms::viewer::ChannelId AddChannel(const comms::viewer::ChannelSpec& channel);
  void Message(comms::viewer::ChannelId channel, std::int64_t log_time_ns, std::string bytes);
  // A message encoded on the worker: `encode` must own copies of what it reads.
  void Deferred(comms::viewer::ChannelId channel, std::int64_t log_time_ns,
                std::function<std::string()> encode);
  // A foxglove.CompressedImage (JPEG) of `image`, which the writer owns from here, or of the
  // picture `draw` makes on the worker.
  void Image(comms::viewer::ChannelId channel, std::int64_t log_time_ns, cv::Mat image,
             std::string frame_id);
  void Picture(comms::viewer::ChannelId channel, std::int64_t log_time_ns,
               std::function<cv::Mat()> draw, std::string frame_id);
  // Returns once everything given has been written.
  void Finish();
  // What was written on each channel, counted here (apart from the sink's own counts, which a
  // test checks them against). After Finish.
  ViewerRecord written() const;

 private:
  struct Job {
    comms::viewer::ChannelId channel = 0;
    std::int64_t log_time_ns = 0;
    std::string bytes;
    std::function<std::string()> encode;
    cv::Mat image;
    std::function<cv::Mat()> draw;
    std::string frame_id;
  };

  void Enqueue(Job job);
  void Work();
  void Write(const Job& job);
  std::optional<std::string> Encoded(const Job& job) const;

  comms::viewer::ViewerSink& sink_;
  std::size_t queue_limit_;
  int jpeg_quality_;
  mutable std::mutex sink_mutex_;  // the sink: the worker writes while the caller adds channels
  std::mutex mutex_;               // the queue
  std::condition_variable changed_;
  std::deque<Job> jobs_;
  bool stopping_ = false;
  // Written by the worker under sink_mutex_: per channel in the order added.
  std::vector<ViewerChannelCount> counts_;
  std::optional<std::int64_t> start_ns_;
  std::int64_t end_ns_ = 0;
  std::thread worker_;
};

}  // namespace cyclops::sim
