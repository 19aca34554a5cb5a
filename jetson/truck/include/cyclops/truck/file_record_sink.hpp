#pragma once

// A program's records into a recording file, written (and camera frames compressed) on a
// thread of its own, in the order they came, so that recording never stalls the control loop.
// If the disk falls too far behind, the recording stops there and says so; the truck drives
// on. A simulation, which runs as fast as it can rather than in real time, waits for the disk
// instead.

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <opencv2/core/mat.hpp>
#include <string>
#include <thread>
#include <vector>

#include "cyclops/truck/recording.hpp"
#include "cyclops/truck/truck_program.hpp"

namespace cyclops::truck {

class FileRecordSink final : public RecordSink {
 public:
  // About two seconds of a camera's uncompressed frames.
  static constexpr std::size_t kDefaultMaxQueuedBytes = 32u << 20;

  // What a put does when the writer is max_queued_bytes behind.
  enum class WhenBehind {
    kStopRecording,  // a truck's control loop must not wait for a disk
    kWait,           // a simulation may: it is not real time
  };

  explicit FileRecordSink(RecordingWriter writer,
                          std::size_t max_queued_bytes = kDefaultMaxQueuedBytes,
                          WhenBehind when_behind = WhenBehind::kStopRecording);
  ~FileRecordSink() override;
  FileRecordSink(const FileRecordSink&) = delete;
  FileRecordSink& operator=(const FileRecordSink&) = delete;

  void Put(RecordKind kind, TimePoint at, std::span<const std::uint8_t> payload) override;
  void PutFrame(TimePoint at, std::span<const std::uint8_t> fields, const cv::Mat& frame) override;

  // Writes what is queued and closes the file: the first error since it opened, if any.
  Status Close();
  // The first error so far (a full disk, a writer that fell behind), or ok.
  Status status() const;
  std::uint64_t records() const;
  std::uint64_t bytes() const;
  const std::string& path() const { return path_; }

 private:
  struct Item {
    RecordKind kind = RecordKind::kStart;
    TimePoint at{};
    std::vector<std::uint8_t> payload;  // a frame's fields, then its pixels compressed here
    cv::Mat frame;
  };

  void Enqueue(Item item, std::size_t bytes);
  void WriteLoop();

  RecordingWriter writer_;
  std::string path_;
  std::size_t max_queued_bytes_;
  WhenBehind when_behind_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable room_;  // the writer took an item off the queue
  std::deque<Item> queue_;
  std::size_t queued_bytes_ = 0;
  bool closing_ = false;
  bool closed_ = false;
  Status overflow_;
  Status write_error_;
  Status closed_status_;
  std::uint64_t records_ = 0;
  std::uint64_t bytes_ = 0;
  std::thread thread_;  // last: it starts once everything it uses exists
};

}  // namespace cyclops::truck
