#!/usr/bin/env bash
# CTest's ParaView.series: a coarsening run's snapshots exported as a ParaView time series
# (froth export RUNDIR --format pvd) and loaded in Debian's ParaView, offscreen in an Xvfb
# (check_series.py says what is checked). Usage: test_series.sh FROTH SCRATCH
# Needs pvpython (python3-paraview) and Xvfb (xvfb).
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
# Never into a folder that holds anything else: the run's own directory is refused, with
# --force too, and nothing in it goes.
before=$(ls -R "$dir/run" | md5sum)
if "$froth" export "$dir/run" --format pvd -o "$dir/run" --force 2> "$dir/err"; then
  echo "a series was written over the run directory" >&2; exit 1
fi
grep -q "not part of a series" "$dir/err"
[[ $(ls -R "$dir/run" | md5sum) == "$before" ]] || { echo "the run directory changed" >&2; exit 1; }
# ParaView's X build renders into an X server even offscreen: an Xvfb of our own, 24-bit (GLX
# needs it), on a display no other server holds, ready (its socket there) before pvpython
# connects, and with -noreset: ParaView opens a connection to probe OpenGL, closes it and
# opens another, and an Xvfb that reset in between refused that one now and then ("bad X
# server connection", a run in ten). Stopped at the end.
display=
for n in $(seq $((200 + $$ % 300)) 999); do
  [[ -e /tmp/.X$n-lock || -e /tmp/.X11-unix/X$n ]] && continue
  display=$n
  break
done
[[ -n $display ]] || { echo "no free X display number" >&2; exit 1; }
Xvfb ":$display" -screen 0 1024x768x24 +extension GLX -nolisten tcp -noreset > "$dir/xvfb.log" 2>&1 &
xvfb=$!
trap 'kill $xvfb 2>/dev/null; wait $xvfb 2>/dev/null || true' EXIT
for _ in $(seq 100); do
  [[ -S /tmp/.X11-unix/X$display ]] && break
  kill -0 $xvfb 2>/dev/null || { cat "$dir/xvfb.log" >&2; exit 1; }
  sleep 0.1
done
[[ -S /tmp/.X11-unix/X$display ]] || { echo "Xvfb :$display did not start" >&2; cat "$dir/xvfb.log" >&2; exit 1; }
DISPLAY=":$display" pvpython --force-offscreen-rendering "$here/check_series.py" "$dir/pv/run.pvd" "$dir/shot.png" 0 5 10 20 40
