#!/usr/bin/env bash
# What writing a run for the viewers costs (issue 28's figures): paper Scenario 1 (60 s, the
# real perception on every rendered frame) with and without `--mcap`, RUNS times each,
# interleaved, and the file opened and sought by @mcap/core (tests/viewers/mcap_check.mjs).
# Prints one BENCH line per figure (medians).
#   usage: bench_viewers.sh [release build dir] [runs] [camera frames a second per truck]
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$repo/build/release}
runs=${2:-3}
camera_hz=${3:-5}
sim="$build/jetson/apps/cyclops-sim/cyclops-sim"
[ -x "$sim" ] || { echo "bench_viewers: no $sim (cmake --build --preset release)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
scenario="$repo/config/scenarios/paper_scenario1.yaml"

rtf() { sed -n 's/.*(\([0-9.]*\)x real time).*/\1/p'; }
median() { sort -g | awk '{v[NR]=$1} END {print (NR % 2) ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }
plain=() with=()
for _ in $(seq "$runs"); do
  plain+=("$("$sim" run "$scenario" --quiet | rtf)")
  with+=("$("$sim" run "$scenario" --quiet --out "$work/out" --mcap "$work/run.mcap" \
    --viewer-camera-hz "$camera_hz" | rtf)")
done
p=$(printf '%s\n' "${plain[@]}" | median)
w=$(printf '%s\n' "${with[@]}" | median)
echo "BENCH sim_real_time_factor ${p} x"
echo "BENCH sim_real_time_factor_with_mcap ${w} x"
echo "BENCH mcap_cost_of_real_time_factor $(awk -v p="$p" -v w="$w" 'BEGIN {printf "%.1f", 100 * (1 - w / p)}') %"
echo "BENCH mcap_file_size $(awk -v b="$(stat -c %s "$work/run.mcap")" 'BEGIN {printf "%.1f", b / 1e6}') MB"
opens=() seeks=()
for _ in $(seq "$runs"); do
  out=$(node "$repo/tests/viewers/mcap_check.mjs" "$work/run.mcap" "$work/out/summary.json")
  opens+=("$(sed -n 's/^BENCH mcap_open_ms \([0-9.]*\) ms$/\1/p' <<<"$out")")
  seeks+=("$(sed -n 's/^BENCH mcap_seek_ms \([0-9.]*\) ms$/\1/p' <<<"$out")")
done
echo "BENCH mcap_open_by_mcap_core $(printf '%s\n' "${opens[@]}" | median) ms"
echo "BENCH mcap_seek_by_mcap_core $(printf '%s\n' "${seeks[@]}" | median) ms"
# The whole reader's time, Node's start included: what a user waits for.
start=$(date +%s.%N)
node "$repo/tests/viewers/mcap_check.mjs" --list "$work/run.mcap" >/dev/null
echo "BENCH mcap_check_whole_file $(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN {printf "%.2f", e - s}') s"
