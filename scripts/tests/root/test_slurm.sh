#!/usr/bin/env bash
# The Slurm path of `froth ensemble`, tested on a real single-node Slurm (Debian's slurm-wlm
# and munge), started here for the test and stopped at its end:
#
#   1. `froth ensemble SCENE --samples 4 --emit slurm` writes a job array, and sbatch runs it;
#   2. while sample 1 runs (and has checkpointed), `scontrol requeue` takes its task off the
#      node and puts it back in the queue, as a preemption does; the requeued task resumes the
#      sample from its checkpoint;
#   3. once the array is done, `froth analyze` of the Slurm ensemble equals that of a local
#      `froth ensemble` of the same scene and seeds, file for file;
#   4. `froth sweep SCENE --vary model.gamma=0.5,1 --samples 2 --emit slurm` writes one array
#      over the 4 samples of its 2 points, sbatch runs it, and the sweep's command without
#      --emit then gives the same sweep.csv as a local sweep.
#
# Needs root (it installs the packages if they are missing and runs the daemons). Takes about
# two minutes. Not part of .ci/run: it starts system daemons. Run before touching the Slurm
# path:  scripts/tests/root/test_slurm.sh [build/release/app/froth]
set -euo pipefail
cd "$(dirname "$0")/../../.."
FROTH=$(realpath "${1:-build/release/app/froth}")
[ -x "$FROTH" ] || { echo "test_slurm: no froth binary at $FROTH (build it: scripts/setup/setup.sh)" >&2; exit 2; }
[ "$(id -u)" = 0 ] || { echo "test_slurm: must run as root (it starts munged, slurmctld, slurmd)" >&2; exit 2; }

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends slurm-wlm munge >/dev/null
fi

W=$(mktemp -d /tmp/froth-slurm.XXXXXX)
export SLURM_CONF=$W/slurm.conf
cleanup() {
  [ -f "$W/slurmd.pid" ] && kill "$(cat "$W/slurmd.pid")" 2>/dev/null || true
  [ -f "$W/slurmctld.pid" ] && kill "$(cat "$W/slurmctld.pid")" 2>/dev/null || true
  [ -n "${MUNGE_STARTED:-}" ] && [ -f "$W/munge/munged.pid" ] && kill "$(cat "$W/munge/munged.pid")" 2>/dev/null || true
}
trap cleanup EXIT
fail() { echo "test_slurm: FAIL: $*" >&2; echo "(work directory kept: $W)" >&2; exit 1; }

# munge: the authentication Slurm's daemons and clients share.
if ! munge -n </dev/null 2>/dev/null | unmunge >/dev/null 2>&1; then
  [ -s /etc/munge/munge.key ] || mungekey --create --keyfile=/etc/munge/munge.key
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge /etc/munge /etc/munge/munge.key
  chmod 0400 /etc/munge/munge.key
  mkdir -p "$W/munge" && chmod 755 "$W" && chown munge:munge "$W/munge"  # its pid file, to stop it by its id
  runuser -u munge -- /usr/sbin/munged --pid-file="$W/munge/munged.pid"
  MUNGE_STARTED=1
  sleep 1
fi

# One node, this machine, with its CPUs; daemons on ports of their own.
HOST=$(hostname)
mkdir -p "$W/state" "$W/spool" "$W/log"
cat > "$SLURM_CONF" <<EOF
ClusterName=froth-test
SlurmctldHost=$HOST
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/spool
SlurmctldPidFile=$W/slurmctld.pid
SlurmdPidFile=$W/slurmd.pid
SlurmctldLogFile=$W/log/slurmctld.log
SlurmdLogFile=$W/log/slurmd.log
SlurmctldPort=6927
SlurmdPort=6928
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
MpiDefault=none
ReturnToService=2
JobRequeue=1
KillWait=30
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$HOST CPUs=$(nproc) RealMemory=2000 State=UNKNOWN
PartitionName=froth Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 60); do sinfo -h -o %T 2>/dev/null | grep -q idle && break; sleep 1; done
sinfo -h -o %T | grep -q idle || fail "the Slurm node did not come up (see $W/log)"
echo "test_slurm: Slurm $(sinfo -V | cut -d' ' -f2) up on $HOST, work directory $W"

# A scene of a few tens of seconds per sample, checkpointing every second.
cat > "$W/scene.ini" <<'EOF'
[froth]
bubbles = 400
seed = 77
[model]
D = 1
[stop]
t_tilde = 0
bubbles = 40
[output]
checkpoint_seconds = 1
checkpoint_steps = 0
EOF

"$FROTH" ensemble "$W/scene.ini" --samples 4 -o "$W/slurm_ens" --emit slurm --time 10:00 --mem 300M \
  > "$W/emit.txt" || fail "froth ensemble --emit slurm failed"
