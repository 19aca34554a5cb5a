#!/usr/bin/env bash
# Static checks: clang-format on every tracked C/C++ file, the Jetson tier's dependency rules
# (scripts/check_layers.py), and clang-tidy (.clang-tidy, warnings as errors) on the product
# sources, from the host build's compile_commands.json.
#   usage: lint.sh [build-dir]   (default build/host, configured by `cmake --preset host`)
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"
build=${1:-build/host}

mapfile -t sources < <(git ls-files '*.c' '*.cpp' '*.hpp' '*.h')
clang-format --dry-run --Werror "${sources[@]}"
echo "lint: ${#sources[@]} files formatted"

# The product sources the host build compiles (the board-only ones build with -Werror in the
# opencr preset, but clang-tidy has no host compile command for them).
mapfile -t product < <(git ls-files 'proto/*.cpp' 'firmware-opencr/*.cpp' 'jetson/*.cpp' |
  grep -v '/test/' | while read -r f; do
    grep -q "\"file\": \"$repo/$f\"" "$build/compile_commands.json" && echo "$f"
  done)
log=$(mktemp)
graph=$(mktemp -d)
trap 'rm -rf "$log" "$graph"' EXIT

# The Jetson tier's dependency rules (ARCHITECTURE.md section 2): on every include, and on the
# link graph CMake has configured.
(cd "$build" && cmake --graphviz="$graph/deps.dot" . >/dev/null)
python3 scripts/check_layers.py "$repo" "$graph/deps.dot"

# A few files per clang-tidy process, one process per core.
if ! printf '%s\n' "${product[@]}" |
  xargs -P "$(nproc)" -n 4 clang-tidy --quiet --warnings-as-errors='*' -p "$build" >"$log" 2>&1; then
  grep -v -E '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$' "$log"
  echo "lint: clang-tidy found problems" >&2
  exit 1
fi
echo "lint: clang-tidy clean on ${#product[@]} files"
