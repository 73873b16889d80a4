#!/usr/bin/env bash
# Runs data/scenes/long.ini for many seeds, two at a time (one thread each), into
# runs/long/N<bubbles>_s<seed>/, then prints wall time and event totals per run.
# usage: scripts/long_runs.sh BUBBLES FIRST_SEED LAST_SEED
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-1000}; first=${2:-1}; last=${3:-20}
froth=build/release/app/froth
run_one() {
  local seed=$1 dir=runs/long/N${n}_s$1
  "$froth" run data/scenes/long.ini -o "$dir" --force --set froth.bubbles="$n" --set froth.seed="$seed" \
    > "$dir.log" 2>&1 || echo "seed $seed: exit $?" >> "$dir.log"
}
mkdir -p runs/long
seq "$first" "$last" | xargs -P 2 -I{} bash -c "$(declare -f run_one); n=$n; froth=$froth; run_one {}"
for s in $(seq "$first" "$last"); do
  d=runs/long/N${n}_s$s
  printf '%s: ' "$d"; tail -1 "$d.log"
done
