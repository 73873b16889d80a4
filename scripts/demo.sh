#!/usr/bin/env bash
# The main job on a small default scene: set up, then generate a Lloyd-relaxed random froth of
# 200 bubbles, validate it, and export it (picture and the other formats) into out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
froth=build/release/app/froth
out=out/demo
mkdir -p "$out"
"$froth" generate --bubbles 200 --seed 1 --lloyd 2 -o "$out/froth.h5" --force
"$froth" validate "$out/froth.h5"
for fmt in svg vtp arr fe; do
  "$froth" export "$out/froth.h5" --format "$fmt" -o "$out/froth.$fmt" --force
done
if command -v rsvg-convert >/dev/null; then
  rsvg-convert "$out/froth.svg" -o "$out/froth.png"
  echo "picture: $out/froth.png"
fi
