#!/usr/bin/env bash
# The distributed simulation (scripts/distributed-sim.sh): cyclops-sim serves the world in real
# time and three cyclops-truck processes drive the platoon over their ptys, sockets and DDS.
#   scenario1  paper Scenario 1, each process in its own network namespace where this machine
#              makes them (on loopback where it cannot): the lock-step run's thresholds
#              (tests/scenario/shipped_scenarios_test.cpp) hold. With
#              CYCLOPS_COMPARE_LOCKSTEP=1 it also runs the scenario in lock step and prints the
#              differences (docs/distributed-sim.md has them; CI spares the 30 s).
#   faults     20% packet loss on FV1's cable: no collision, FV1 reports DEGRADED (v2v_lossy) and
#              the platoon drives on through it (no stop, every truck in its lane, for 12 s);
#              a 3 s blackout of FV1 (from 6 s): FV1 degrades for its lost predecessor, its gap reference
#              widens, and it is back in NORMAL once the blackout ends; no collision. Needs
#              network namespaces: exits 77 (skipped) where there are none.
#   delay      every packet to and from FV1 held 50 ms +- 20 ms from 5 s: FV1 reports its V2V as
#              late (v2v_late, its log's received-state age about 50 ms), widens its gap, no
#              collision, no departure; held 300 ms from 5 s: DEGRADED (v2v_late, sensor-only)
#              and a larger gap, no collision. The platoon runs with DDS Security.
#   usage: distributed_platoon.sh scenario1|faults|delay <build dir> <source dir> <dds domain>
set -uo pipefail
what=$1
build=$2
src=$3
domain=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
netns_works() {
  local ns="cyclops-probe-$$"
  ip netns add "$ns" 2>/dev/null || return 1
  ip netns del "$ns"
}
dist() { bash "$src/scripts/distributed-sim.sh" --build "$build" --domain "$domain" "$@"; }
# check SUMMARY_DIR <<'PY' ... PY: the Python on stdin judges the run (summary.json as `s`, the
# CSVs as `rows`, the run's directory as `out`), calling want(ok, what) for each point.
check() {
  local judge
  judge=$(cat)
  python3 - "$1" "$judge" <<'PY'
import csv, json, sys
out, judge = sys.argv[1], sys.argv[2]
s = json.load(open(f"{out}/summary.json"))
rows = {name: list(csv.DictReader(open(f"{out}/{name}.csv"))) for name in s["trucks"]}
problems = []
def want(ok, what):
    if not ok:
        problems.append(what)
exec(judge)
for p in problems:
    print("  not met:", p)
sys.exit(1 if problems else 0)
PY
}

case "$what" in
  scenario1)
    scenario="$src/config/scenarios/paper_scenario1.yaml"
    flags=()
    if netns_works; then flags+=(--netns); else echo "no network namespaces here: on loopback"; fi
    dist "${flags[@]}" --out "$work/dist" "$scenario" >"$work/dist.txt" 2>&1 ||
      { cat "$work/dist.txt"; fail "the distributed run"; }
    cat "$work/dist.txt"
    # The thresholds of ShippedScenarios.PaperScenario1KeepsTheGapWhileThePlatoonSpeedsUp.
    check "$work/dist" <<'PY' || fail "the distributed run misses the lock-step thresholds"
for name, m in s["trucks"].items():
    want(m["lane_departures"] == 0, f"{name}: no lane departure")
    want(m["collisions"] == 0, f"{name}: no collision")
    want(m["lateral_error_max_m"] < 0.06, f"{name}: lateral error max {m['lateral_error_max_m']:.3f} < 0.06 m")
    if name != "LV":
        want(m["gap_error_rms_m"] < 0.03, f"{name}: gap error rms {m['gap_error_rms_m']:.3f} < 0.03 m")
        want(m["min_gap_m"] > 1.0, f"{name}: min gap {m['min_gap_m']:.3f} > 1.0 m")
