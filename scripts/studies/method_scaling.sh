#!/usr/bin/env bash
# Steps per unit t~ and CPU of two methods at growing froth sizes, over the same stretches:
# t~ 0-10 from a fresh random froth (reference setting, mean area 1000), and t~ 100-110 of
# the same froth coarsened to t~ = 100 by the second method. One thread. Writes
# OUT/scaling.csv (size, stretch, method, steps, cpu_s, steps_per_t, speedup; rows appended
# to an existing table) and prints it.
#
#   scripts/studies/method_scaling.sh [-o OUT] [SIZE ...]   (default 1000 10000 100000 1000000)
#
# Environment: FROTH (the binary, default build/release/app/froth), A and B (the methods'
# --set lists on data/scenes/reference.ini: default A the paper's forward Euler at 0.01, B
# multirate at a slow step of 1 growing with sqrt(<A> / 1000), triggers waiting in their
# clusters), THREADS (default 1).
set -euo pipefail
cd "$(dirname "$0")/../.."
out=runs/method_scaling
if [[ ${1:-} == -o ]]; then out=$2; shift 2; fi
sizes=("$@")
((${#sizes[@]})) || sizes=(1000 10000 100000 1000000)
FROTH=${FROTH:-build/release/app/froth}
A=${A:---set integrator.method=euler --set integrator.dt=0.01}
B=${B:---set integrator.method=multirate --set integrator.dt=1 --set integrator.dt_area=1000 --set integrator.trigger_wait=1}
THREADS=${THREADS:-1}
mkdir -p "$out"
csv=$out/scaling.csv
[[ -f $csv ]] || echo "size,stretch,method,steps,cpu_s,steps_per_t,speedup" > "$csv"
common=(--set integrator.threads="$THREADS" --set stop.bubbles=0 --set output.checkpoint_seconds=0
  --set output.series_per_decade=2 --set output.series_first=1 --set output.validate_steps=0)
# run NAME FROM_SNAPSHOT T_END SETS...: CPU seconds and steps of one run.
run() {
  local name=$1 input=$2 tend=$3
  shift 3
  /usr/bin/time -f %U -o "$out/$name.cpu" "$FROTH" run data/scenes/reference.ini -o "$out/$name" --force \
    --set froth.input="$(realpath "$input")" --set stop.t_tilde="$tend" "${common[@]}" "$@" > "$out/$name.log" 2>&1
  local steps
  steps=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['step'])" "$out/$name/summary.json")
  echo "$steps $(tail -1 "$out/$name.cpu")"
}
for n in "${sizes[@]}"; do
  [[ -f $out/g$n.h5 ]] || "$FROTH" generate --bubbles "$n" --seed 1 -o "$out/g$n.h5" > /dev/null
  for stretch in 0-10 100-110; do
    if [[ $stretch == 0-10 ]]; then
      input=$out/g$n.h5
    else
      # The coarsened froth at t~ = 100 (method B), its clock restarted there.
      [[ -f $out/c$n/final.h5 ]] || run "c$n" "$out/g$n.h5" 100 $B > /dev/null
      input=$out/c$n/final.h5
    fi
    read -r sa ca < <(run "a_${n}_$stretch" "$input" 10 $A)
    read -r sb cb < <(run "b_${n}_$stretch" "$input" 10 $B)
    for m in a b; do
      if [[ $m == a ]]; then s=$sa c=$ca; else s=$sb c=$cb; fi
      /usr/bin/python3 -c "import sys; n,st,m,s,c,ca=sys.argv[1:]; print(f'{n},{st},{m},{s},{c},{int(s)/10.0:.1f},{float(ca)/float(c):.2f}')" \
        "$n" "$stretch" "$m" "$s" "$c" "$ca" >> "$csv"
    done
  done
done
cat "$csv"
