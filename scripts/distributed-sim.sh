#!/usr/bin/env bash
# The distributed simulation (ARCHITECTURE.md 5, level 3): `cyclops-sim serve` plays a
# scenario's world in real time and each truck's program is a cyclops-truck process of its
# own, on its virtual OpenCR (a pty), its emulated RPLidar (a pty) and its simulated camera (a
# Unix socket), the trucks and the scenario's centre talking over Cyclone DDS.
#
# With --netns every process sits in a network namespace of its own, joined to the others by a
# veth pair to one bridge (192.0.2.0/24, TEST-NET-1: an address range that is never routed, in
# namespaces that have no route out). The faults go on one truck's cable there (this kernel has
# no netem: loss and blackouts by nftables, delay by NFQUEUE and tests/support/net_delay):
#   --loss TRUCK:PERCENT            that share of the packets to and from TRUCK dropped at random
#   --blackout TRUCK:AT_S:FOR_S     every packet to and from TRUCK dropped from AT_S (world time)
#                                   for FOR_S seconds
#   --delay TRUCK:MS[:JITTER_MS][@AT_S]
#                                   every packet to and from TRUCK held MS ms, give or take up
#                                   to JITTER_MS (uniform), from AT_S (world time; default 0).
#                                   Fail-open: should net_delay stop, the traffic flows undelayed.
# Without --netns everything is on loopback and no fault can be injected. --credentials DIR
# runs the platoon with DDS Security (scripts/platoon-credentials.sh makes DIR).
#
#   usage: distributed-sim.sh [--netns] [--loss T:P] [--blackout T:AT:FOR] [--delay T:MS...]
#                             [--credentials DIR] [--duration S] [--out DIR] [--build DIR]
#                             [--domain N] SCENARIO
# Prints the simulator's report; the outputs (summary.json, CSVs, figures) go in --out, each
# process's log beside them. Exit 0 when the run ran; 77 when --netns is asked for and this
# machine cannot make namespaces; other codes on a failure, with the logs.
set -uo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$repo/build/release"
netns=0
loss=
blackout=
delay=
credentials=
duration=
out=
domain=0
while [ $# -gt 1 ]; do
  case "$1" in
    --netns) netns=1; shift ;;
    --loss) loss=$2; shift 2 ;;
    --blackout) blackout=$2; shift 2 ;;
    --delay) delay=$2; shift 2 ;;
    --credentials) credentials=$(cd "$2" && pwd); shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --build) build=$(cd "$2" && pwd); shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    *) echo "distributed-sim.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
scenario=${1:?usage: distributed-sim.sh [options] SCENARIO}
scenario=$(cd "$(dirname "$scenario")" && pwd)/$(basename "$scenario")
[ -f "$scenario" ] || { echo "distributed-sim.sh: $scenario: no such file" >&2; exit 2; }
if [ -n "$loss$blackout$delay" ] && [ "$netns" -eq 0 ]; then
  echo "distributed-sim.sh: --loss, --blackout and --delay need --netns" >&2
  exit 2
fi
if [ -n "$delay" ] && ! [[ "$delay" =~ ^[A-Za-z0-9]+:[0-9.]+(:[0-9.]+)?(@[0-9.]+)?$ ]]; then
  echo "distributed-sim.sh: --delay $delay: TRUCK:MS[:JITTER_MS][@AT_S]" >&2
  exit 2
fi
sim="$build/jetson/apps/cyclops-sim/cyclops-sim"
truck="$build/jetson/apps/cyclops-truck/cyclops-truck"
shim="$build/tests/libcyclops_pty_shim.so"
net_delay="$build/tests/net_delay"
needed=("$sim" "$truck" "$shim")
[ -n "$delay" ] && needed+=("$net_delay")
for f in "${needed[@]}"; do
  [ -e "$f" ] || { echo "distributed-sim.sh: $f is not built (cmake --build --preset release)" >&2; exit 2; }
done

