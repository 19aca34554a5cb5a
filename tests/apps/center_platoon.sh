#!/usr/bin/env bash
# The control centre and a truck as processes on the platoon network (Cyclone DDS over
# loopback): cyclops-center serves; cyclops-truck drives a leader on the virtual OpenCR's pty
# with an emulated RPLidar and rendered frames. The centre sees the leader, its targets move
# it, its e-stop stops it (the mode change reaches the centre as an event), a target out of
# range is refused, and a leader whose centre goes away says so (center_lost) and stops.
#   usage: center_platoon.sh <cyclops-center> <cyclops-truck> <cyclops-opencr-host> <cyclops-sim>
#          <cyclops-rplidar-emu> <source dir> <dds domain>
set -uo pipefail
center=$1
truck=$2
host=$3
sim=$4
emu=$5
src=$6
domain=$7
url="http://127.0.0.1:$((18000 + domain))"
work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in center truck; do [ -f "$work/$f.log" ] && { echo "--- $f.log" >&2; tail -n 40 "$work/$f.log" >&2; }; done
  exit 1
}
# The leader's field in the centre's status: json_field <python expression on t>.
leader() {
  "$center" status --json --url "$url" 2>/dev/null | python3 -c "
import json, sys
s = json.load(sys.stdin)
t = next((t for t in s['trucks'] if t['name'] == 'LV'), None)
print('' if t is None else $1)"
}
wait_for() {  # wait_for <seconds> <description> <command...>: the command is run each time
  local limit=$1 what=$2
  shift 2
  for _ in $(seq $((limit * 10))); do "$@" && return 0; sleep 0.1; done
  fail "$what"
}
leader_mode_is() { [ "$(leader "t['mode']")" = "$1" ]; }
leader_faster_than() { python3 -c "import sys; sys.exit(0 if abs(float('$(leader "t['speed_mps']")' or 0)) > $1 else 1)"; }
leader_slower_than() { python3 -c "import sys; sys.exit(0 if abs(float('$(leader "t['speed_mps']")' or 9)) < $1 else 1)"; }

"$center" --help >/dev/null || fail "cyclops-center --help"

cat >"$work/frames.yaml" <<YAML
name: frames
duration_s: 1.2
track: $src/config/tracks/k_track_oval.yaml
start_s_m: 2.0
trucks: [{name: LV, id: 0}]
center: {schedule: [{t_s: 0, speed_mps: 0.0, gap_m: 1.2}]}
camera: {render: true, snapshots_s: [0.2, 0.4, 0.6, 0.8, 1.0]}
YAML
"$sim" run "$work/frames.yaml" --out "$work/sim" >/dev/null || fail "rendering frames"
mkdir -p "$work/frames" && cp "$work"/sim/camera_LV_*.png "$work/frames/" || fail "no frames"
sed -e "s#perception: ../perception/#perception: $src/config/perception/#" \
  -e "s#dds_config: ../dds/#dds_config: $src/config/dds/#" "$src/config/trucks/lv.yaml" >"$work/lv.yaml"

"$host" --link "$work/opencr0" --truck-id 0 --duration 90 >"$work/host.log" 2>&1 &
pids+=($!)
"$emu" --link "$work/lidar0" --scene box --box-distance-m 1.5 --box-lateral-m 2.0 \
  --duration 90 >"$work/emu.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -e "$work/opencr0" ] && [ -e "$work/lidar0" ] && break; sleep 0.1; done
[ -e "$work/opencr0" ] && [ -e "$work/lidar0" ] || fail "the virtual OpenCR or lidar did not come up"

"$center" serve --dds-domain "$domain" --listen "127.0.0.1:$((18000 + domain))" --speed 0 \
  --gap 1.0 >"$work/center.log" 2>&1 &
center_pid=$!
pids+=($center_pid)
"$truck" --config "$work/lv.yaml" --port "$work/opencr0" --camera "images:$work/frames" \
  --lidar "$work/lidar0" --platoon dds --dds-domain "$domain" --dds-config "$src/config/dds/loopback.xml" --status-period 1 \
  --duration 40 >"$work/truck.log" 2>&1 &
truck_pid=$!
pids+=($truck_pid)

# The centre hears the leader, which comes up in NORMAL on the centre's commands.
wait_for 20 "the centre never saw the leader in NORMAL" leader_mode_is NORMAL
"$center" set --speed 0.5 --url "$url" >/dev/null || fail "set --speed 0.5"
wait_for 10 "the leader did not drive at the centre's target" leader_faster_than 0.2
[ "$(leader "t['target_speed_mps']")" = 0.5 ] || fail "the leader does not relay the target speed"

# A target out of range: refused, with the reason, and nothing changes.
out=$("$center" set --speed 9 --url "$url" 2>&1)
[ $? -eq 2 ] || fail "set --speed 9 was not refused: $out"
case "$out" in *speed_mps*) ;; *) fail "unexpected refusal: $out" ;; esac

# The e-stop stops it, and the mode change comes back as an event.
"$center" estop --url "$url" >/dev/null || fail "estop"
wait_for 10 "the leader did not go to EMERGENCY_STOP" leader_mode_is EMERGENCY_STOP
wait_for 10 "the leader did not stop" leader_slower_than 0.05
wait_for 5 "no e-stop event on the centre's console" grep -q "LV .*-> EMERGENCY_STOP" "$work/center.log"
"$center" status --url "$url" | grep -q "EMERGENCY STOP" || fail "status does not show the e-stop"

# The centre goes away: the leader notices it has lost its centre.
kill "$center_pid"
wait "$center_pid" 2>/dev/null
wait_for 10 "the leader did not notice the lost centre" grep -q "center_lost" "$work/truck.log"
"$center" status --url "$url" >/dev/null 2>&1
[ $? -eq 3 ] || fail "status without a centre did not exit 3"

kill -TERM "$truck_pid"
wait "$truck_pid"
rc=$?
[ "$rc" -eq 0 ] || fail "cyclops-truck exited $rc after SIGTERM"
grep -q "event=stopped acknowledged=yes" "$work/truck.log" || fail "no acknowledged stop"
echo "PASS: centre and leader over DDS: seen, driven, e-stopped, centre loss detected"
