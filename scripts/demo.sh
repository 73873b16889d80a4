#!/usr/bin/env bash
# The main job on a small default scene: set up (packages + build), then run a small ensemble
# that coarsens through T1s and T2s (data/scenes/demo_ensemble.ini: 6 samples of 300 random
# bubbles down to 30 with the reference model, 2 at a time, about 2 minutes here) into
# runs/demo/, analyse it (scaling values with errors, figures in runs/demo/analysis/), and
# validate and draw the final froth of its first sample, and make a video of that sample's
# coarsening (runs/demo/coarsening.mp4, froth movie).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup/setup.sh
froth=build/release/app/froth
# An ensemble of the demo is resumed; one made by an older froth (whose scene.ini lists other
# keys) is kept aside in runs/demo.previous and the demo starts afresh.
status=0
"$froth" ensemble data/scenes/demo_ensemble.ini --samples 6 --jobs 2 -o runs/demo || status=$?
if [ "$status" -ne 0 ]; then
  # Status 2 with a scene.ini there: the directory holds another scene's ensemble.
  [ "$status" -eq 2 ] && [ -f runs/demo/scene.ini ] || exit "$status"
  rm -rf runs/demo.previous
  mv runs/demo runs/demo.previous
  echo "demo: runs/demo was made by another froth or scene; kept as runs/demo.previous, starting afresh"
  "$froth" ensemble data/scenes/demo_ensemble.ini --samples 6 --jobs 2 -o runs/demo
fi
"$froth" analyze runs/demo -o runs/demo/analysis --force
"$froth" validate runs/demo/sample_000/final.h5
"$froth" export runs/demo/sample_000/final.h5 --format svg -o runs/demo/final.svg --force
"$froth" movie runs/demo/sample_000 -o runs/demo/coarsening.mp4 --force
if command -v rsvg-convert >/dev/null; then
  rsvg-convert runs/demo/final.svg -o runs/demo/final.png
  echo "picture of a coarsened froth: runs/demo/final.png"
fi
echo "scaling table: runs/demo/analysis/analysis.json; figures: runs/demo/analysis/*.png"