grep -q -- "--array=0-3" "$W/slurm_ens/ensemble.sbatch" || fail "the script does not hold an array of 4"
JOB=$(sbatch --parsable "$W/slurm_ens/ensemble.sbatch")
echo "test_slurm: job array $JOB submitted"

# Requeue task 1 once it runs and has a checkpoint.
S1=$W/slurm_ens/sample_001
for _ in $(seq 300); do
  if [ "$(squeue -h -j "${JOB}_1" -o %T 2>/dev/null)" = RUNNING ] && [ -f "$S1/checkpoint.h5" ]; then break; fi
  sleep 0.2
done
[ -f "$S1/checkpoint.h5" ] || fail "sample 1 never checkpointed while running"
[ "$(cat "$S1/summary.json" 2>/dev/null | grep -c '"finished"')" = 0 ] || fail "sample 1 finished before it could be requeued (make the scene longer)"
scontrol requeue "${JOB}_1"
echo "test_slurm: task ${JOB}_1 requeued while running"

for _ in $(seq 600); do
  [ -z "$(squeue -h -j "$JOB" 2>/dev/null)" ] && break
  sleep 1
done
[ -z "$(squeue -h -j "$JOB")" ] || fail "the array did not finish within 10 minutes"

for k in 000 001 002 003; do
  grep -q '"status": "finished"' "$W/slurm_ens/sample_$k/summary.json" || fail "sample_$k did not finish"
done
grep -q "attempt 2" "$W/slurm_ens/slurm/sample_001.out" || fail "task 1 did not run a second time"
grep -q '"resumed": true' "$S1/summary.json" || fail "sample 1 was not resumed from its checkpoint"
echo "test_slurm: all 4 samples finished; sample 1 ran twice and resumed from its checkpoint"

# The same ensemble on this machine, and the two analyses compared.
"$FROTH" ensemble "$W/scene.ini" --samples 4 --jobs 2 -o "$W/local_ens" > /dev/null || fail "local ensemble failed"
"$FROTH" analyze "$W/slurm_ens" -o "$W/slurm_an" --no-figures > /dev/null || fail "analyze of the Slurm ensemble failed"
"$FROTH" analyze "$W/local_ens" -o "$W/local_an" --no-figures > /dev/null || fail "analyze of the local ensemble failed"
for f in $(cd "$W/local_an" && ls); do
  diff <(sed "s#$W/local_ens#ENS#g" "$W/local_an/$f") <(sed "s#$W/slurm_ens#ENS#g" "$W/slurm_an/$f") > /dev/null \
    || fail "analysis file $f differs between the Slurm and the local ensemble"
done
for k in 000 001 002 003; do
  cmp -s "$W/local_ens/sample_$k/events.csv" "$W/slurm_ens/sample_$k/events.csv" || fail "sample_$k: event logs differ"
done
echo "test_slurm: the analysis of the Slurm ensemble equals the local ensemble's ($(cd "$W/local_an" && ls | tr '\n' ' '))"

# A sweep of two points as one array over its four samples, against the same sweep run here.
"$FROTH" sweep "$W/scene.ini" --vary model.gamma=0.5,1 --samples 2 -o "$W/slurm_sweep" --emit slurm --time 10:00 \
  --mem 300M > "$W/sweep_emit.txt" || fail "froth sweep --emit slurm failed"
grep -q -- "--array=0-3" "$W/slurm_sweep/sweep.sbatch" || fail "the sweep's script does not hold an array of 4"
JOB=$(sbatch --parsable "$W/slurm_sweep/sweep.sbatch")
echo "test_slurm: sweep job array $JOB submitted"
for _ in $(seq 600); do
  [ -z "$(squeue -h -j "$JOB" 2>/dev/null)" ] && break
  sleep 1
done
[ -z "$(squeue -h -j "$JOB")" ] || fail "the sweep's array did not finish within 10 minutes"
"$FROTH" sweep "$W/scene.ini" --vary model.gamma=0.5,1 --samples 2 -o "$W/slurm_sweep" > "$W/sweep_slurm.txt" \
  || fail "the sweep's analysis after the array failed"
"$FROTH" sweep "$W/scene.ini" --vary model.gamma=0.5,1 --samples 2 --jobs 2 -o "$W/local_sweep" > "$W/sweep_local.txt" \
  || fail "the local sweep failed"
cmp -s "$W/slurm_sweep/sweep.csv" "$W/local_sweep/sweep.csv" || fail "sweep.csv differs between the Slurm and the local sweep"
echo "test_slurm: PASS: the Slurm ensemble and sweep equal the local ones"
cleanup  # the daemons, by the ids in their pid files, before the directory that holds them goes
trap - EXIT
rm -rf "$W"
