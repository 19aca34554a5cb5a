#include "cyclops/truck/file_record_sink.hpp"

namespace cyclops::truck {

FileRecordSink::FileRecordSink(RecordingWriter writer, std::size_t max_queued_bytes,
                               WhenBehind when_behind)
    : writer_(std::move(writer)),
      path_(writer_.path()),
      max_queued_bytes_(max_queued_bytes),
      when_behind_(when_behind),
      thread_([this] { WriteLoop(); }) {}

FileRecordSink::~FileRecordSink() {
  (void)Close();
}

void FileRecordSink::Put(RecordKind kind, TimePoint at, std::span<const std::uint8_t> payload) {
  Enqueue({kind, at, std::vector<std::uint8_t>(payload.begin(), payload.end()), {}},
          payload.size());
}

void FileRecordSink::PutFrame(TimePoint at, std::span<const std::uint8_t> fields,
                              const cv::Mat& frame) {
  // A copy: the camera reuses its buffer for the next frame.
  Enqueue({RecordKind::kFrame, at, std::vector<std::uint8_t>(fields.begin(), fields.end()),
           frame.clone()},
          frame.total() * frame.elemSize());
}

void FileRecordSink::Enqueue(Item item, std::size_t bytes) {
  {
    std::unique_lock lock(mutex_);
    if (when_behind_ == WhenBehind::kWait) {
      // Until there is room, or the queue is empty (an item larger than the room goes alone).
      room_.wait(lock, [&] {
        return closing_ || queue_.empty() || queued_bytes_ + bytes <= max_queued_bytes_;
      });
    }
    if (closing_ || !overflow_.ok()) {
      return;
    }
    if (when_behind_ == WhenBehind::kStopRecording && queued_bytes_ + bytes > max_queued_bytes_) {
      // Dropping one record would make the rest unreplayable: the recording ends here.
      overflow_ = Status(StatusCode::kUnavailable,
                         path_ + ": the disk fell behind the truck; recording stopped after " +
                             std::to_string(records_) + " records");
      return;
    }
    queued_bytes_ += bytes;
    queue_.push_back(std::move(item));
  }
  wake_.notify_one();
}

void FileRecordSink::WriteLoop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return closing_ || !queue_.empty(); });
    if (queue_.empty()) {
      return;  // closing, and everything written
    }
    Item item = std::move(queue_.front());
    queue_.pop_front();
    const std::size_t bytes =
        item.frame.empty() ? item.payload.size() : item.frame.total() * item.frame.elemSize();
    lock.unlock();
    if (!item.frame.empty()) {
      item.payload = FramePayload(item.payload, item.frame);
    }
    writer_.Write(item.kind, item.at, item.payload);
    const Status written = writer_.status();
    const std::uint64_t records = writer_.records();
    const std::uint64_t file_bytes = writer_.bytes();
    lock.lock();
    queued_bytes_ -= bytes;
    room_.notify_all();
    write_error_ = written;
    records_ = records;
    bytes_ = file_bytes;
  }
}

Status FileRecordSink::Close() {
  {
    const std::lock_guard lock(mutex_);
    if (closed_) {
      return closed_status_;
    }
    closing_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) {
    thread_.join();
  }
  const Status written = writer_.Close();
  const std::lock_guard lock(mutex_);
  closed_ = true;
  closed_status_ = !overflow_.ok() ? overflow_ : written;
  bytes_ = writer_.bytes();
  return closed_status_;
}

Status FileRecordSink::status() const {
  const std::lock_guard lock(mutex_);
  if (closed_) {
    return closed_status_;
  }
  return !overflow_.ok() ? overflow_ : write_error_;
}

std::uint64_t FileRecordSink::records() const {
  const std::lock_guard lock(mutex_);
  return records_;
}

std::uint64_t FileRecordSink::bytes() const {
  const std::lock_guard lock(mutex_);
  return bytes_;
}

}  // namespace cyclops::truck
