#!/usr/bin/env bash
# froth installed (cmake --install) into a fresh prefix, away from the source tree, draws the
# figures of froth analyze with the scripts installed beside it (PREFIX/share/froth/scripts):
# a figure made, no "not made".
#   test_install.sh BUILD_DIR
# (The prefix is a fresh folder under /tmp: inside the source tree the program would find the
# source tree's scripts by walking up and prove nothing.)
set -euo pipefail
build=$1
work=$(mktemp -d /tmp/froth_install.XXXXXX)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
froth=$work/prefix/bin/froth
test -x "$froth" || { echo "no $froth after cmake --install"; exit 1; }
test -f "$work/prefix/share/froth/scripts/plots/figures.py" || { echo "figures.py not installed"; exit 1; }
cd "$work"
unset FROTH_SCRIPTS
cat > e.ini <<'INI'
[froth]
bubbles = 60
[integrator]
threads = 1
method = multirate
dt = 0.2
[stop]
t_tilde = 5
bubbles = 0
[output]
checkpoint_seconds = 0
INI
"$froth" ensemble e.ini --samples 2 --jobs 2 -o ens > ensemble.log
"$froth" analyze ens --from 1 --to 5 -o an > analyze.log
cat analyze.log
if grep -q "not made\|failed" analyze.log; then echo "the installed froth did not draw its figures"; exit 1; fi
for f in mean_area bubbles energy_mu2 structure; do
  test -s "an/$f.png" || { echo "an/$f.png missing"; exit 1; }
done
echo "installed froth drew its figures"
