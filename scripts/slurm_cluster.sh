#!/bin/bash
# slurm_cluster.sh start|stop DIR: a one-node Slurm cluster on this machine, all of its
# state in DIR (munge's key and socket, slurm.conf, spool, logs), for the sweep's tests.
# `start` prints the SLURM_CONF to export and returns once the node is idle; as root only.
set -euo pipefail
cmd=${1:-}
dir=${2:-}
[ -n "$cmd" ] && [ -n "$dir" ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }

stop() {
  local f
  for f in "$dir"/slurmd.pid "$dir"/slurmctld.pid "$dir"/munged.pid; do
    [ -s "$f" ] && kill "$(cat "$f")" 2>/dev/null || true
  done
  # the daemons remove their pid files as they end
  for _ in $(seq 50); do
    ls "$dir"/*.pid >/dev/null 2>&1 || return 0
    local alive=0
    for f in "$dir"/*.pid; do [ -s "$f" ] && kill -0 "$(cat "$f")" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && return 0
    sleep 0.1
  done
}

if [ "$cmd" = stop ]; then stop; exit 0; fi
[ "$cmd" = start ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || { echo "slurm_cluster: needs root (the daemons run as root)" >&2; exit 3; }
for b in munged mungekey slurmctld slurmd sbatch sinfo; do
  command -v "$b" >/dev/null || { echo "slurm_cluster: $b is not installed" >&2; exit 3; }
done

mkdir -p "$dir"/spool/ctld "$dir"/spool/d "$dir"/munge
chmod 700 "$dir"/munge
host=$(hostname -s)
mungekey --create --force --keyfile="$dir/munge/munge.key" >/dev/null
munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/socket" \
  --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge/seed"
cat >"$dir/slurm.conf" <<CONF
ClusterName=sticky
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/socket
CredType=cred/munge
StateSaveLocation=$dir/spool/ctld
SlurmdSpoolDir=$dir/spool/d
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SlurmctldPort=${STICKY_SLURMCTLD_PORT:-16817}
SlurmdPort=${STICKY_SLURMD_PORT:-16818}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
SchedulerType=sched/backfill
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=sticky Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"
slurmctld -f "$SLURM_CONF" 2>>"$dir/slurmctld.log"
slurmd -f "$SLURM_CONF" 2>>"$dir/slurmd.log"
for _ in $(seq 150); do
  if sinfo -h -o %t 2>/dev/null | grep -q idle; then echo "$SLURM_CONF"; exit 0; fi
  sleep 0.1
done
echo "slurm_cluster: the node did not come up in 15 s (logs in $dir)" >&2
stop
exit 3
