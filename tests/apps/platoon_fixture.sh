# Sourced by the tests that run a platoon as processes: the virtual OpenCR and an emulated
# RPLidar on ptys, frames a simulated leader's camera saw, cyclops-center serving on the
# test's DDS domain, and cyclops-truck driving the leader on all of it over DDS.
#   the sourcing script's arguments: <cyclops-center> <cyclops-truck> <cyclops-opencr-host>
#     <cyclops-sim> <cyclops-rplidar-emu> <source dir> <dds domain>
#   set after sourcing, before start_platoon: credentials (optional; a directory from
#   scripts/platoon-credentials.sh, given to the centre and the truck)
#   gives: work url pids fail (process_test.sh), leader wait_for leader_mode_is
#     leader_speed_beyond, and start_platoon (which sets center_pid and truck_pid)
center=$1
truck=$2
host=$3
sim=$4
emu=$5
src=$6
domain=$7
url="http://127.0.0.1:$((18000 + domain))"
source "$(dirname "${BASH_SOURCE[0]}")/process_test.sh"
logs=(center truck rogue)
# A field of the leader's state in the centre's status: leader <python expression on t>.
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
leader_speed_beyond() {  # leader_speed_beyond <above|below> <m/s>
  python3 -c "import sys; v = float('$(leader "t['speed_mps']")' or 'nan'); \
sys.exit(0 if (v > $2 if '$1' == 'above' else abs(v) < $2) else 1)"
}

source "$(dirname "${BASH_SOURCE[0]}")/render_frames.sh"

start_platoon() {
  render_frames "$sim" "$src" "$work"
  sed -e "s#perception: ../perception/#perception: $src/config/perception/#" \
    -e "s#dds_config: ../dds/#dds_config: $src/config/dds/#" \
    "$src/config/trucks/lv.yaml" >"$work/lv.yaml"

  "$host" --link "$work/opencr0" --truck-id 0 --duration 120 >"$work/host.log" 2>&1 &
  pids+=($!)
  "$emu" --link "$work/lidar0" --scene box --box-distance-m 1.5 --box-lateral-m 2.0 \
    --duration 120 >"$work/emu.log" 2>&1 &
  pids+=($!)
  for _ in $(seq 50); do [ -e "$work/opencr0" ] && [ -e "$work/lidar0" ] && break; sleep 0.1; done
  [ -e "$work/opencr0" ] && [ -e "$work/lidar0" ] || fail "the virtual OpenCR or lidar did not come up"

  local secure=()
  [ -n "${credentials:-}" ] && secure=(--credentials "$credentials")
  "$center" serve --dds-domain "$domain" --listen "127.0.0.1:$((18000 + domain))" --speed 0 \
    --gap 1.0 --foxglove "127.0.0.1:$((19000 + domain))" "${secure[@]}" >"$work/center.log" 2>&1 &
  center_pid=$!
  pids+=($center_pid)
  "$truck" --config "$work/lv.yaml" --port "$work/opencr0" --camera "images:$work/frames" \
    --lidar "$work/lidar0" --platoon dds --dds-domain "$domain" \
    --dds-config "$src/config/dds/loopback.xml" "${secure[@]}" --status-period 1 --duration 60 \
    >"$work/truck.log" 2>&1 &
  truck_pid=$!
  pids+=($truck_pid)
  wait_for 20 "the centre never saw the leader in NORMAL" leader_mode_is NORMAL
}
