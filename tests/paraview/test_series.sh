#!/usr/bin/env bash
# CTest's ParaView.series: a coarsening run's snapshots exported as a ParaView time series
# (froth export RUNDIR --format pvd) and loaded in Debian's ParaView, offscreen under Xvfb
# (check_series.py says what is checked). Usage: test_series.sh FROTH SCRATCH
set -euo pipefail
froth=$1 dir=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$dir" && mkdir -p "$dir"
cat > "$dir/s.ini" <<'INI'
[froth]
bubbles = 300
mean-area = 10
seed = 3
[integrator]
threads = 1
method = multirate
dt = 0.2
[stop]
t_tilde = 40
bubbles = 0
[output]
snapshot_t_tilde = 5, 10, 20
INI
"$froth" run "$dir/s.ini" -o "$dir/run" > /dev/null
"$froth" export "$dir/run" --format pvd -o "$dir/pv"
# Exported again without --force: refused, nothing changed.
if "$froth" export "$dir/run" --format pvd -o "$dir/pv" 2> "$dir/err"; then
  echo "an existing series was overwritten without --force" >&2; exit 1
fi
grep -q -- "--force" "$dir/err"
xvfb-run -a pvpython --force-offscreen-rendering "$here/check_series.py" "$dir/pv/run.pvd" "$dir/shot.png" 0 5 10 20 40
