#!/usr/bin/env bash
# Fails if the committed seed corpora differ from what make_fuzz_seeds writes now (after a
# schema change, say): regenerate with  build/host/tests/make_fuzz_seeds tests/fuzz/corpus
set -euo pipefail
generator=$1
corpus=$2
fresh=$(mktemp -d)
trap 'rm -rf "$fresh"' EXIT
"$generator" "$fresh" >/dev/null
status=0
for dir in "$fresh"/*/; do
  harness=$(basename "$dir")
  if ! diff -r -q "$fresh/$harness/seeds" "$corpus/$harness/seeds"; then
    status=1
  fi
done
[ $status -eq 0 ] || echo "seed corpora are stale: run make_fuzz_seeds $corpus" >&2
exit $status
