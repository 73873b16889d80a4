#!/usr/bin/env bash
# A real full disk (issue 12, case 11): froth generate and froth run on a 600 KiB tmpfs filled
# to leave FREE KiB, for FREE from 0 to 300. Every command must end with status 0 or 3 (never a
# signal), leave no NAME.tmp, keep any checkpoint valid, and a run must resume to its end once
# space is freed. Needs root (mount); the suite tests the same paths with a file size limit.
#   scripts/tests/root/full_disk.sh [FROTH]        (default build/release/app/froth)
set -uo pipefail
cd "$(dirname "$0")/../../.."
F=$(realpath "${1:-build/release/app/froth}")
scene=$(realpath data/scenes/demo.ini)
mnt=$(mktemp -d)
trap 'umount "$mnt" 2>/dev/null; rmdir "$mnt"' EXIT
mount -t tmpfs -o size=600k tmpfs "$mnt" || { echo "full_disk: cannot mount a tmpfs (not root?)" >&2; exit 2; }
bad=0
for free in 0 4 8 12 16 24 32 40 50 60 75 90 110 128 150 175 200 250 300; do
  rm -rf "${mnt:?}"/*
  avail=$(df -k "$mnt" | awk 'NR==2{print $4}')
  ((avail > free)) && dd if=/dev/zero of="$mnt/fill" bs=1k count=$((avail - free)) 2>/dev/null
  "$F" generate --bubbles 200 -o "$mnt/g.h5" >/dev/null 2>&1; g=$?
  "$F" run "$scene" -o "$mnt/r" --set froth.bubbles=200 --set stop.steps=3000 --set stop.t_tilde=0 \
    --set output.checkpoint_steps=200 >/dev/null 2>&1; r=$?
  ck=none
  [[ -f $mnt/r/checkpoint.h5 ]] && { "$F" validate "$mnt/r/checkpoint.h5" >/dev/null 2>&1 && ck=valid || ck=INVALID; }
  tmp=$(find "$mnt" -name '*.tmp' | wc -l)
  rm -f "$mnt/fill" "$mnt/g.h5"
  resumed=-
  if [[ $r == 3 && $ck == valid ]]; then "$F" run --resume "$mnt/r" >/dev/null 2>&1; resumed=$?; fi
  echo "free ${free} KiB: generate $g, run $r, checkpoint $ck, temporaries $tmp, resumed $resumed"
  [[ $g == 0 || $g == 3 ]] && [[ $r == 0 || $r == 3 ]] && [[ $ck != INVALID && $tmp == 0 ]] \
    && [[ $resumed == - || $resumed == 0 ]] || bad=1
done
((bad)) && { echo "full_disk: FAILED" >&2; exit 1; }
echo "full_disk: every command stopped cleanly"
