#include "viewer_writer.hpp"

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "cyclops/comms/viewer/foxglove_messages.hpp"

namespace cyclops::sim {

ViewerWriter::ViewerWriter(comms::viewer::ViewerSink& sink, int queue_limit, int jpeg_quality)
    : sink_(sink),
      queue_limit_(static_cast<std::size_t>(std::max(queue_limit, 1))),
      jpeg_quality_(jpeg_quality),
      worker_([this] { Work(); }) {}

ViewerWriter::~ViewerWriter() {
  Finish();
}

comms::viewer::ChannelId ViewerWriter::AddChannel(const comms::viewer::ChannelSpec& channel) {
  const std::lock_guard lock(sink_mutex_);
  const comms::viewer::ChannelId id = sink_.AddChannel(channel);
  if (id >= counts_.size()) {
    counts_.resize(id + 1u);
  }
  counts_[id] = {channel.topic, channel.schema_name, channel.schema_encoding,
                 channel.message_encoding, 0};
  return id;
}

void ViewerWriter::Message(comms::viewer::ChannelId channel, std::int64_t log_time_ns,
                           std::string bytes) {
  Job job;
  job.channel = channel;
  job.log_time_ns = log_time_ns;
  job.bytes = std::move(bytes);
  Enqueue(std::move(job));
}

void ViewerWriter::Deferred(comms::viewer::ChannelId channel, std::int64_t log_time_ns,
                            std::function<std::string()> encode) {
  Job job;
  job.channel = channel;
  job.log_time_ns = log_time_ns;
  job.encode = std::move(encode);
  Enqueue(std::move(job));
}

void ViewerWriter::Image(comms::viewer::ChannelId channel, std::int64_t log_time_ns, cv::Mat image,
                         std::string frame_id) {
  Job job;
  job.channel = channel;
  job.log_time_ns = log_time_ns;
  job.image = std::move(image);
  job.frame_id = std::move(frame_id);
  Enqueue(std::move(job));
}

void ViewerWriter::Picture(comms::viewer::ChannelId channel, std::int64_t log_time_ns,
                           std::function<cv::Mat()> draw, std::string frame_id) {
  Job job;
  job.channel = channel;
  job.log_time_ns = log_time_ns;
  job.draw = std::move(draw);
  job.frame_id = std::move(frame_id);
  Enqueue(std::move(job));
}

void ViewerWriter::Enqueue(Job job) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return jobs_.size() < queue_limit_; });
  jobs_.push_back(std::move(job));
  changed_.notify_all();
}

std::optional<std::string> ViewerWriter::Encoded(const Job& job) const {
  if (job.encode) {
    return job.encode();
  }
  if (!job.draw && job.image.empty()) {
    return job.bytes;
  }
  const cv::Mat image = job.draw ? job.draw() : job.image;
  std::vector<std::uint8_t> jpeg;
  if (image.empty() ||
      !cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, jpeg_quality_})) {
    return std::nullopt;  // nothing to show: no message rather than an empty one
  }
  return comms::viewer::EncodeCompressedImage(job.log_time_ns, job.frame_id, "jpeg", jpeg);
}

void ViewerWriter::Work() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
    if (jobs_.empty()) {
      return;  // stopping, and everything written
    }
    {
      const Job job = std::move(jobs_.front());
      jobs_.pop_front();
      changed_.notify_all();
      lock.unlock();
      Write(job);
    }  // freed outside the queue's lock
    lock.lock();
  }
}

void ViewerWriter::Write(const Job& job) {
  {
    const std::optional<std::string> encoded = Encoded(job);
    if (encoded) {
      const std::string& bytes = *encoded;
      const std::lock_guard sink_lock(sink_mutex_);
      sink_.Write(job.channel, job.log_time_ns, job.log_time_ns,
                  std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
      if (job.channel < counts_.size()) {
        ++counts_[job.channel].messages;
      }
      start_ns_ = std::min(start_ns_.value_or(job.log_time_ns), job.log_time_ns);
      end_ns_ = std::max(end_ns_, job.log_time_ns);
    }
  }
}

ViewerRecord ViewerWriter::written() const {
  const std::lock_guard lock(sink_mutex_);
  ViewerRecord r;
  for (const ViewerChannelCount& c : counts_) {
    if (!c.topic.empty()) {
      r.channels.push_back(c);
    }
  }
  r.start_ns = start_ns_.value_or(0);
  r.end_ns = end_ns_;
  return r;
}

void ViewerWriter::Finish() {
  {
    const std::lock_guard lock(mutex_);
    if (stopping_) {
      return;
    }
    stopping_ = true;
    changed_.notify_all();
  }
  if (worker_.joinable()) {
    worker_.join();
  }
}

}  // namespace cyclops::sim
