#!/usr/bin/env bash
# V2V latency on loopback: bench_platoon_latency (a truck state, process to process, with the
# platoon's QoS), and beside it Cyclone's own ddsperf ping-pong on the same machine and
# configuration (its round trip halved); each with DDS Security off and on (Debian's plugins,
# the governance scripts/platoon-credentials.sh writes: encrypted). Prints BENCH lines.
#   usage: platoon_latency.sh <bench_platoon_latency> <loopback.xml> [domain]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bench=$1
config=$2
domain=${3:-220}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
bash "$here/../../scripts/platoon-credentials.sh" "$work/platoon" >/dev/null
# ddsperf's own topics and partitions, under the same governance.
bash "$here/../../scripts/platoon-credentials.sh" "$work/ddsperf" --any-topic --dds-xml >/dev/null

"$bench" "$domain"
"$bench" "$((domain + 2))" "$work/platoon"  # a domain of its own: no stranger from the last run

# ddsperf prints a line a second: "... mean Xus min Xus 50% Xus 90% Xus 99% Xus max Xus cnt N";
# the last full second is the steady state.
ddsperf_pair() {  # ddsperf_pair <suffix> <domain> <ping's CYCLONEDDS_URI> <pong's>
  local log="$work/ping$1.log" line
  CYCLONEDDS_URI="$4" timeout 10 ddsperf -D 6 -i "$2" pong >/dev/null 2>&1 &
  local pong=$!
  CYCLONEDDS_URI="$3" timeout 10 ddsperf -D 6 -i "$2" ping 500Hz >"$log" 2>&1 || true
  wait "$pong" 2>/dev/null || true
  line=$(grep ' 50% ' "$log" | tail -n 1)
  if [ -z "$line" ]; then
    echo "platoon_latency: ddsperf$1 printed no latency" >&2
    exit 1
  fi
  half() { awk -v x="${1%us}" 'BEGIN { printf "%.1f", x / 2 }'; }
  echo "BENCH ddsperf_half_rtt_median$1 $(half "$(sed -E 's/.* 50% ([0-9.]+us).*/\1/' <<<"$line")") us"
  echo "BENCH ddsperf_half_rtt_p99$1 $(half "$(sed -E 's/.* 99% ([0-9.]+us).*/\1/' <<<"$line")") us"
}
ddsperf_pair "" "$((domain + 1))" "file://$config" "file://$config"
ddsperf_pair _secure "$((domain + 3))" "file://$config,file://$work/ddsperf/LV.xml" \
  "file://$config,file://$work/ddsperf/FV1.xml"
