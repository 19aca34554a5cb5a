#!/usr/bin/env bash
# Checks that the jetson preset built every program a truck or its operator runs, for aarch64,
# and that each starts there (its libraries resolve, --help exits 0) under qemu-aarch64.
#   usage: check_jetson_programs.sh [build-dir]   (default build/jetson)
set -euo pipefail
build=${1:-build/jetson}
programs=(cyclops-truck cyclops-center cyclops-link cyclops-calibrate cyclops-rplidar-emu cyclops-sim)
sysroot=$(sed -n 's/^CYCLOPS_JETSON_SYSROOT:PATH=//p' "$build/CMakeCache.txt")
status=0
for p in "${programs[@]}"; do
  bin="$build/jetson/apps/$p/$p"
  if [ ! -f "$bin" ]; then
    echo "jetson: $p was not built ($bin)" >&2
    status=1
    continue
  fi
  kind=$(file -b "$bin")
  if [[ "$kind" != *"ARM aarch64"* ]]; then
    echo "jetson: $bin is not an aarch64 program: $kind" >&2
    status=1
    continue
  fi
  if ! qemu-aarch64 -L "$sysroot" "$bin" --help >/dev/null 2>"$build/$p.help.err"; then
    echo "jetson: $p --help failed under qemu-aarch64 -L $sysroot:" >&2
    cat "$build/$p.help.err" >&2
    status=1
    continue
  fi
  echo "jetson: $p: ${kind%%,*}, ARM aarch64 ($(du -h "$bin" | cut -f1)), starts under qemu"
done
exit $status
