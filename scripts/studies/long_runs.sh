#!/usr/bin/env bash
# Runs data/scenes/long.ini for many seeds, JOBS at a time (one thread each), into
# OUT/N<bubbles>_s<seed>/ (OUT defaults to runs/long), then prints how each run ended.
# usage: [JOBS=2] [FROTH=path/to/froth] [OUT=dir] scripts/studies/long_runs.sh BUBBLES FIRST_SEED LAST_SEED
# (FROTH lets long runs use a copy of the binary, so rebuilding meanwhile does not touch them.)
set -euo pipefail
cd "$(dirname "$0")/../.."
n=${1:-1000}; first=${2:-1}; last=${3:-20}
froth=${FROTH:-build/release/app/froth}
jobs=${JOBS:-2}
out=${OUT:-runs/long}
run_one() {
  local seed=$1 dir=$out/N${n}_s$1
  rm -f "$dir.time"
  # CPU time as well as wall time: with more runs than cores the wall time includes waiting.
  /usr/bin/time -a -o "$dir.time" -f "cpu %U s user %S s sys, %e s elapsed" \
    "$froth" run data/scenes/long.ini -o "$dir" --force --set froth.bubbles="$n" --set froth.seed="$seed" \
    > "$dir.log" 2>&1 || echo "seed $seed: exit $?" >> "$dir.log"
}
mkdir -p "$out"
seq "$first" "$last" | xargs -P "$jobs" -I{} bash -c "$(declare -f run_one); n=$n; froth=$froth; out=$out; run_one {}"
for s in $(seq "$first" "$last"); do
  d=$out/N${n}_s$s
  printf '%s: %s (%s)\n' "$d" "$(tail -1 "$d.log")" "$(tail -1 "$d.time" 2>/dev/null)"
done
