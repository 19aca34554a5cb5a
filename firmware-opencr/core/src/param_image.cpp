#include "cyclops/fw/param_image.hpp"

#include <cmath>
#include <cstring>

#include "cyclops/framing/crc32.hpp"

namespace cyclops::fw {
namespace {

void Put32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) {
    p[i] = static_cast<std::uint8_t>(v >> (8 * i));
  }
}

std::uint32_t Get32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

}  // namespace

const char* ToString(ParamLoad load) {
  switch (load) {
    case ParamLoad::kLoaded:
      return "loaded";
    case ParamLoad::kEmpty:
      return "empty";
    case ParamLoad::kCorrupt:
      return "corrupt";
    case ParamLoad::kInvalid:
      return "invalid";
  }
  return "unknown";
}

std::size_t SerializeParams(const Params& params, std::span<std::uint8_t> out) {
  const std::span<const ParamSpec> specs = ParamSpecs();
  const std::size_t size = 8 + 8 * specs.size() + 4;
  if (out.size() < size || specs.size() > kParamImageMaxEntries) {
    return 0;
  }
  std::uint8_t* p = out.data();
  Put32(p, kParamImageMagic);
  Put32(p + 4, kParamImageVersion | static_cast<std::uint32_t>(specs.size()) << 16);
  p += 8;
  for (const ParamSpec& spec : specs) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &(params.*(spec.field)), sizeof bits);
    Put32(p, static_cast<std::uint32_t>(spec.id));
    Put32(p + 4, bits);
    p += 8;
  }
  Put32(p, framing::ComputeCrc32(out.first(size - 4)));
  return size;
}

ParamLoad LoadParams(std::span<const std::uint8_t> image, Params& params) {
  if (image.size() < 12) {
    return ParamLoad::kCorrupt;
  }
  const std::uint32_t magic = Get32(image.data());
  if (magic == 0xFFFFFFFFu) {
    return ParamLoad::kEmpty;
  }
  const std::uint32_t word = Get32(image.data() + 4);
  const std::size_t count = word >> 16;
  const std::size_t size = 8 + 8 * count + 4;
  if (magic != kParamImageMagic || (word & 0xFFFFu) != kParamImageVersion ||
      count > kParamImageMaxEntries || size > image.size() ||
      framing::ComputeCrc32(image.first(size - 4)) != Get32(image.data() + size - 4)) {
    return ParamLoad::kCorrupt;
  }
  Params candidate = params;
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint8_t* entry = image.data() + 8 + 8 * i;
    const ParamSpec* spec = FindParamSpec(static_cast<cyclops_link_ParamId>(Get32(entry)));
    if (spec == nullptr) {
      continue;  // a parameter this build does not have
    }
    const std::uint32_t bits = Get32(entry + 4);
    float value = 0.0f;
    std::memcpy(&value, &bits, sizeof value);
    if (!std::isfinite(value) || value < spec->min || value > spec->max) {
      return ParamLoad::kInvalid;
    }
    candidate.*(spec->field) = spec->integer ? std::nearbyint(value) : value;
  }
  if (!ParamsConsistent(candidate)) {
    return ParamLoad::kInvalid;
  }
  params = candidate;
  return ParamLoad::kLoaded;
}

}  // namespace cyclops::fw
