#!/usr/bin/env bash
# Robustness campaign of the reference setting (MODEL.md §6, data/scenes/long.ini), one line per
# seed, resumable: run it again and it goes on with the seeds that have no line yet (a long run
# that was stopped resumes from its checkpoint).
#
#   scripts/studies/campaign.sh early [FIRST LAST]   N0 = 1e3 to t~ = 100, full validation every 100 steps
#                                            (seeds 1..1000 by default)
#   scripts/studies/campaign.sh full  [FIRST LAST]   N0 = 1e3 to 50 bubbles (seeds 1..50)
#   scripts/studies/campaign.sh big   [FIRST LAST]   N0 = 1e4 to 50 bubbles (seeds 1..3)
#   scripts/studies/campaign.sh shear_0.001 [FIRST LAST]   sheared (MODEL.md §8): N0 = 1e3, simple shear at
#   scripts/studies/campaign.sh shear_0.01  [FIRST LAST]   Ca = rate sqrt(A0) / (gamma sigma) = 0.001, 0.01,
#   scripts/studies/campaign.sh shear_0.1   [FIRST LAST]   0.1, to strain 5 or t~ = 1000, whichever comes
#                                            first, full validation every 100 steps (seeds 5001..5200)
#   scripts/studies/campaign.sh blocked [FIRST LAST] model.t1 = microscopic (MODEL.md §9): N0 = 1e3 to 50
#                                            bubbles, multirate at dt = 0.2, full validation every
#                                            1000 steps (seeds 7001..7100); each run is then
#                                            analysed (froth analyze: its side bookkeeping, and no
#                                            macroscopic T1 in its log), failures in OUT/blocked.analyze
#   scripts/studies/campaign.sh fast_early [FIRST LAST]  as early, with multirate at a slow step of 1 growing
#                                            as sqrt(<A> / 1000) and triggers waiting in their
#                                            clusters (docs/methods.md; seeds 10001..11000)
#   scripts/studies/campaign.sh fast_full [FIRST LAST]   as full, with the same (seeds 11001..11050)
#   scripts/studies/campaign.sh report [PART ...]    the table of each part: how the runs ended, events
#
# Environment: OUT (default runs/campaign: the run directories), RESULTS (default
# data/campaigns: the tables, kept in git so that a campaign longer than one machine's life
# goes on from what is recorded), JOBS (runs at a time, default 2), FROTH (the binary; a copy
# is used so that a rebuild does not touch running jobs), KEEP=1 keeps the snapshots of early
# runs that passed (by default only their logs are kept).
# Each part writes RESULTS/PART.txt; a line "# binary: ..." (the `froth --version` of the copy
# that ran them) heads the lines of each binary, then one line per seed with the columns
#   seed status steps t_tilde bubbles t1 t1_contact flatten t1_reverted t2 repairs cpu_s reason
# where status is the run's own (finished, failed, ...) and repairs counts the events whose
# `repair` names a repair rule of the topological processes (other_split, short_film,
# triangle_first, triangle_pair, at_vertex; not the wall flattening of a contact T1, counted
# by the report apart).
set -euo pipefail
cd "$(dirname "$0")/../.."
part=${1:?usage: scripts/studies/campaign.sh early|full|big|report [FIRST LAST]}
OUT=${OUT:-runs/campaign}
RESULTS=${RESULTS:-data/campaigns}
JOBS=${JOBS:-2}
PY=/usr/bin/python3
mkdir -p "$OUT" "$RESULTS"

