#!/usr/bin/env bash
# Prints the firmware-side cost of one DriveCommand frame, in instructions, from callgrind, and
# fails above the budget.   usage: fw_frame_cost.sh <bench_fw_frame_cost> [budget]
set -euo pipefail
binary=$1
budget=${2:-5000}
frames=1000
out=$(mktemp)
trap 'rm -f "$out" "$out".*' EXIT
valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file="$out" "$binary" >/dev/null 2>&1
total=$(awk '/^summary:/ {print $2}' "$out")
per_frame=$((total / frames))
printf 'BENCH fw_drive_command_frame %d instructions\n' "$per_frame"
if [ "$per_frame" -gt "$budget" ]; then
  echo "fw_frame_cost: $per_frame instructions per frame is over the budget of $budget" >&2
  exit 1
fi
