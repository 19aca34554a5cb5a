#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "cyclops/fw/params.hpp"

namespace cyclops::fw {

// The stored form of the parameters: a header (magic, format version, count), (id, value)
// pairs, and a CRC-32 over all of it. Pairs rather than a struct dump, so that a firmware with
// more, fewer or reordered parameters still reads what it knows and keeps defaults for the rest.
inline constexpr std::uint32_t kParamImageMagic = 0x52504343;  // "CCPR"
inline constexpr std::uint16_t kParamImageVersion = 1;
inline constexpr std::size_t kParamImageMaxEntries = 64;
inline constexpr std::size_t kParamImageMaxSize = 8 + 8 * kParamImageMaxEntries + 4;

enum class ParamLoad : std::uint8_t {
  kLoaded,   // image valid; every value in range and the set consistent
  kEmpty,    // nothing stored (erased): defaults in use
  kCorrupt,  // bad magic, version, size or CRC: defaults in use
  kInvalid,  // well-formed, but a value out of range or the set inconsistent: defaults in use
};

const char* ToString(ParamLoad load);

// Writes the image of `params` into `out` (kParamImageMaxSize bytes suffice); returns its size.
std::size_t SerializeParams(const Params& params, std::span<std::uint8_t> out);

// Applies a stored image to `params` as a whole, or leaves `params` untouched.
ParamLoad LoadParams(std::span<const std::uint8_t> image, Params& params);

}  // namespace cyclops::fw
