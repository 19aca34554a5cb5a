#!/usr/bin/env bash
# Static checks: clang-format on every tracked C/C++ file, and clang-tidy (.clang-tidy, warnings
# as errors) on the product sources, from the host build's compile_commands.json.
#   usage: lint.sh [build-dir]   (default build/host, configured by `cmake --preset host`)
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"
build=${1:-build/host}

mapfile -t sources < <(git ls-files '*.c' '*.cpp' '*.hpp' '*.h')
clang-format --dry-run --Werror "${sources[@]}"
echo "lint: ${#sources[@]} files formatted"

mapfile -t product < <(git ls-files 'proto/*.cpp' 'firmware-opencr/*.cpp' 'jetson/*.cpp' |
  grep -v '/test/')
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! clang-tidy --quiet --warnings-as-errors='*' -p "$build" "${product[@]}" >"$log" 2>&1; then
  grep -v -E '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$' "$log"
  echo "lint: clang-tidy found problems" >&2
  exit 1
fi
echo "lint: clang-tidy clean on ${#product[@]} files"
