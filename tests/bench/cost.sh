#!/usr/bin/env bash
# Runs a bench_* cost program under callgrind and prints the instructions per unit it
# measures, failing above the budget.
#   usage: cost.sh <program> <name> <units measured> <unit> <budget> [program arguments]
# e.g.    cost.sh build/release/tests/bench_fw_frame_cost fw_drive_command_frame 1000 frame 5000
set -euo pipefail
binary=$1
name=$2
units=$3
unit=$4
budget=$5
shift 5
out=$(mktemp)
trap 'rm -f "$out" "$out".*' EXIT
valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file="$out" "$binary" "$@" \
  >/dev/null 2>&1
total=$(awk '/^summary:/ {print $2}' "$out")
per_unit=$((total / units))
printf 'BENCH %s %d instructions/%s\n' "$name" "$per_unit" "$unit"
if [ "$per_unit" -gt "$budget" ]; then
  echo "cost: $name takes $per_unit instructions per $unit, over the budget of $budget" >&2
  exit 1
fi
