#!/bin/bash
# The viewer's end-to-end browser test: a small run (straight_line at
# 320x240), its viewer, then viewer_test.cjs in headless Chromium.
# usage: viewer_browser.sh TRISENSE SOURCE_DIR NODE_MODULES OUT_DIR
# Leaves OUT_DIR/run/ and OUT_DIR/viewer.png (the page's screenshot).
set -euo pipefail
trisense=$1
source_dir=$2
node_modules=$3
out=$4
rm -rf "$out"
mkdir -p "$out"
"$trisense" run "$source_dir/scenarios/straight_line.yaml" --out "$out/run" --seed 31 \
  --set camera.width_px=320 --set camera.height_px=240 >/dev/null
"$trisense" view "$out/run"
NODE_PATH="$node_modules" node "$source_dir/tests/eval/viewer/viewer_test.cjs" "$out/run" \
  "$out/viewer.png"
