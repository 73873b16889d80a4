#!/usr/bin/env bash
# Keeps the ends of a `froth bench ensemble` in git, so that a bench of many CPU hours outlives
# the machine it runs on.
#
#   scripts/studies/bench_keep.sh save BENCH DATA      copy the finished samples' ends into DATA
#   scripts/studies/bench_keep.sh restore DATA BENCH   put them back into a bench directory
#
# What is kept is what the bench's table reads (app/cmd_bench.cpp: read_summary, read_end,
# read_window): each finished sample's summary.json and scene.ini, and its timeseries.csv and
# structure.csv compressed (timeseries.csv.gz, structure.csv.gz: what --window reads), with
# each case's scene.ini and ensemble.json and the bench's marker: of the order of 100 kB a
# sample of a full run. After `restore`, the same `froth bench ensemble` command counts the
# restored samples as finished and runs only the others; their other files (snapshots,
# events) are not kept. A sample that has not finished is not saved. (Samples saved before
# the tables were kept whole hold the last row of structure.csv only; `restore` puts that
# back, which is enough for the table without --window.)
set -euo pipefail

usage() {
  sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
}
(($# == 3)) || usage
what=$1 from=${2%/} to=${3%/}
[[ $what == save || $what == restore ]] || usage
[[ -d $from ]] || { echo "bench_keep: $from is not a directory" >&2; exit 2; }
[[ -f $from/bench_ensemble.txt ]] ||
  { echo "bench_keep: $from holds no bench (no bench_ensemble.txt)" >&2; exit 2; }
if [[ -e $to && $(realpath "$to") == $(realpath "$from") ]]; then
  echo "bench_keep: $from and $to are the same directory" >&2
  exit 2
fi
if [[ -e $to && ! -f $to/bench_ensemble.txt ]] && [[ -n $(ls -A "$to" 2>/dev/null) ]]; then
  echo "bench_keep: $to exists and holds no bench; use another directory" >&2
  exit 2
fi

mkdir -p "$to"
cp "$from/bench_ensemble.txt" "$to/"
kept=0
for case_dir in "$from"/*/; do
  case_dir=${case_dir%/}
  [[ -f $case_dir/ensemble.json ]] || continue
  name=$(basename "$case_dir")
  if [[ $what == restore && -f $to/$name/ensemble.json ]] && ! cmp -s "$case_dir/scene.ini" "$to/$name/scene.ini"; then
    echo "bench_keep: $to/$name holds an ensemble of another scene; not restored" >&2
    exit 1
  fi
  mkdir -p "$to/$name"
  cp "$case_dir/scene.ini" "$case_dir/ensemble.json" "$to/$name/"
  for s in "$case_dir"/*/; do
    s=${s%/}
    [[ -f $s/summary.json ]] && grep -q '"status": "finished"' "$s/summary.json" || continue
    d="$to/$name/$(basename "$s")"
    # On restore a sample that is there (finished or running) is left as it is.
    [[ $what == restore && -e $d ]] && continue
    mkdir -p "$d"
    cp "$s/summary.json" "$s/scene.ini" "$d/"
    for table in timeseries.csv structure.csv; do
      if [[ $what == save && -f $s/$table ]]; then
        gzip -9n <"$s/$table" >"$d/$table.gz"
        rm -f "$d/$table"  # the last row an earlier save kept
      elif [[ $what == restore && -f $s/$table.gz ]]; then
        gzip -dc "$s/$table.gz" >"$d/$table"
      elif [[ -f $s/$table ]]; then  # a sample saved with the last row of its structure.csv
        cp "$s/$table" "$d/$table"
      fi
    done
    kept=$((kept + 1))
  done
done
echo "bench_keep: $what: $kept finished samples from $from to $to" >&2
