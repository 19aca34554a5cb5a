#!/usr/bin/env bash
# cyclops-truck as a process against the virtual OpenCR on a pty (the real link protocol through
# libserialport), its camera a sequence of frames the simulator rendered from a truck in its
# lane: it handshakes with the firmware, finds the lane, stays stopped for the inputs it lacks
# (no lidar driver, no platoon network) and says so, and on SIGTERM or at the end of --duration
# stops the truck and exits once the firmware acknowledges it stands disarmed. A bad
# configuration is refused naming the file, the key and the reason. What it recorded replays
# offline bit for bit, and a replay refuses a configuration edited since the recording.
# With an emulated RPLidar (nothing in its lane) the leader sees all it needs, comes up in
# NORMAL and drives on its local centre's speed.
#   usage: truck_program.sh <cyclops-truck> <cyclops-opencr-host> <cyclops-sim> <source dir>
#          <cyclops-rplidar-emu>
set -uo pipefail
truck=$1
host=$2
sim=$3
src=$4
emu=$5
work=$(mktemp -d)
host_pid=
emu_pid=
cleanup() {
  [ -n "$host_pid" ] && kill "$host_pid" 2>/dev/null
  [ -n "$emu_pid" ] && kill "$emu_pid" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  [ -f "$work/truck.log" ] && cat "$work/truck.log" >&2
  exit 1
}

"$truck" --help >/dev/null || fail "cyclops-truck --help"

# Frames from the leader's camera, standing in its lane on the oval.
source "$(dirname "${BASH_SOURCE[0]}")/render_frames.sh"
render_frames "$sim" "$src" "$work"

# A leader with a local centre (no platoon network).
sed -e "s#perception: ../perception/#perception: $src/config/perception/#" \
  -e "s#^platoon: .*#platoon: {transport: none}#" "$src/config/trucks/lv.yaml" >"$work/lv.yaml"
echo "local_center: {speed_mps: 0.5, gap_m: 1.0}" >>"$work/lv.yaml"

"$host" --link "$work/opencr0" --truck-id 0 --duration 60 >"$work/host.log" 2>&1 &
host_pid=$!
for _ in $(seq 50); do [ -e "$work/opencr0" ] && break; sleep 0.1; done
[ -e "$work/opencr0" ] || fail "the virtual OpenCR did not come up"

"$truck" --config "$work/lv.yaml" --port "$work/opencr0" --camera "images:$work/frames" \
  --lidar none --status-period 1 --record "$work/lv.cyrec" >"$work/truck.log" 2>&1 &
truck_pid=$!
# Three status lines (one a second): it is up, connected and has run a while, however loaded
# the machine is.
for _ in $(seq 300); do
  [ "$(grep -c 'event=status' "$work/truck.log" 2>/dev/null)" -ge 3 ] && break
  sleep 0.1
done
kill -TERM "$truck_pid"
wait "$truck_pid"
rc=$?
[ "$rc" -eq 0 ] || fail "cyclops-truck exited $rc after SIGTERM"
log=$(cat "$work/truck.log")
for want in "event=link state=connected" "lane=tracking" "mode=SAFE_STOP" "lidar_lost" \
  "event=shutdown reason=signal" "event=stopped acknowledged=yes" \
  "event=recording path=$work/lv.cyrec" "status=complete"; do
  case "$log" in *"$want"*) ;; *) fail "no '$want' in the log" ;; esac
done
# The centre it commands itself is heard: the leader misses only its lidar.
last_status=$(grep 'event=status' "$work/truck.log" | tail -1)
case "$last_status" in *"faults=lidar_lost "*) ;; *) fail "last status: $last_status" ;; esac

# The recording, replayed: perception and control again, every output identical.
out=$("$truck" --config "$work/lv.yaml" --replay "$work/lv.cyrec" 2>&1)
rc=$?
[ "$rc" -eq 0 ] || fail "replay exited $rc: $out"
case "$out" in *"frames"*"bit-exact"*) ;; *) fail "replay said: $out" ;; esac
case "$out" in *" 0 frames"*) fail "the recording holds no frames: $out" ;; esac
sed -e 's/control_rate_hz: .*/control_rate_hz: 20/' "$work/lv.yaml" >"$work/edited.yaml"
grep -q control_rate_hz "$work/lv.yaml" || echo "control_rate_hz: 20" >>"$work/edited.yaml"
cp "$work/edited.yaml" "$work/lv.yaml"
err=$("$truck" --config "$work/lv.yaml" --replay "$work/lv.cyrec" 2>&1)
[ $? -eq 2 ] || fail "a replay against an edited configuration did not exit 2: $err"
case "$err" in *"recorded with"*"another program"*) ;; *) fail "unexpected message: $err" ;; esac

# With a lidar: an emulated RPLidar A3 whose only target is well off the leader's lane.
"$emu" --link "$work/lidar0" --scene box --box-distance-m 1.5 --box-lateral-m 2.0 \
  --duration 60 >"$work/emu.log" 2>&1 &
emu_pid=$!
for _ in $(seq 50); do [ -e "$work/lidar0" ] && break; sleep 0.1; done
[ -e "$work/lidar0" ] || fail "the emulated RPLidar did not come up"
"$truck" --config "$work/lv.yaml" --port "$work/opencr0" --camera "images:$work/frames" \
  --lidar "$work/lidar0" --status-period 1 --duration 5 >"$work/truck.log" 2>&1
rc=$?
[ "$rc" -eq 0 ] || fail "cyclops-truck with a lidar exited $rc"
log=$(cat "$work/truck.log")
for want in "event=lidar state=scanning" "to=NORMAL" "event=stopped acknowledged=yes"; do
  case "$log" in *"$want"*) ;; *) fail "no '$want' in the log with a lidar" ;; esac
done
# It drove: a status line while NORMAL shows the truck moving.
grep 'event=status mode=NORMAL' "$work/truck.log" | grep -qv 'speed_mps=0.000000' ||
  fail "the leader never moved in NORMAL"

# Refused configurations.
sed -e 's/driver: rplidar/driver: velodyne/' "$work/lv.yaml" >"$work/bad.yaml"
err=$("$truck" --config "$work/bad.yaml" --port "$work/opencr0" 2>&1 >/dev/null)
rc=$?
[ "$rc" -eq 2 ] || fail "a bad config exited $rc"
case "$err" in *"$work/bad.yaml: lidar.driver"*"velodyne"*) ;; *) fail "unexpected message: $err" ;; esac
err=$("$truck" --config "$work/lv.yaml" --port "$work/opencr0" --camera "images:$work/frames" \
  --lidar /dev/nonexistent-lidar 2>&1 >/dev/null)
[ $? -eq 3 ] || fail "a missing lidar port did not exit 3"
case "$err" in *"lidar"*"/dev/nonexistent-lidar"*) ;; *) fail "unexpected message: $err" ;; esac
err=$("$truck" --config "$work/lv.yaml" --port /dev/nonexistent 2>&1 >/dev/null)
[ $? -eq 3 ] || fail "a missing port did not exit 3"
case "$err" in *"/dev/nonexistent: no such device"*) ;; *) fail "unexpected message: $err" ;; esac
echo "ok"
