#!/usr/bin/env bash
# McapWriter's files read by @mcap/core (tests/viewers/mcap_check.mjs): zstd chunks compressed
# in the background, uncompressed chunks written on the caller's thread, and a broken file the
# check must refuse, so that a check that passes everything fails here.
#
#   usage: read_by_mcap_core.sh MCAP_SAMPLE NODE MCAP_CHECK OUT_DIR
set -euo pipefail

sample=$1 node=$2 check=$3 out=$4
mkdir -p "$out"

"$sample" "$out/zstd.mcap" "$out/zstd.json"
"$node" "$check" "$out/zstd.mcap" "$out/zstd.json"

"$sample" "$out/plain.mcap" "$out/plain.json" --zstd-level 0 --sync --chunk-bytes 8192
"$node" "$check" "$out/plain.mcap" "$out/plain.json"

# A count off by one must fail.
sed 's/"messages": 1000/"messages": 1001/' "$out/zstd.json" >"$out/wrong_count.json"
if "$node" "$check" "$out/zstd.mcap" "$out/wrong_count.json" 2>"$out/wrong_count.err"; then
  echo "FAIL: mcap_check accepted a wrong message count" >&2
  exit 1
fi
grep -q '/sample/tf: 1000 messages, expected 1001' "$out/wrong_count.err"

"$sample" "$out/broken.mcap" "$out/broken.json" --broken
if "$node" "$check" "$out/broken.mcap" "$out/broken.json" 2>"$out/broken.err"; then
  echo "FAIL: mcap_check accepted a broken file" >&2
  exit 1
fi
for expected in 'foxglove.FrameTransform.speed_mps is not in Foxglove' \
                'foxglove.FrameTransform.translation.x is string where Foxglove' \
                'lacks required property "gap_m"'; do
  if ! grep -q "$expected" "$out/broken.err"; then
    echo "FAIL: mcap_check did not report: $expected" >&2
    cat "$out/broken.err" >&2
    exit 1
  fi
done
echo "mcap_read_by_mcap_core: passed"
