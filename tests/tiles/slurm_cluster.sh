#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# A single-node Slurm cluster for one test, from Debian's slurmctld and slurmd: a
# configuration of its own in WORKDIR (its own ports, state and spool folders, no munge:
# auth/none on one machine), the two daemons started in the foreground here and stopped on
# exit. Runs COMMAND... with SLURM_CONF pointing at it.
# Usage: slurm_cluster.sh WORKDIR COMMAND...
set -euo pipefail
work=$1
shift
for tool in slurmctld slurmd sbatch squeue sinfo; do
  command -v $tool > /dev/null || { echo "slurm_cluster: $tool is missing (scripts/install-deps.sh installs slurm-wlm)"; exit 1; }
done
rm -rf "$work"
mkdir -p "$work/state" "$work/spool"
host=$(hostname -s)
cpus=$(nproc)
# The node offers half the machine's free memory, so the --mem of a task is really checked
# against what Slurm may hand out.
memory=$(awk '/MemAvailable/ {print int($2 / 1024 / 2)}' /proc/meminfo)
port=$((20000 + RANDOM % 20000))
cat > "$work/slurm.conf" <<CONF
ClusterName=ballmesh-test
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=$(id -un)
SlurmdUser=root
AuthType=auth/none
CredType=cred/none
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
ReturnToService=2
MpiDefault=none
NodeName=$host CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$work/slurm.conf
slurmctld -D -i -f "$SLURM_CONF" > "$work/slurmctld.out" 2>&1 &
ctld=$!
slurmd -D -f "$SLURM_CONF" > "$work/slurmd.out" 2>&1 &
d=$!
trap 'kill $ctld $d 2> /dev/null; wait $ctld $d 2> /dev/null || true' EXIT
# Up when the node is idle.
for _ in $(seq 1 100); do
  state=$(sinfo -h -n "$host" -o %t 2> /dev/null || true)
  [ "$state" = "idle" ] && break
  sleep 0.2
done
if [ "$state" != "idle" ]; then
  echo "slurm_cluster: the node did not come up (state '$state')"
  tail -5 "$work/slurmctld.log" "$work/slurmd.log" 2> /dev/null
  exit 1
fi
echo "slurm_cluster: node $host up, $cpus CPUs, $memory MiB"
"$@"
