#pragma once

#include <string>

#include "cyclops/fw/hal/param_store.hpp"

namespace cyclops::fw::host {

// The OpenCR's parameter sector, as a file. No file reads as erased flash; an empty path keeps
// the image in memory only (lost when the process ends).
class FileParamStore final : public hal::ParamStore {
 public:
  explicit FileParamStore(std::string path) : path_(std::move(path)) {}
  bool Read(std::span<std::uint8_t> out) override;
  bool Write(std::span<const std::uint8_t> image) override;

 private:
  std::string path_;
  std::string memory_;
};

}  // namespace cyclops::fw::host
