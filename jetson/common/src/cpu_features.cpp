#include "cyclops/common/cpu_features.hpp"

#include <array>

#include "cpu_family.hpp"

namespace cyclops {
namespace {

constexpr std::array kWidths = {VectorWidth::kNone, VectorWidth::k128, VectorWidth::k256,
                                VectorWidth::k512};

// Asked once per width: the family's answer may query the CPU, and kernels ask per call.
struct Runs {
  std::array<bool, kWidths.size()> runs{};
  Runs() {
    for (const VectorWidth width : kWidths) {
      runs[static_cast<std::size_t>(width)] =
          width == VectorWidth::kNone || (FamilyHasVectors(width) && cpu_family::CpuHas(width));
    }
  }
};

}  // namespace

bool FamilyHasVectors(VectorWidth width) {
  return width == VectorWidth::kNone || cpu_family::KernelName(width) != nullptr;
}

bool CpuRuns(VectorWidth width) {
  static const Runs cpu;
  return cpu.runs[static_cast<std::size_t>(width)];
}

VectorWidth CpuVectorWidth() {
  return AtMostCpus(VectorWidth::k512);
}

VectorWidth AtMostCpus(VectorWidth wanted) {
  for (auto w = static_cast<int>(wanted); w > 0; --w) {
    if (CpuRuns(static_cast<VectorWidth>(w))) {
      return static_cast<VectorWidth>(w);
    }
  }
  return VectorWidth::kNone;
}

const char* ToString(VectorWidth width) {
  switch (width) {
    case VectorWidth::kNone:
      return "no vectors";
    case VectorWidth::k128:
      return FamilyHasVectors(width) ? cpu_family::KernelName(width) : "128-bit vectors";
    case VectorWidth::k256:
      return FamilyHasVectors(width) ? cpu_family::KernelName(width) : "256-bit vectors";
    case VectorWidth::k512:
      return FamilyHasVectors(width) ? cpu_family::KernelName(width) : "512-bit vectors";
  }
  return "unknown vectors";
}

}  // namespace cyclops
