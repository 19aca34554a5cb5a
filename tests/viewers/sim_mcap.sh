#!/usr/bin/env bash
# A simulated run as an MCAP file, read back by @mcap/core (tests/viewers/mcap_check.mjs): paper
# Scenario 1 with the real perception on rendered frames, `--mcap` and `--out`; every channel's
# schema and message count in the file against what the run says it gave its viewer
# (summary.json), Foxglove's schemas against @foxglove/schemas, a seek to the middle. Then one
# truck's recording of the same run replayed with `replay --mcap`, and that file checked too.
#   usage: sim_mcap.sh <cyclops-sim> <source dir> <seconds>
set -uo pipefail
sim=$1
src=$2
seconds=$3
source "$src/tests/apps/process_test.sh"
logs=(run replay check)
command -v node >/dev/null || fail "node is needed (scripts/setup.sh installs it)"

"$sim" run "$src/config/scenarios/paper_scenario1.yaml" --duration "$seconds" --quiet \
  --out "$work/out" --mcap "$work/run.mcap" --record "$work/rec" >"$work/run.log" 2>&1 ||
  fail "the run failed"
grep -q "^MCAP $work/run.mcap: " "$work/run.log" || fail "the run did not say what it wrote"
node "$src/tests/viewers/mcap_check.mjs" "$work/run.mcap" "$work/out/summary.json" \
  >"$work/check.log" 2>&1 || fail "the run's MCAP file does not hold what its summary says"
cat "$work/check.log"
for topic in /track /trucks /tf /events /center/command /lv/state /fv1/lidar /fv2/camera \
  /fv2/camera/lane; do
  grep -q "\"topic\": \"$topic\"" "$work/out/summary.json" || fail "no $topic in the run's file"
done
# The shipped Foxglove layout shows this file: every topic and field it names is in it.
node "$src/tests/viewers/layout_check.mjs" "$src/config/foxglove/cyclops.json" "$work/run.mcap" ||
  fail "config/foxglove/cyclops.json names what the run's file does not hold"

"$sim" replay "$work/rec/FV1.cyrec" --mcap "$work/fv1.mcap" >"$work/replay.log" 2>&1 ||
  fail "the replay failed"
grep -q "bit-exact" "$work/replay.log" || fail "the replay with --mcap was not bit-exact"
# The replay's file has no summary of its own: its channels, and at least a message on each.
node "$src/tests/viewers/mcap_check.mjs" --list "$work/fv1.mcap" >"$work/check.log" 2>&1 ||
  fail "the replay's MCAP file does not read"
for topic in /fv1/state /fv1/lidar /fv1/camera /fv1/camera/lane /events; do
  grep -q "^$topic " "$work/check.log" || fail "no $topic in the replay's file"
done
cat "$work/check.log"
echo "PASS: a run and a replay as MCAP files, read by @mcap/core"
