#include "cyclops/fw/ram_param_store.hpp"

#include <algorithm>

namespace cyclops::fw {

bool RamParamStore::Read(std::span<std::uint8_t> out) {
  std::fill(out.begin(), out.end(), std::uint8_t{0xFF});
  std::copy_n(bytes_.begin(), std::min(out.size(), size_), out.begin());
  return true;
}

bool RamParamStore::Write(std::span<const std::uint8_t> image) {
  if (image.size() > bytes_.size()) {
    return false;
  }
  Erase();
  std::copy(image.begin(), image.end(), bytes_.begin());
  size_ = image.size();
  return true;
}

void RamParamStore::Erase() {
  bytes_.fill(0xFF);
  size_ = 0;
}

}  // namespace cyclops::fw
