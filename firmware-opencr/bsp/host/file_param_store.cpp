#include "file_param_store.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace cyclops::fw::host {

bool FileParamStore::Read(std::span<std::uint8_t> out) {
  std::fill(out.begin(), out.end(), std::uint8_t{0xFF});
  std::string bytes = memory_;
  if (!path_.empty()) {
    std::ifstream in(path_, std::ios::binary);
    if (!in) {
      return true;  // nothing stored yet
    }
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::memcpy(out.data(), bytes.data(), std::min(out.size(), bytes.size()));
  return true;
}

bool FileParamStore::Write(std::span<const std::uint8_t> image) {
  const std::string bytes(reinterpret_cast<const char*>(image.data()), image.size());
  if (path_.empty()) {
    memory_ = bytes;
    return true;
  }
  // Write beside and rename, so a crash mid-write never leaves half an image.
  const std::string temp = path_ + ".tmp";
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out.flush()) {
      return false;
    }
  }
  std::error_code error;
  std::filesystem::rename(temp, path_, error);
  return !error;
}

}  // namespace cyclops::fw::host
