#!/usr/bin/env bash
# The programs' command-line contracts: --help works, and a missing port is one line on stderr
# naming the port and the cause, with a non-zero exit.
#   usage: cli_errors.sh <cyclops-link> <cyclops-opencr-host>
set -uo pipefail
link=$1
host=$2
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
echo "ok"
