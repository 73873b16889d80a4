#!/usr/bin/env bash
# Measures what froth costs on this machine and writes the figures into docs/performance.md:
# every table between <!-- measured: NAME --> and <!-- /measured --> is replaced by the
# new measurement, with its command, the commit measured and the date; the prose around
# them stays. The machine block is always rewritten.
#
#   scripts/performance_report.sh [--full] [-o FILE]
#
# Without --full (about 40 minutes on 2 cores; most of it preparing froths of 1e6 bubbles): the step at 1e3-1e6 bubbles on one and two
# threads, thread scaling, the contact screen's and the shear's overhead, topological
# processes, generate + validate to 1e6, and one whole run (N0 = 1000 to 50 bubbles).
# With --full (about 2 hours and 7 GB more): a froth of 1e7 bubbles generated and validated,
# a run of 1e6 bubbles to t~ = 30 and the exports of its final froth, a run of N0 = 1e4 to
# 50 bubbles, and the run's froth against a generated one.
#
# Measure on a quiet machine: other processes share the cores and the memory bandwidth. The
# raw results stay in runs/performance/ (JSON of Google Benchmark, /usr/bin/time lines).
set -euo pipefail
cd "$(dirname "$0")/.."
full=0
out=docs/performance.md
while [ $# -gt 0 ]; do
  case "$1" in
    --full) full=1 ;;
    -o) out=${2:?"-o needs a file"}; shift ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) echo "performance_report.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
test -f "$out" || { echo "performance_report.sh: no $out to fill" >&2; exit 2; }
py=/usr/bin/python3
test -x $py || { echo "performance_report.sh: needs Debian's /usr/bin/python3" >&2; exit 2; }
test -x /usr/bin/time || { echo "performance_report.sh: needs /usr/bin/time (apt-get install time)" >&2; exit 2; }

cmake --preset release > /dev/null
cmake --build --preset release -j "$(nproc)" > /dev/null
bin=build/release/tests
froth=build/release/app/froth
R=runs/performance
rm -rf "$R"
mkdir -p "$R"
commit=$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- . ':!docs' || echo "-dirty")
echo "$commit" > "$R/commit"
date -u +%Y-%m-%d > "$R/date"
{
  lscpu | sed -n 's/^Model name: *//p' | head -1 | grep . || echo "an unnamed CPU"
  nproc
  free -g | awk '/Mem:/ {print $2}'
} > "$R/machine"

bench() {  # NAME PROGRAM FILTER: Google Benchmark's JSON into $R/NAME.json
  echo "measuring $1 ..." >&2
  "$bin/$2" --benchmark_filter="$3" --benchmark_format=json --benchmark_out="$R/$1.json" \
    --benchmark_out_format=json > /dev/null
}
timed() {  # NAME COMMAND...: wall s, user s, system s, peak kB into $R/NAME.time
  echo "measuring $1 ..." >&2
  local name=$1
  shift
  /usr/bin/time -f "%e %U %S %M" -o "$R/$name.time" "$@" > "$R/$name.log" 2>&1
}

bench step_sizes froth_bench_step 'BM_SizeScaling'
bench thread_scaling froth_bench_step 'BM_ThreadScaling'
bench contact_overhead froth_bench_step 'BM_ContactOverhead'
bench shear_overhead froth_bench_step 'BM_ShearOverhead'
bench processes froth_bench_process 'indexed:1'
bench generate_validate froth_bench 'GenerateAndValidate'
timed long_1000 "$froth" run data/scenes/long.ini --set froth.seed=1 --set integrator.threads=1 -o "$R/long_1000"

if [ $full = 1 ]; then
  timed generate_1e7 "$froth" generate --bubbles 10000000 --seed 7 -o "$R/g1e7.h5"
  timed validate_1e7 "$froth" validate "$R/g1e7.h5"
  rm -f "$R/g1e7.h5"
  timed run_1e6 "$froth" run data/scenes/reference.ini --set froth.bubbles=1000000 --set stop.bubbles=0 \
    --set stop.t_tilde=30 -o "$R/run_1e6"
  final=$R/run_1e6/final.h5
  timed validate_1e6 "$froth" validate "$final"
  for f in svg vtp fe; do
    timed "export_$f" "$froth" export "$final" --format $f -o "$R/final.$f"
    stat -c %s "$R/final.$f" > "$R/export_$f.size"
    rm -f "$R/final.$f"
  done
  timed export_arr "$froth" export "$final" --format arr --tolerance 0.3 -o "$R/final.arr"
  stat -c %s "$R/final.arr" > "$R/export_arr.size"
  rm -f "$R/final.arr"
  FROTH_BENCH_SNAPSHOT=$final bench snapshot froth_bench_step 'BM_SnapshotAgainstGenerated/threads:0'
  timed long_1e4 "$froth" run data/scenes/long.ini --set froth.bubbles=10000 --set integrator.threads=1 \
    -o "$R/long_1e4"
fi

$py scripts/performance/fill.py "$R" "$out"
echo "performance_report.sh: $out filled from $R (commit $commit)"
