#!/usr/bin/env bash
# The dependency check must pass on the tree and must catch a broken rule: a fake tree where
# control includes OpenCV and perception, and comms includes the truck stack.
#   usage: check_layers_test.sh <source dir>
set -euo pipefail
src=$1
python3 "$src/scripts/check_layers.py" "$src"

fake=$(mktemp -d)
trap 'rm -rf "$fake"' EXIT
mkdir -p "$fake/jetson/control/src" "$fake/jetson/perception/lane/include/cyclops/perception" \
  "$fake/jetson/truck/include/cyclops/truck" "$fake/jetson/comms/platoon/src"
touch "$fake/jetson/perception/lane/include/cyclops/perception/lane_detector.hpp"
touch "$fake/jetson/truck/include/cyclops/truck/truck_stack.hpp"
printf '#include <opencv2/core.hpp>\n#include "cyclops/perception/lane_detector.hpp"\n' \
  >"$fake/jetson/control/src/gap.cpp"
printf '#include "cyclops/truck/truck_stack.hpp"\n' >"$fake/jetson/comms/platoon/src/wire.cpp"
if out=$(python3 "$src/scripts/check_layers.py" "$fake" 2>&1); then
  echo "check_layers passed a tree that breaks the rules:" >&2
  echo "$out" >&2
  exit 1
fi
for expected in "control includes opencv2/core.hpp" \
  "control includes cyclops/perception/lane_detector.hpp from perception" \
  "comms includes cyclops/truck/truck_stack.hpp from truck"; do
  grep -qF "$expected" <<<"$out" || { echo "not reported: $expected" >&2; echo "$out" >&2; exit 1; }
done
echo "check_layers: the tree passes, and a broken rule is caught"
