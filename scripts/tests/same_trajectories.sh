#!/usr/bin/env bash
# Checks that two froth programs compute the same trajectories, byte for byte: for a change
# that must not alter any trajectory (a restructuring), run it with the program built before
# the change and the one built after.
#
#   scripts/tests/same_trajectories.sh OLD_FROTH NEW_FROTH [WORKDIR]
#
# Runs, with each program: one run per integrator and model level (300 random bubbles of
# area 100, D = 1, rc = 0.3: about 40 T1s and 90 T2s in 8000 steps, full validation every 100
# steps, one thread; and euler again with two threads), and the README's demo ensemble (6
# samples, 300 -> 30 bubbles). Compares final.h5, events.csv, structure.csv and timeseries.csv without
# its wall-clock column. Exit 0 when every file is the same, 1 otherwise (the differing files
# are listed).
set -euo pipefail
old=$(realpath "$1")
new=$(realpath "$2")
work=${3:-$(mktemp -d)}
cd "$(dirname "$0")/../.."
mkdir -p "$work"

cases=(euler:dynamic euler:straight euler:equilibrated heun:dynamic heun:straight
  adaptive:dynamic adaptive:straight multirate:dynamic multirate:straight multirate:equilibrated)

run_all() {
  local bin=$1 out=$2
  rm -rf "$out"
  mkdir -p "$out"
  for c in "${cases[@]}" euler:dynamic:2; do
    IFS=: read -r method level threads <<<"$c"
    threads=${threads:-1}
    dt=0.01
    [[ $method == multirate ]] && dt=0.1
    "$bin" run data/scenes/demo.ini -o "$out/$method-$level-$threads" \
      --set froth.bubbles=300 --set froth.mean-area=100 --set froth.lloyd=0 --set froth.seed=5 \
      --set model.D=1 --set model.rc=0.3 --set model.curvature="$level" \
      --set integrator.method="$method" --set integrator.dt="$dt" \
      --set integrator.threads="$threads" --set stop.t_tilde=0 --set stop.steps=8000 --set output.validate_steps=100 \
      --set stop.bubbles=0 --set output.snapshot_t_tilde= --set output.checkpoint_seconds=0 \
      >"$out/$method-$level-$threads.log" 2>&1 || true
  done
  "$bin" ensemble data/scenes/demo_ensemble.ini --samples 6 --jobs 2 -o "$out/demo" \
    >"$out/demo.log" 2>&1
}

run_all "$old" "$work/old"
run_all "$new" "$work/new"

status=0
compared=0
while IFS= read -r f; do
  rel=${f#"$work/old/"}
  g="$work/new/$rel"
  case "$f" in
  *timeseries.csv)
    # every column but wall_s
    cols=$(head -1 "$f" | tr ',' '\n' | grep -nvx wall_s | cut -d: -f1 | paste -sd,)
    if ! cmp -s <(cut -d, -f"$cols" "$f") <(cut -d, -f"$cols" "$g"); then
      echo "differs: $rel"
      status=1
    fi
    ;;
  *)
    if ! cmp -s "$f" "$g"; then
      echo "differs: $rel"
      status=1
    fi
    ;;
  esac
  compared=$((compared + 1))
done < <(find "$work/old" -name final.h5 -o -name events.csv -o -name structure.csv -o -name timeseries.csv | sort)
echo "compared $compared files in $work: $([[ $status == 0 ]] && echo all the same || echo some differ)"
exit $status
