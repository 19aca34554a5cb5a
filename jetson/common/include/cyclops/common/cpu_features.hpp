#pragma once

// How wide the vectors are that an operation's kernels may use on this CPU, asked once. A width,
// not an instruction set, so that code outside the kernels' own files names none: each CPU
// family's kernels live in an operation's *_x86.cpp or *_neon.cpp file (ARCHITECTURE.md
// section 2), and ToString says which ones a width stands for in this build.

namespace cyclops {

// Narrowest first. Which instructions a width stands for is its CPU family's kernels' business
// (ToString names them): a family has kernels of some widths, not of all.
enum class VectorWidth { kNone, k128, k256, k512 };

// Whether this build's CPU family has kernels of `width` at all (kNone: the portable ones).
bool FamilyHasVectors(VectorWidth width);

// Whether this CPU runs kernels of `width`: the family has them and the CPU the instructions.
bool CpuRuns(VectorWidth width);

// The widest width this CPU runs.
VectorWidth CpuVectorWidth();

// `wanted`, or the widest narrower width this CPU runs.
VectorWidth AtMostCpus(VectorWidth wanted);

// The kernels a width stands for in this build (their instruction set's name, or "no vectors"),
// or just the width ("128-bit vectors") where the family has none of it.
const char* ToString(VectorWidth width);

}  // namespace cyclops