want(abs(float(rows["LV"][-1]["speed_mps"]) - 1.2) < 0.05, "LV ends at 1.2 m/s")
want(s["string_stability_ratios"][0] < 1.25, f"string stability {s['string_stability_ratios'][0]:.3f} < 1.25")
net = [l.strip() for l in open(f"{out}/sim.log", errors="replace") if l.startswith("platoon network:")]
want(net and " 0 not sent" in net[0] and " 0 truck states refused" in net[0], f"every centre command went out, no state refused: {net}")
PY
    [ "${CYCLOPS_COMPARE_LOCKSTEP:-0}" = 1 ] || { echo "PASS: $what"; exit 0; }
    "$build/jetson/apps/cyclops-sim/cyclops-sim" run "$scenario" --quiet --out "$work/lock" \
      >/dev/null || fail "the lock-step run"
    python3 - "$work/lock/summary.json" "$work/dist/summary.json" <<'PY'
import json, sys
lock, dist = (json.load(open(p)) for p in sys.argv[1:3])
print("\nlock-step vs distributed (paper Scenario 1):")
print(f"{'truck':6} {'metric':22} {'lock-step':>10} {'distributed':>12} {'difference':>11}")
for name in lock["trucks"]:
    for key in ("lateral_error_rms_m", "lateral_error_max_m", "gap_error_rms_m", "gap_error_max_m", "min_gap_m"):
        a, b = lock["trucks"][name][key], dist["trucks"][name][key]
        if a is None or b is None:
            continue
        print(f"{name:6} {key:22} {a:10.4f} {b:12.4f} {b - a:+11.4f}")
a, b = lock["string_stability_ratios"][0], dist["string_stability_ratios"][0]
print(f"{'':6} {'string_stability':22} {a:10.4f} {b:12.4f} {b - a:+11.4f}")
print(f"{'':6} {'startup_s':22} {lock['startup_s']:10.3f} {dist['startup_s']:12.3f} {dist['startup_s'] - lock['startup_s']:+11.3f}")
PY
    ;;
  faults)
    netns_works || { echo "SKIP: this machine makes no network namespaces"; exit 77; }
    scenario="$src/config/scenarios/paper_scenario1.yaml"
    dist --netns --loss FV1:20 --duration 12 --out "$work/loss" "$scenario" >"$work/loss.txt" 2>&1 ||
      { cat "$work/loss.txt"; fail "the run with 20% loss"; }
    cat "$work/loss.txt"
    check "$work/loss" <<'PY' || fail "20% loss on FV1"
for name, m in s["trucks"].items():
    want(m["collisions"] == 0, f"{name}: no collision")
degraded = [c for c in s["trucks"]["FV1"]["mode_changes"] if c["to"] == "DEGRADED"]
want(degraded, "FV1 reports DEGRADED")
want(any("v2v_lossy" in c["cause"] for c in degraded), f"FV1 DEGRADED for v2v_lossy: {degraded}")
# Lossy V2V costs FV1 its predecessor's speed, not the platoon its drive: sensor-only following
# with a widened gap, and no truck stops.
for name, m in s["trucks"].items():
    want(m["lane_departures"] == 0, f"{name}: no lane departure")
    stops = [c for c in m["mode_changes"] if c["to"] in ("SAFE_STOP", "EMERGENCY_STOP")]
    want(not stops, f"{name}: no stop in the lossy run: {stops}")
    want(float(rows[name][-1]["speed_mps"]) > 0.4, f"{name} still drives at the end: {rows[name][-1]['speed_mps']} m/s")
PY

    dist --netns --blackout FV1:6:3 --duration 12 --out "$work/blackout" "$scenario" \
      >"$work/blackout.txt" 2>&1 || { cat "$work/blackout.txt"; fail "the run with a blackout"; }
    cat "$work/blackout.txt"
    check "$work/blackout" <<'PY' || fail "a 3 s blackout of FV1"
for name, m in s["trucks"].items():
    want(m["collisions"] == 0, f"{name}: no collision")
