#pragma once

#include <deque>
#include <vector>

#include "cyclops/common/byte_stream.hpp"

namespace cyclops {

// An in-memory ByteStream: what is written is kept in `written`; reads come from `Feed`. Never
// waits. For tests and lock-step simulation.
class MemoryStream final : public ByteStream {
 public:
  Result<std::size_t> Read(std::span<std::uint8_t> buffer, std::chrono::milliseconds) override {
    if (!read_error.ok()) {
      return read_error;
    }
    std::size_t n = 0;
    while (n < buffer.size() && !incoming_.empty()) {
      buffer[n++] = incoming_.front();
      incoming_.pop_front();
    }
    return n;
  }

  Status Write(std::span<const std::uint8_t> bytes) override {
    if (!write_error.ok()) {
      return write_error;
    }
    written.insert(written.end(), bytes.begin(), bytes.end());
    return Status::Ok();
  }

  void Feed(std::span<const std::uint8_t> bytes) {
    incoming_.insert(incoming_.end(), bytes.begin(), bytes.end());
  }
  std::size_t pending() const { return incoming_.size(); }

  std::vector<std::uint8_t> written;
  Status read_error;
  Status write_error;

 private:
  std::deque<std::uint8_t> incoming_;
};

}  // namespace cyclops
