#!/usr/bin/env bash
# Runs the per-tick cost image on QEMU under -icount shift=0 (one instruction per emulated ns)
# and checks its BENCH figures against budgets.
#   usage: tick_cost.sh <qemu-system-arm> <image> <control budget> <with-telemetry budget>
set -euo pipefail
qemu=$1
image=$2
control_budget=$3
telemetry_budget=$4
out=$("$qemu" -M mps2-an500 -display none -monitor none -serial null \
  -semihosting-config enable=on,target=native -icount shift=0,sleep=off -kernel "$image" 2>&1)
echo "$out"
value() { awk -v n="$1" '$1 == "BENCH" && $2 == n {print $3}' <<<"$out"; }
control=$(value fw_tick_control_and_commands_target)
telemetry=$(value fw_tick_with_telemetry_target)
[ -n "$control" ] && [ -n "$telemetry" ] || { echo "tick_cost: no figures" >&2; exit 1; }
[ "$control" -le "$control_budget" ] || { echo "tick_cost: $control over $control_budget" >&2; exit 1; }
[ "$telemetry" -le "$telemetry_budget" ] || { echo "tick_cost: $telemetry over $telemetry_budget" >&2; exit 1; }
