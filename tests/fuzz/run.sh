#!/usr/bin/env bash
# Runs each libFuzzer harness for FUZZ_SECONDS (default 60), starting from its committed corpus,
# and prints its execution rate as a BENCH line. Harnesses run side by side, one per core
# (FUZZ_JOBS, default nproc), since libFuzzer uses one core each. New inputs go to the build
# tree, never to the source corpus. Fails if any harness finds a crash; the reproducer is left in
# <build>/fuzz-artifacts/ (minimise it with -minimize_crash=1 and commit it under
# tests/fuzz/corpus/<harness>/regressions/).
#   usage: run.sh <tests-build-dir> <corpus-root> <harness>...
set -uo pipefail
build=$1
corpus=$2
shift 2
seconds=${FUZZ_SECONDS:-60}
jobs=${FUZZ_JOBS:-$(nproc)}
artifacts="$build/fuzz-artifacts"
mkdir -p "$artifacts"

fuzz_one() {
  local harness=$1
  local work="$build/fuzz-work/$harness"
  mkdir -p "$work"
  "$build/fuzz_$harness" -max_total_time="$seconds" -print_final_stats=1 -rss_limit_mb=2048 \
    -max_len=4096 -timeout=10 -artifact_prefix="$artifacts/$harness-" \
    "$work" "$corpus/$harness" >"$build/fuzz-$harness.log" 2>&1
  echo $? >"$build/fuzz-$harness.rc"
}

running=0
for harness in "$@"; do
  fuzz_one "$harness" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n
    running=$((running - 1))
  fi
done
wait

failed=0
for harness in "$@"; do
  log="$build/fuzz-$harness.log"
  rc=$(cat "$build/fuzz-$harness.rc" 2>/dev/null || echo 1)
  execs=$(awk '/stat::number_of_executed_units/ {print $2}' "$log")
  rate=$(awk '/stat::average_exec_per_sec/ {print $2}' "$log")
  printf 'BENCH fuzz_%s_exec_per_s %s exec/s\n' "$harness" "${rate:-0}"
  printf '      fuzz_%s: %s executions in %s s, rc %s\n' "$harness" "${execs:-0}" "$seconds" "$rc"
  if [ "$rc" -ne 0 ]; then
    failed=1
    grep -E 'ERROR|SUMMARY|Test unit written' "$log" | head -n 5
  fi
done
exit $failed
