#!/usr/bin/env bash
# The live Foxglove server as Foxglove's own client sees it: foxglove_sample_server (the C++
# server with sample channels and a service) checked by foxglove_live_check.mjs, which speaks
# @foxglove/ws-protocol's FoxgloveClient over `ws`. The check must also catch what is wrong:
# a topic not advertised, a wrong schema, a field that never changes, a failing service call.
#   usage: foxglove_live_by_ws_protocol.sh <foxglove_sample_server> <node> <source dir>
set -uo pipefail
server=$1 node=$2 src=$3
source "$src/tests/apps/process_test.sh"
check="$src/tests/viewers/foxglove_live_check.mjs"
logs=(server check)

"$server" --port 0 >"$work/server.log" 2>&1 &
server_pid=$!
pids+=("$server_pid")
for _ in $(seq 100); do
  grep -q '^listening on ' "$work/server.log" && break
  kill -0 "$server_pid" 2>/dev/null || fail "foxglove_sample_server exited before listening"
  sleep 0.1
done
port=$(sed -n 's/^listening on \([0-9]*\)$/\1/p' "$work/server.log")
[ -n "$port" ] || fail "foxglove_sample_server did not say where it listens"
url="ws://127.0.0.1:$port"

"$node" "$check" "$url" --topic /sample/events --topic /sample/track \
  --schema /sample/state=cyclops.SampleState --changes /sample/state:speed_mps \
  --call '/sample/set_speed={"speed_mps":1.5}' --min-messages 1 --timeout 15 \
  >"$work/check.log" 2>&1 || fail "the live check failed on the sample server"
cat "$work/check.log"
grep -q '^call /sample/set_speed .* -> (json) {"speed_mps":1.5}$' "$work/check.log" ||
  fail "the service's answer was not printed"

# Each must fail, and say why.
expect_failure() {
  local why=$1
  shift
  "$node" "$check" "$url" --timeout 2 "$@" >"$work/check.log" 2>&1 &&
    fail "the check passed with $*"
  grep -q "FAIL: .*$why" "$work/check.log" || fail "the check's failure for $* does not say '$why'"
  echo "refused as expected: $* ($(grep 'FAIL:' "$work/check.log"))"
}
expect_failure "not advertised: /sample/missing" --topic /sample/missing
expect_failure "expected 'cyclops.Other'" --schema /sample/state=cyclops.Other
expect_failure "never changed: /sample/track:length_m" --changes /sample/track:length_m
expect_failure "failed: set_speed takes" --call '/sample/set_speed={"speed_mps":9}'
"$node" "$check" --timeout 1 >/dev/null 2>&1
[ $? -eq 2 ] || fail "a command line without a URL did not exit 2"

# The server stops cleanly on SIGTERM.
kill -TERM "$server_pid"
wait "$server_pid"
rc=$?
[ "$rc" -eq 0 ] || fail "foxglove_sample_server exited $rc after SIGTERM"
grep -q '^stopped: ' "$work/server.log" || fail "foxglove_sample_server did not report stopping"
echo "PASS"
