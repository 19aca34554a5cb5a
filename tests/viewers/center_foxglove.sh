#!/usr/bin/env bash
# cyclops-center's live Foxglove server as Foxglove's own client sees it
# (tests/viewers/foxglove_live_check.mjs, @foxglove/ws-protocol): a simulated platoon driving
# live on the platoon network, the centre with the track's map; every truck's state channel
# advertised with its schema and changing as the platoon drives, the map's channels, the events
# and the centre's view; the targets and the e-stop as service calls, which the platoon obeys.
#   usage: center_foxglove.sh <cyclops-center> <cyclops-sim> <node> <source dir> <dds domain>
set -uo pipefail
center=$1 sim=$2 node=$3 src=$4 domain=$5
source "$src/tests/apps/process_test.sh"
logs=(center sim check)
api="http://127.0.0.1:$((18000 + domain))"
url="ws://127.0.0.1:$((19000 + domain))"
check="$src/tests/viewers/foxglove_live_check.mjs"

cat >"$work/live.yaml" <<YAML
name: live-platoon
duration_s: 100
track: $src/config/tracks/k_track_oval.yaml
start_s_m: 7.0
trucks: [{name: LV, id: 0}, {name: FV1, id: 1}, {name: FV2, id: 2}]
center: {schedule: [{t_s: 0, speed_mps: 0.0, gap_m: 1.2}]}
YAML
"$center" serve --dds-domain "$domain" --listen "127.0.0.1:$((18000 + domain))" --speed 0.8 \
  --gap 1.2 --foxglove "127.0.0.1:$((19000 + domain))" \
  --track "$src/config/tracks/k_track_oval.yaml" >"$work/center.log" 2>&1 &
pids+=($!)
"$sim" run "$work/live.yaml" --live --dds-domain "$domain" --quiet >"$work/sim.log" 2>&1 &
pids+=($!)
# A truck's channels are advertised when the centre first hears it.
for _ in $(seq 300); do
  [ "$("$center" status --url "$api" --json 2>/dev/null | grep -o '"name": *"FV2"')" ] && break
  sleep 0.1
done

"$node" "$check" "$url" --timeout 20 --min-messages 1 \
  --schema /lv/state=cyclops.TruckState --schema /fv1/state=cyclops.TruckState \
  --schema /fv2/state=cyclops.TruckState --schema /trucks=foxglove.SceneUpdate \
  --schema /track=foxglove.SceneUpdate --schema /tf=foxglove.FrameTransform \
  --schema /center/status=cyclops.CenterStatus \
  --schema /center/command=cyclops.CenterCommand \
  --changes /fv1/state:speed_mps --changes /fv2/state:gap_m --changes /tf:translation.x \
  --call '/center/set_targets={"speed_mps":1.0}' >"$work/check.log" 2>&1 ||
  fail "the centre's live Foxglove server is not what Foxglove expects"
cat "$work/check.log"
grep -q '^call /center/set_targets .*"speed_mps":1' "$work/check.log" ||
  fail "the targets service did not answer with the targets"
"$center" status --url "$api" | grep -q "targets: 1.00 m/s" ||
  fail "the centre did not take the target speed set through Foxglove"

# Subscribed first, then the e-stop: every truck's mode change arrives as an event, and its
# state's mode changes.
"$node" "$check" "$url" --timeout 20 --schema /events=cyclops.PlatoonEvent \
  --changes /lv/state:mode --changes /fv2/state:mode --call '/center/estop={}' \
  >"$work/check.log" 2>&1 || fail "the e-stop through Foxglove was not seen there"
grep -q 'EMERGENCY_STOP' "$work/check.log" || fail "no EMERGENCY_STOP on the channels"
for _ in $(seq 100); do
  [ "$("$center" status --url "$api" | grep -c EMERGENCY_STOP)" -ge 3 ] && break
  sleep 0.1
done
"$center" status --url "$api" | grep -q "EMERGENCY STOP" || fail "the centre did not take the e-stop"
[ "$("$center" status --url "$api" | grep -c EMERGENCY_STOP)" -ge 3 ] ||
  fail "not every truck stopped on the e-stop called through Foxglove"
"$node" "$check" "$url" --timeout 5 --call '/center/set_targets={"speed_mps":9}' \
  >"$work/check.log" 2>&1 && fail "a target out of range was taken through Foxglove"
grep -q "outside" "$work/check.log" || fail "a refused target did not say why"
echo "PASS: cyclops-center's Foxglove server: channels, schemas, changing states, services"