if [[ $part == report ]]; then
  shift
  parts=("$@")
  ((${#parts[@]})) || parts=(early full big fast_early fast_full shear_0.001 shear_0.01 shear_0.1)
  for p in "${parts[@]}"; do
    [[ -f $RESULTS/$p.txt ]] || continue
    "$PY" scripts/studies/campaign_report.py "$RESULTS/$p.txt" "$OUT/$p"
  done
  exit 0
fi

case $part in
  early) first=1 last=1000 sets=(--set froth.bubbles=1000 --set stop.t_tilde=100 --set output.validate_steps=100) ;;
  full) first=1 last=50 sets=(--set froth.bubbles=1000) ;;
  big) first=1 last=3 sets=(--set froth.bubbles=10000) ;;
  shear_0.001 | shear_0.01 | shear_0.1)
    # rate = Ca gamma sigma / sqrt(A0), A0 = 1000
    rate=$("$PY" -c "import math; print(float('${part#shear_}') / math.sqrt(1000.0))")
    first=5001 last=5200
    sets=(--set froth.bubbles=1000 --set shear.rate="$rate" --set stop.strain=5 --set stop.t_tilde=1000
      --set stop.bubbles=16 --set output.validate_steps=100) ;;
  blocked)
    first=7001 last=7100
    sets=(--set froth.bubbles=1000 --set model.t1=microscopic --set integrator.method=multirate
      --set integrator.dt=0.2 --set output.validate_steps=1000) ;;
  fast_early | fast_full)
    fast=(--set integrator.method=multirate --set integrator.dt=1 --set integrator.dt_area=1000
      --set integrator.trigger_wait=1)
    if [[ $part == fast_early ]]; then
      first=10001 last=11000
      sets=(--set froth.bubbles=1000 --set stop.t_tilde=100 --set output.validate_steps=100 "${fast[@]}")
    else
      first=11001 last=11050
      sets=(--set froth.bubbles=1000 "${fast[@]}")
    fi ;;
  *) echo "campaign: unknown part '$part'" >&2; exit 2 ;;
esac
first=${2:-$first}
last=${3:-$last}

FROTH=${FROTH:-build/release/app/froth}
bin="$OUT/.froth-$part"
if [[ ! -x $bin ]] || ! cmp -s "$FROTH" "$bin"; then
  if pgrep -f "$bin" >/dev/null; then
    echo "campaign: runs of '$part' are going on with an older binary; wait for them or stop them" >&2
    exit 2
  fi
  cp "$FROTH" "$bin"
fi
results="$RESULTS/$part.txt"
touch "$results"
version="# binary: $("$bin" --version)"
[[ $(grep '^# binary: ' "$results" | tail -1) == "$version" ]] || echo "$version" >>"$results"

one() {  # one seed: run (or resume), then append its line
  local seed=$1 dir="$OUT/$part/s$1"
  mkdir -p "$(dirname "$dir")"
  # A run stopped by a signal or killed resumes from its checkpoint; CPU time of every
  # stretch is appended to DIR.cpu.
  if [[ -f $dir/checkpoint.h5 ]] && ! grep -q '"status": "finished"\|"status": "failed"' "$dir/summary.json" 2>/dev/null; then
    /usr/bin/time -a -f "%U %S" -o "$dir.cpu" "$bin" run --resume "$dir" >>"$dir.log" 2>&1 || true
  else
    rm -f "$dir.cpu"
    /usr/bin/time -a -f "%U %S" -o "$dir.cpu" "$bin" run data/scenes/long.ini -o "$dir" --force \
      --set froth.seed="$seed" "${sets[@]}" >"$dir.log" 2>&1 || true
  fi
  # A run that was interrupted (the campaign stopped by a signal) gets no line: it resumes next time.
  grep -q '"status": "interrupted"' "$dir/summary.json" 2>/dev/null && return 0
  "$PY" scripts/studies/campaign_report.py --line "$seed" "$dir" >>"$results"
  if [[ $part == blocked ]] && grep -q '"status": "finished"' "$dir/summary.json" 2>/dev/null; then
    "$bin" analyze "$dir" --no-figures --force -o "$dir/analysis" >"$dir.analyze" 2>&1 ||
      echo "$seed $(tail -1 "$dir.analyze")" >>"$OUT/$part.analyze"
  fi
  if [[ ($part == early || $part == fast_early || $part == shear_*) && ${KEEP:-0} != 1 ]] && grep -q '"status": "finished"' "$dir/summary.json" 2>/dev/null; then
    rm -f "$dir"/*.h5 "$dir"/snapshots/*.h5
  fi
}
export -f one
export OUT part bin results PY KEEP
export SETS="${sets[*]}"

todo=()
for ((s = first; s <= last; ++s)); do
  grep -q "^$s " "$results" || todo+=("$s")
done
echo "campaign $part: ${#todo[@]} seeds to run, $JOBS at a time, lines in $results" >&2
((${#todo[@]})) || exit 0
printf '%s\n' "${todo[@]}" | xargs -P "$JOBS" -I{} bash -c 'sets=($SETS); one {}'