work=$(mktemp -d /tmp/cyclops-dist.XXXXXX)
out=${out:-$work/out}
mkdir -p "$out"
out=$(cd "$out" && pwd)
tag=$(basename "$work" | tr -dc 'a-zA-Z0-9' | tail -c 6)
pids=()
namespaces=()
cleanup() {
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null; done
  # A truck stops its truck first; one whose OpenCR has gone waits out its shutdown timeout.
  for _ in $(seq 100); do
    alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ "$alive" -eq 0 ] && break
    sleep 0.1
  done
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; done
  for ns in "${namespaces[@]}"; do ip netns del "$ns" 2>/dev/null; done
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "distributed-sim.sh: $*" >&2
  for log in "$out"/*.log; do
    [ -f "$log" ] && { echo "--- $log" >&2; tail -n 30 "$log" >&2; }
  done
  exit 1
}

# The trucks of the scenario, in its order: name and id.
mapfile -t members < <(python3 - "$scenario" <<'PY'
import sys, yaml
for t in yaml.safe_load(open(sys.argv[1]))["trucks"]:
    print(t["name"], t["id"])
PY
)
[ "${#members[@]}" -gt 0 ] || fail "no trucks in $scenario"

dds_config=
run_in() { "$@"; }
if [ "$netns" -eq 1 ]; then
  if ! ip netns add "cyc$tag-net" 2>/dev/null; then
    echo "distributed-sim.sh: cannot make network namespaces here (needs root and CAP_SYS_ADMIN)" >&2
    exit 77
  fi
  namespaces+=("cyc$tag-net")
  ip -n "cyc$tag-net" link add br0 type bridge || fail "bridge"
  ip -n "cyc$tag-net" link set br0 up
  ip -n "cyc$tag-net" link set lo up
  host=1
  for who in sim "${members[@]%% *}"; do
    ns="cyc$tag-${who,,}"
    ip netns add "$ns" || fail "netns $ns"
    namespaces+=("$ns")
    ip link add "v-${who,,}" netns "cyc$tag-net" type veth peer name eth0 netns "$ns" ||
      fail "veth for $who"
    ip -n "cyc$tag-net" link set "v-${who,,}" master br0 up
    ip -n "$ns" addr add "192.0.2.$host/24" dev eth0
    ip -n "$ns" link set eth0 up
    ip -n "$ns" link set lo up
    host=$((host + 1))
  done
  dds_config="$repo/config/dds/netns.xml"
  command -v nft >/dev/null || { [ -z "$loss$blackout" ] || fail "nft is not installed"; }
  command -v iptables >/dev/null || { [ -z "$delay" ] || fail "iptables is not installed"; }
fi
# spawn WHO CMD... &: CMD in WHO's namespace (or here without --netns), as the background job
# itself, so that $! is CMD's own pid and the cleanup stops CMD rather than a subshell.
spawn() {
  local who=$1
  shift
  if [ "$netns" -eq 1 ]; then exec ip netns exec "cyc$tag-${who,,}" "$@"; else exec "$@"; fi
}
# nft_drop NAME TRUCK RULE: a table NAME dropping what RULE matches on TRUCK's cable, both ways
# (the bridge's end sees what the truck sends, the truck's end what it is sent).
nft_drop() {
  local name=$1 who=${2,,} rule=$3
  ip netns exec "cyc$tag-net" nft -f - <<NFT || return 1
table netdev $name {
  chain from_truck { type filter hook ingress device "v-$who" priority 0; $rule drop; }
}
NFT
  ip netns exec "cyc$tag-$who" nft -f - <<NFT
table netdev $name {
  chain to_truck { type filter hook ingress device "eth0" priority 0; $rule drop; }
}
NFT
}
nft_undo() {
  local name=$1 who=${2,,}
  ip netns exec "cyc$tag-net" nft delete table netdev "$name"
  ip netns exec "cyc$tag-$who" nft delete table netdev "$name"
}

# Each truck's configuration: the shipped one, on the platoon network of this run.
for m in "${members[@]}"; do
  name=${m%% *}
  src="$repo/config/trucks/${name,,}.yaml"
  [ -f "$src" ] || fail "no configuration $src for $name"
  platoon="platoon: {transport: dds, domain_id: $domain${dds_config:+, dds_config: $dds_config}}"
  sed -e "s#perception: ../perception/#perception: $repo/config/perception/#" \
    -e "s#^platoon: .*#$platoon#" "$src" >"$work/${name,,}.yaml"
done

endpoints="$work/serve"
sim_args=(serve "$scenario" --dir "$endpoints" --out "$out" --dds-domain "$domain")
[ -n "$credentials" ] && sim_args+=(--credentials "$credentials")
[ -n "$duration" ] && sim_args+=(--duration "$duration")
[ -n "$dds_config" ] && sim_args+=(--dds-config "$dds_config")
spawn sim "$sim" "${sim_args[@]}" >"$out/sim.log" 2>&1 &
sim_pid=$!
pids+=("$sim_pid")
for _ in $(seq 100); do grep -q "point each truck" "$out/sim.log" 2>/dev/null && break; sleep 0.1; done
grep -q "point each truck" "$out/sim.log" || fail "cyclops-sim serve did not come up"

for m in "${members[@]}"; do
  name=${m%% *}
  n=${name,,}
  secure=()
  [ -n "$credentials" ] && secure=(--credentials "$credentials")
  LD_PRELOAD="$shim" ASAN_OPTIONS=verify_asan_link_order=0 spawn "$name" "$truck" --config "$work/$n.yaml" \
    --port "$endpoints/$name.opencr" --lidar "$endpoints/$name.lidar" \
    --camera "sim:$endpoints/$name.camera" --status-period 1 "${secure[@]}" >"$out/$n.log" 2>&1 &
  pids+=($!)
done

for _ in $(seq 600); do
  grep -q "the world starts" "$out/sim.log" 2>/dev/null && break
  kill -0 "$sim_pid" 2>/dev/null || break
  sleep 0.1
done
grep -q "the world starts" "$out/sim.log" || fail "the trucks did not come up"
echo "distributed-sim.sh: the world started; ${#members[@]} trucks$([ "$netns" -eq 1 ] && echo ", each in its own network namespace")"
started=$(date +%s.%N)

if [ -n "$loss" ]; then
  who=${loss%%:*}
  percent=${loss#*:}
  nft_drop cyclops_loss "$who" "numgen random mod 100 < $percent" || fail "nft loss on $who"
  echo "distributed-sim.sh: $percent% of the packets to and from $who dropped"
fi
if [ -n "$blackout" ]; then
  IFS=: read -r who at_s for_s <<<"$blackout"
  (
    sleep "$(python3 -c "print(max(0.0, $at_s - ($(date +%s.%N) - $started)))")"
    nft_drop cyclops_blackout "$who" "meta length > 0"
    echo "distributed-sim.sh: $who blacked out at $at_s s for $for_s s"
    sleep "$for_s"
    nft_undo cyclops_blackout "$who"
  ) &
  pids+=($!)
fi

if [ -n "$delay" ]; then
  who=${delay%%:*}
  rest=${delay#*:}
  at_s=0
  [[ "$rest" == *@* ]] && { at_s=${rest#*@}; rest=${rest%@*}; }
  ms=${rest%%:*}
  jitter=0
  [[ "$rest" == *:* ]] && jitter=${rest#*:}
  (
    sleep "$(python3 -c "print(max(0.0, $at_s - ($(date +%s.%N) - $started)))")"
    # The daemon first, then the rules that feed it: with --queue-bypass a packet meets no
    # queue it cannot pass.
    ip netns exec "cyc$tag-${who,,}" "$net_delay" --queue 0 --delay-ms "$ms" --jitter-ms "$jitter" \
      >"$out/net_delay.log" 2>&1 &
    daemon=$!
    for _ in $(seq 50); do grep -q "net_delay: queue" "$out/net_delay.log" 2>/dev/null && break; sleep 0.02; done
    for chain in "OUTPUT -o eth0" "INPUT -i eth0"; do
      ip netns exec "cyc$tag-${who,,}" iptables -A $chain -j NFQUEUE --queue-num 0 --queue-bypass
    done
    echo "distributed-sim.sh: every packet to and from $who held ${ms} ms +- ${jitter} ms from $at_s s"
    trap 'kill -TERM $daemon 2>/dev/null; wait $daemon' TERM EXIT
    wait "$daemon"
  ) &
  pids+=($!)
fi

wait "$sim_pid"
rc=$?
[ "$rc" -eq 0 ] || fail "cyclops-sim serve exited $rc"
cat "$out/sim.log"
