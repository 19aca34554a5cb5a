#!/usr/bin/env bash
# The main job: set up, build, and run paper Scenario 1 in the lock-step simulator (three
# trucks on the K-Track oval, each its real firmware core and truck stack) with its report:
# CSVs, summary.json and the paper's figures in out/paper-scenario-1 (or SCENARIO and OUT).
#
# Then a live exchange between the Jetson's link (cyclops-link, through libserialport) and the
# firmware core's host build (cyclops-opencr-host) over a pty: the Hello, the parameters, a
# drive at 0.8 m/s with its telemetry, an e-stop and its clear, and the firmware's watchdog
# stopping the truck once the Jetson falls silent.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"

bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release --target cyclops-sim cyclops-opencr-host cyclops-link \
  cyclops_pty_shim

bin=build/release
scenario=${SCENARIO:-config/scenarios/paper_scenario1.yaml}
out=${OUT:-out/$(basename "$scenario" .yaml | tr _ -)}
# The run as an MCAP file too, to open in Foxglove with config/foxglove/cyclops.json
# (docs/viewers.md).
printf '\n== cyclops-sim run %s --out %s --mcap %s/run.mcap\n' "$scenario" "$out" "$out"
"$bin/jetson/apps/cyclops-sim/cyclops-sim" run "$scenario" --out "$out" --mcap "$out/run.mcap"

link="${TMPDIR:-/tmp}/cyclops-opencr-$$"
# Debian's libserialport cannot open a pty by itself; the test shim makes it (tests/support).
export LD_PRELOAD="$repo/$bin/tests/libcyclops_pty_shim.so"

"$bin/firmware-opencr/app/host/cyclops-opencr-host" --link "$link" --truck-id 1 &
firmware=$!
trap 'kill $firmware 2>/dev/null; wait $firmware 2>/dev/null || true' EXIT
for _ in $(seq 100); do [ -e "$link" ] && break; sleep 0.02; done

cyclops_link() { "$bin/jetson/apps/cyclops-link/cyclops-link" --port "$link" --truck 1 "$@"; }
step() { printf '\n== %s\n' "$*"; }

step "the firmware link, live: cyclops-link and the virtual OpenCR on a pty"
step "cyclops-link info: the firmware's Hello and the link counters"
cyclops_link info
step "cyclops-link param list: the firmware's parameter table"
cyclops_link param list
step "cyclops-link param set speed_kp 0.9 (acknowledged), then an out-of-range value (refused)"
cyclops_link param set speed_kp 0.9
cyclops_link param set speed_kp 25 || echo "(refused, as it should be)"
step "cyclops-link drive --speed 0.8 --steer 0.05 --duration 3: arm, drive, stop"
cyclops_link drive --speed 0.8 --steer 0.05 --duration 3 --rate 4
step "cyclops-link estop, then clear-estop"
cyclops_link estop
cyclops_link clear-estop
step "the Jetson drives, then falls silent: the firmware's command watchdog takes over"
cyclops_link drive --speed 1.0 --duration 2.5 --go-silent-after 1.5 --rate 10
