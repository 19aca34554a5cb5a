#!/usr/bin/env bash
# Every test: set up, then build and test each preset - host (debug, ASan + UBSan: unit,
# protocol, fuzz-corpus replay), the OpenCR cross build (freestanding check and size), the
# Jetson cross build (aarch64, its unit and protocol tests under qemu-aarch64), the fuzz
# preset (libFuzzer corpus replay and a timed run of every harness), and release (benchmark
# budgets, and the benchmark figures).
#   FUZZ_SECONDS=20 (default) sets the timed fuzz run per harness; CYCLOPS_WERROR=ON is the CI
#   default here, so warnings fail the build.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"
export CYCLOPS_WERROR="${CYCLOPS_WERROR:-ON}"
export FUZZ_SECONDS="${FUZZ_SECONDS:-20}"

section() { printf '\n==== %s  (at %d min %02d s)\n' "$*" $((SECONDS / 60)) $((SECONDS % 60)); }

bash scripts/setup.sh

section "host: debug, ASan + UBSan"
cmake --workflow --preset host

section "lint: clang-format and clang-tidy"
bash scripts/lint.sh build/host

section "opencr: firmware cross build"
cmake --workflow --preset opencr

section "jetson: aarch64 cross build, unit and protocol tests under qemu-aarch64"
bash scripts/jetson_sysroot.sh
cmake --workflow --preset jetson
bash scripts/check_jetson_programs.sh build/jetson

section "fuzz: libFuzzer corpus replay, then ${FUZZ_SECONDS} s per harness"
cmake --workflow --preset fuzz
cmake --build --preset fuzz --target fuzz-smoke

section "release: benchmark budgets and figures"
cmake --workflow --preset release
build/release/tests/bench_link --benchmark_min_time=0.2
bash tests/bench/platoon_latency.sh build/release/tests/bench_platoon_latency config/dds/loopback.xml
section "done"
