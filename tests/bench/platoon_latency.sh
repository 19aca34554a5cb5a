#!/usr/bin/env bash
# V2V latency on loopback: bench_platoon_latency (a truck state, process to process, with the
# platoon's QoS), and beside it Cyclone's own ddsperf ping-pong on the same machine and
# configuration (its round trip halved). Prints BENCH lines.
#   usage: platoon_latency.sh <bench_platoon_latency> <loopback.xml> [domain]
set -euo pipefail
bench=$1
config=$2
domain=${3:-220}
"$bench" "$domain"

export CYCLONEDDS_URI="file://$config"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
timeout 10 ddsperf -D 6 -i "$((domain + 1))" pong >/dev/null 2>&1 &
pong=$!
timeout 10 ddsperf -D 6 -i "$((domain + 1))" ping 500Hz >"$log" 2>&1 || true
wait "$pong" 2>/dev/null || true
# ddsperf prints a line a second: "... mean Xus min Xus 50% Xus 90% Xus 99% Xus max Xus cnt N";
# the last full second is the steady state.
line=$(grep ' 50% ' "$log" | tail -n 1)
if [ -z "$line" ]; then
  echo "platoon_latency: ddsperf printed no latency" >&2
  exit 1
fi
half() { awk -v x="${1%us}" 'BEGIN { printf "%.1f", x / 2 }'; }
median=$(sed -E 's/.* 50% ([0-9.]+us).*/\1/' <<<"$line")
p99=$(sed -E 's/.* 99% ([0-9.]+us).*/\1/' <<<"$line")
echo "BENCH ddsperf_half_rtt_median $(half "$median") us"
echo "BENCH ddsperf_half_rtt_p99 $(half "$p99") us"
