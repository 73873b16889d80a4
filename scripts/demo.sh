#!/usr/bin/env bash
# The main job on a small default scene: set up (packages + build), then run
# data/scenes/demo.ini (1000 bubbles coarsening, about 10 s) into runs/demo/, validate its
# final froth and draw it (runs/demo/final.svg and final.png).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
froth=build/release/app/froth
"$froth" run data/scenes/demo.ini -o runs/demo --force
"$froth" validate runs/demo/final.h5
"$froth" export runs/demo/final.h5 --format svg -o runs/demo/final.svg --force
if command -v rsvg-convert >/dev/null; then
  rsvg-convert runs/demo/final.svg -o runs/demo/final.png
  echo "picture: runs/demo/final.png"
fi
