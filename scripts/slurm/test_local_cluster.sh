#!/bin/bash
# End-to-end test of scripts/slurm on a real one-node SLURM cluster on localhost: installs
# Debian's slurm-wlm and munge (apt-get, needs root), starts munged, slurmctld and slurmd with a
# generated slurm.conf in a temporary folder, submits a small sharded sweep (2 settings x 1
# scene in 2 shards) through scripts/slurm/submit.sh, waits for the array and the dependent
# merge, checks the merged result equals a single-process `modelseg sweep`
# (scripts/same_outputs.py), and stops the daemons it started.
#
#   scripts/slurm/test_local_cluster.sh [BUILD_DIR]      (default: build)
# Exit 0 on success. Takes a few minutes (most of it the scene runs: 2 in shards, 2 in the single process).
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
build=$(realpath "${1:-$repo/build}")
bin="$build/modelseg"
[ -x "$bin" ] || { echo "test_local_cluster: $bin not built" >&2; exit 2; }
[ "$(id -u)" = 0 ] || { echo "test_local_cluster: needs root (apt-get, daemons)" >&2; exit 2; }
t0=$(date +%s)

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
fi

tmp=$(mktemp -d /tmp/modelseg-slurm.XXXXXX)
chmod 755 "$tmp"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  sleep 1
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
}
trap cleanup EXIT

# munge: a key of our own and a daemon on our own socket.
mkdir -p "$tmp/munge"
chown munge: "$tmp/munge" 2>/dev/null || true
chmod 700 "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chown munge: "$tmp/munge/munge.key" 2>/dev/null || true
chmod 400 "$tmp/munge/munge.key"
socket="$tmp/munge/munge.socket"
runuser -u munge -- /usr/sbin/munged --key-file="$tmp/munge/munge.key" --socket="$socket" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munge/munged.log" --seed-file="$tmp/munge/seed" --force
sleep 1
pids+=("$(cat "$tmp/munge/munged.pid")")

host=$(hostname -s)
cpus=$(nproc)
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/log"
cat > "$tmp/slurm.conf" <<CONF
ClusterName=modelseg-local
SlurmctldHost=$host
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MinJobAge=600
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 1 30); do
  [ -f "$tmp/slurmctld.pid" ] && [ -f "$tmp/slurmd.pid" ] && break
  sleep 1
done
pids+=("$(cat "$tmp/slurmctld.pid")" "$(cat "$tmp/slurmd.pid")")
for _ in $(seq 1 60); do
  state=$(sinfo -h -N -o %t 2>/dev/null | head -1 || true)
  [ "$state" = "idle" ] && break
  sleep 1
done
[ "$state" = "idle" ] || { echo "test_local_cluster: node not idle ($state)"; cat "$tmp/log/"*.log; exit 1; }
echo "test_local_cluster: cluster up ($host, $cpus CPUs) after $(( $(date +%s) - t0 )) s"

# The small sweep: one scene, 2 labelling settings (2 items, one per shard), no figures.
cat > "$tmp/base.json" <<JSON
{"methods": ["point-based", "segment-based"], "scenes": ["simple_01"], "figures": false}
JSON
cat > "$tmp/grid.json" <<JSON
{"product": {"point_based.labeling.k": [4, 8]}}
JSON
export MODELSEG_CACHE_DIR=${MODELSEG_CACHE_DIR:-$repo/.cache/modelseg}
"$repo/scripts/slurm/submit.sh" --shards 2 --out "$tmp/run" --bin "$bin" -- \
  sweep --config "$tmp/base.json" --grid "$tmp/grid.json"
read -r array_id merge_id < "$tmp/run/jobs"
for _ in $(seq 1 1200); do
  state=$(scontrol -o show job "$merge_id" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 || true)
  case "$state" in COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY) break ;; esac
  sleep 1
done
echo "test_local_cluster: merge job $merge_id $state after $(( $(date +%s) - t0 )) s"
if [ "$state" != COMPLETED ]; then
  scontrol show job "$array_id" || true
  tail -n 20 "$tmp/run/logs/"* || true
  exit 1
fi
[ -f "$tmp/run/shard-1/shard.json" ] && [ -f "$tmp/run/shard-2/shard.json" ]

# The same sweep in one process, compared.
"$bin" sweep --config "$tmp/base.json" --grid "$tmp/grid.json" --out "$tmp/single" > /dev/null 2>&1
python3 "$repo/scripts/same_outputs.py" "$tmp/single" "$tmp/run/merged"
echo "test_local_cluster: OK in $(( $(date +%s) - t0 )) s"
rm -rf "$tmp"
