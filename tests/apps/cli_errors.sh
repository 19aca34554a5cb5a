#!/usr/bin/env bash
# The programs' command-line contracts: --help works, and a missing port is one line on stderr
# naming the port and the cause, with a non-zero exit.
# A bad scenario is refused naming the file, the key and the reason.
#   usage: cli_errors.sh <cyclops-link> <cyclops-opencr-host> <cyclops-sim>
set -uo pipefail
link=$1
host=$2
sim=$3
fail() { echo "FAIL: $*" >&2; exit 1; }

"$link" --help >/dev/null || fail "cyclops-link --help"
"$host" --help >/dev/null || fail "cyclops-opencr-host --help"

err=$("$link" --port /dev/nonexistent info 2>&1 >/dev/null)
rc=$?
[ "$rc" -ne 0 ] || fail "cyclops-link --port /dev/nonexistent exited 0"
[ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || fail "expected one line, got: $err"
[ "$err" = "cyclops-link: /dev/nonexistent: no such device" ] || fail "unexpected message: $err"

err=$("$link" --port /dev/null info 2>&1 >/dev/null)
[ $? -ne 0 ] || fail "cyclops-link --port /dev/null exited 0"
case "$err" in *"/dev/null: not a serial port"*) ;; *) fail "unexpected message: $err" ;; esac

"$sim" --help >/dev/null || fail "cyclops-sim --help"
"$sim" run --help >/dev/null || fail "cyclops-sim run --help"
listing=$("$sim" list) || fail "cyclops-sim list: a shipped scenario is invalid: $listing"
case "$listing" in *paper-scenario-1*) ;; *) fail "cyclops-sim list misses paper-scenario-1" ;; esac
bad="${TMPDIR:-/tmp}/cyclops-bad-scenario-$$.yaml"
trap 'rm -f "$bad"' EXIT
printf 'name: bad\nduration_s: 5\ntrack: t.yaml\ntrucks: [{name: LV, id: 0}]\ncenter:\n  schedule: [{t_s: 0, speed_mps: 9, gap_m: 1}]\n' >"$bad"
err=$("$sim" run "$bad" 2>&1 >/dev/null)
rc=$?
[ "$rc" -eq 2 ] || fail "cyclops-sim run <bad scenario> exited $rc"
case "$err" in *"$bad: center.schedule[0].speed_mps"*) ;; *) fail "unexpected message: $err" ;; esac
# A served run refuses the faults that are the network's, before it waits for any truck.
v2v="$(dirname "$0")/../../config/scenarios/v2v_loss_fv1.yaml"
err=$("$sim" serve "$v2v" --dir "${TMPDIR:-/tmp}/cyclops-serve-$$" --wait 30 2>&1 >/dev/null)
rc=$?
rm -rf "${TMPDIR:-/tmp}/cyclops-serve-$$"
[ "$rc" -eq 2 ] || fail "cyclops-sim serve <V2V faults> exited $rc"
case "$err" in *"v2v_loss_fv1.yaml: faults: FV1: a served run cannot"*) ;; *) fail "unexpected message: $err" ;; esac
"$sim" serve --help >/dev/null || fail "cyclops-sim serve --help"

sweep_file="$(dirname "$0")/../../config/sweeps/smallest_gap.yaml"
jobs=$("$sim" sweep "$sweep_file" --out /nonexistent --emit parallel) || fail "sweep --emit parallel"
[ "$(printf '%s\n' "$jobs" | wc -l)" -eq 18 ] || fail "expected 18 sweep jobs, got: $jobs"
"$sim" sweep "$sweep_file" --out /nonexistent --emit slurm | grep -q -- '--array=0-17' ||
  fail "sweep --emit slurm has no 0-17 array"
echo "ok"
