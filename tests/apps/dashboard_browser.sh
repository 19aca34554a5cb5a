#!/usr/bin/env bash
# The dashboard end to end in headless Chromium (Debian's chromium and chromedriver): a
# cyclops-center and a leader over DDS (platoon_fixture.sh), driven and e-stopped from the
# page (tests/browser/dashboard_test.py).
#   usage: dashboard_browser.sh <cyclops-center> <cyclops-truck> <cyclops-opencr-host>
#          <cyclops-sim> <cyclops-rplidar-emu> <source dir> <dds domain>
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/platoon_fixture.sh"
command -v chromium >/dev/null && command -v chromedriver >/dev/null ||
  fail "chromium and chromedriver are needed (scripts/setup.sh installs them)"

start_platoon
env -u LD_PRELOAD -u ASAN_OPTIONS python3 "$src/tests/browser/dashboard_test.py" "$url" "$work/browser.log" ||
  fail "the dashboard test failed"
"$center" status --url "$url" | grep -q "EMERGENCY STOP" || fail "the centre did not take the e-stop"
echo "PASS: dashboard in Chromium: loaded, values updating, driven and e-stopped from the page"
