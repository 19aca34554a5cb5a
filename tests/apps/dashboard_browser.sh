#!/usr/bin/env bash
# The dashboard end to end in headless Chromium (Debian's chromium, chromedriver and
# python3-selenium): a simulated three-truck platoon running live on the platoon network
# (`cyclops-sim run --live`, DDS over loopback, the real perception on rendered frames) and
# cyclops-center serving the dashboard and its Foxglove server, with the track's map; the page
# shows the trucks, its values update, the map's trucks move, every truck's lane picture
# arrives, a speed set on the page drives them and a click on E-STOP stops them all
# (tests/browser/dashboard_test.py). With <screenshot.png>, the whole page is saved there.
#   usage: dashboard_browser.sh <cyclops-center> <cyclops-sim> <source dir> <dds domain>
#                               [screenshot.png]
set -uo pipefail
center=$1
sim=$2
src=$3
domain=$4
shot=${5:-}
url="http://127.0.0.1:$((18000 + domain))"
source "$(dirname "${BASH_SOURCE[0]}")/process_test.sh"
logs=(center sim browser)
source "$(dirname "${BASH_SOURCE[0]}")/browser_tools.sh"

cat >"$work/live.yaml" <<YAML
name: live-platoon
duration_s: 100
track: $src/config/tracks/k_track_oval.yaml
start_s_m: 7.0
trucks: [{name: LV, id: 0}, {name: FV1, id: 1}, {name: FV2, id: 2}]
center: {schedule: [{t_s: 0, speed_mps: 0.0, gap_m: 1.2}]}
perception: {mode: sensors}
YAML
"$center" serve --dds-domain "$domain" --listen "127.0.0.1:$((18000 + domain))" --speed 0.6 \
  --gap 1.2 --foxglove "127.0.0.1:$((19000 + domain))" \
  --track "$src/config/tracks/k_track_oval.yaml" >"$work/center.log" 2>&1 &
pids+=($!)
"$sim" run "$work/live.yaml" --live --dds-domain "$domain" --quiet >"$work/sim.log" 2>&1 &
pids+=($!)

"$browser_python" "$src/tests/browser/dashboard_test.py" "$url" LV FV1 FV2 \
  --log "$work/browser.log" --cameras LV,FV1,FV2 ${shot:+--screenshot "$shot"} ||
  fail "the dashboard test failed"
"$center" status --url "$url" | grep -q "EMERGENCY STOP" || fail "the centre did not take the e-stop"
echo "PASS: dashboard in Chromium: three simulated trucks shown, updating, driven and e-stopped from the page"
