#!/usr/bin/env bash
# The control centre and a truck as processes on the platoon network (Cyclone DDS over
# loopback): cyclops-center serves; cyclops-truck drives a leader on the virtual OpenCR's pty
# with an emulated RPLidar and rendered frames. The centre sees the leader, its targets move
# it, its lane picture reaches the centre's Foxglove server, its e-stop stops it (the mode change
# reaches the centre as an event), a target out of
# range is refused, and a leader whose centre goes away says so (center_lost) and stops. The
# platoon runs with DDS Security (scripts/platoon-credentials.sh): a stranger's centre on the
# same network and domain can neither see, move nor stop the leader; the genuine centre can.
#   usage: center_platoon.sh <cyclops-center> <cyclops-truck> <cyclops-opencr-host> <cyclops-sim>
#          <cyclops-rplidar-emu> <source dir> <dds domain>
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/platoon_fixture.sh"
credentials="$work/credentials"
bash "$src/scripts/platoon-credentials.sh" "$credentials" >/dev/null || fail "credentials"

"$center" --help >/dev/null || fail "cyclops-center --help"

# The centre hears the leader, which comes up in NORMAL on the centre's commands.
start_platoon
"$center" set --speed 0.5 --url "$url" >/dev/null || fail "set --speed 0.5"
wait_for 10 "the leader did not drive at the centre's target" leader_speed_beyond above 0.2
[ "$(leader "t['target_speed_mps']")" = 0.5 ] || fail "the leader does not relay the target speed"

# The leader's lane picture reaches the centre's Foxglove server (rt/cyclops/camera_preview,
# which the leader's permissions let it write and the centre's let it read).
node "$src/tests/viewers/foxglove_live_check.mjs" "ws://127.0.0.1:$((19000 + domain))" \
  --timeout 15 --schema /lv/camera/lane=foxglove.CompressedImage --schema /lv/state=cyclops.TruckState \
  --min-messages 1 >"$work/preview.log" 2>&1 ||
  fail "the leader's lane picture did not reach the centre's viewers: $(tail -n 3 "$work/preview.log")"

# A target out of range: refused, with the reason, and nothing changes.
out=$("$center" set --speed 9 --url "$url" 2>&1)
[ $? -eq 2 ] || fail "set --speed 9 was not refused: $out"
case "$out" in *speed_mps*) ;; *) fail "unexpected refusal: $out" ;; esac

# A stranger's centre (no credentials) on the same domain: DDS Security keeps it out. Its
# targets and e-stop go nowhere, and it sees no truck.
rogue_url="http://127.0.0.1:$((18000 + domain + 1))"
"$center" serve --dds-domain "$domain" --listen "127.0.0.1:$((18000 + domain + 1))" \
  --foxglove "127.0.0.1:$((19000 + domain + 1))" --speed 1.2 >"$work/rogue.log" 2>&1 &
pids+=($!)
wait_for 5 "the stranger's centre did not come up" "$center" status --url "$rogue_url"
"$center" estop --url "$rogue_url" >/dev/null || fail "the stranger's estop request"
sleep 3  # the stranger's commands go out ten times a second
leader_mode_is NORMAL || fail "a stranger's e-stop reached the leader"
[ "$(leader "t['target_speed_mps']")" = 0.5 ] || fail "a stranger's target reached the leader"
[ "$("$center" status --json --url "$rogue_url" | python3 -c 'import json,sys; print(len(json.load(sys.stdin)["trucks"]))')" -eq 0 ] ||
  fail "the stranger sees the platoon: DDS Security should keep it out"

# The genuine e-stop stops it, and the mode change comes back as an event.
"$center" estop --url "$url" >/dev/null || fail "estop"
wait_for 10 "the leader did not go to EMERGENCY_STOP" leader_mode_is EMERGENCY_STOP
wait_for 10 "the leader did not stop" leader_speed_beyond below 0.05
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
