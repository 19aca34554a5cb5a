#!/usr/bin/env bash
# The dashboard in headless Chromium against tests/browser/fake_centre.mjs, a stand-in for
# cyclops-center with three made-up trucks on its Foxglove server, so that the page is tested
# without DDS, the simulator or the trucks (tests/browser/dashboard_test.py; FV2 has no camera,
# so its tile must say so; the viewer connection is cut and must come back). The whole page is saved to <screenshot.png> (and -estop.png).
#   usage: dashboard_browser_fake.sh <source dir> <screenshot.png>
set -uo pipefail
src=$1
shot=$2
source "$(dirname "${BASH_SOURCE[0]}")/process_test.sh"
logs=(fake browser)
source "$(dirname "${BASH_SOURCE[0]}")/browser_tools.sh"
command -v node >/dev/null || fail "node is needed (scripts/setup.sh installs it)"

node "$src/tests/browser/fake_centre.mjs" --cameras LV,FV1 >"$work/fake.log" 2>&1 &
pids+=($!)
url=""
for _ in $(seq 100); do
  url=$(sed -n 's/^fake_centre: \(http:[^ ]*\).*/\1/p' "$work/fake.log")
  [ -n "$url" ] && break
  sleep 0.1
done
[ -n "$url" ] || fail "the fake centre did not start"

"$browser_python" "$src/tests/browser/dashboard_test.py" "$url" LV FV1 FV2 \
  --log "$work/browser.log" --screenshot "$shot" --cameras LV,FV1 --drop-viewer || fail "the dashboard test failed"
echo "PASS: dashboard in Chromium against the fake centre: connected, reconnected after a drop," \
  "trucks shown moving and plotted, driven and e-stopped from the page; screenshot $shot"