# Cut off from the network, FV1 is cut off from the simulator's report too: what it did in
# the blackout is in its own log, and its gap reference reaches the report once it is back.
modes = [l.split("event=mode ")[1].split(" speed_mps")[0] for l in open(f"{out}/fv1.log", errors="replace") if "event=mode " in l]
want(any("to=DEGRADED cause=predecessor_lost" in m for m in modes), f"FV1 degrades for its lost predecessor: {modes}")
after = modes[[i for i, m in enumerate(modes) if "to=DEGRADED" in m][0] + 1:] if any("to=DEGRADED" in m for m in modes) else []
want(after and after[0].startswith("from=DEGRADED to=NORMAL"), f"FV1 is back in NORMAL after the blackout: {modes}")
fv1 = rows["FV1"]
before = [float(r["gap_ref_m"]) for r in fv1 if 3 < float(r["t_s"]) < 6 and r["gap_ref_m"]]
widest = [float(r["gap_ref_m"]) for r in fv1 if 6 < float(r["t_s"]) < 11 and r["gap_ref_m"]]
want(before and widest and max(widest) > max(before) + 0.2, "FV1's gap reference widens in the blackout")
degraded = [c for c in s["trucks"]["FV2"]["mode_changes"] if c["to"] == "DEGRADED" and "predecessor_lost" in c["cause"]]
want(degraded and 6 < degraded[0]["t_s"] < 8, f"FV2 degrades when FV1 falls silent: {degraded}")
PY
    ;;
  delay)
    netns_works || { echo "SKIP: this machine makes no network namespaces"; exit 77; }
    scenario="$src/config/scenarios/paper_scenario1.yaml"
    bash "$src/scripts/platoon-credentials.sh" "$work/credentials" >/dev/null || fail "credentials"
    for held in 50:20 300; do
      dist --netns --credentials "$work/credentials" --delay "FV1:$held@5" --duration 16 \
        --out "$work/late$held" "$scenario" >"$work/late.txt" 2>&1 ||
        { cat "$work/late.txt"; fail "the run with FV1's packets held $held ms"; }
      cat "$work/late.txt"
      check "$work/late$held" <<PY || fail "FV1's packets held $held ms"
held_ms = float("$held".split(":")[0])
for name, m in s["trucks"].items():
    want(m["collisions"] == 0, f"{name}: no collision")
    want(m["lane_departures"] == 0, f"{name}: no lane departure")
log = [l for l in open(f"{out}/fv1.log", errors="replace")]
modes = [l.split("event=mode ")[1].split(" speed_mps")[0] for l in log if "event=mode " in l]
want(any("to=DEGRADED" in m and "v2v_late" in m for m in modes), f"FV1 reports its V2V late: {modes}")
ages = [int(l.split("v2v_age_ms=")[1].split()[0]) for l in log if "event=status" in l and "v2v_age_ms=" in l]
want(ages and min(ages[:3]) < 20, f"FV1's received states are young before the delay: {ages}")
want(ages and abs(ages[-1] - held_ms) < 0.4 * held_ms + 10, f"FV1's received states are {held_ms:.0f} ms old at the end: {ages}")
fv1 = rows["FV1"]
before = [float(r["gap_ref_m"]) for r in fv1 if 2 < float(r["t_s"]) < 5 and r["gap_ref_m"]]
after = [float(r["gap_ref_m"]) for r in fv1 if 8 < float(r["t_s"]) and r["gap_ref_m"]]
want(before and after and max(after) > max(before) + 0.2, f"FV1's gap reference widens: {max(before or [0]):.2f} -> {max(after or [0]):.2f} m")
gaps = [float(r["gap_m"]) for r in fv1 if 12 < float(r["t_s"]) and r["gap_m"]]
want(gaps and min(gaps) > max(before) + 0.1, f"FV1 keeps a larger gap: {min(gaps or [0]):.2f} m")
PY
    done
    ;;
  *) fail "what: scenario1, faults or delay" ;;
esac
echo "PASS: $what"
