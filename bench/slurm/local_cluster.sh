#!/usr/bin/env bash
# A private single-node Slurm cluster on this machine, for trying a study (and for the
# test suite): munged, slurmctld and slurmd from Debian (slurmctld, slurmd, munge,
# slurm-client), run as the calling user, with their key, state, sockets and logs in DIR.
# Touches nothing outside DIR; the system's own Slurm and munge, if any, are left alone.
#
#   bench/slurm/local_cluster.sh start DIR   # prints the line to source: export SLURM_CONF=…
#   bench/slurm/local_cluster.sh stop DIR
#
# The node is this machine (its short host name) with all its CPUs, in partition "rtb".
# Ports: two free TCP ports on 127.0.0.1, chosen at start.
set -euo pipefail
cmd=${1:-} dir=${2:-}
[ -n "$cmd" ] && [ -n "$dir" ] || { echo "usage: local_cluster.sh start|stop DIR" >&2; exit 2; }

stop() {
  local d=$1
  if [ -f "$d/slurm.conf" ]; then
    SLURM_CONF="$d/slurm.conf" scontrol shutdown >/dev/null 2>&1 || true
  fi
  for pid in slurmd slurmctld munge/munged; do
    [ -f "$d/$pid.pid" ] || continue
    local p
    p=$(cat "$d/$pid.pid")
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill "$p" 2>/dev/null || true
    rm -f "$d/$pid.pid"
  done
}

case "$cmd" in
stop)
  stop "$dir"
  exit 0
  ;;
start) ;;
*)
  echo "local_cluster.sh: $cmd: expected start or stop" >&2
  exit 2
  ;;
esac

for p in munged slurmctld slurmd sbatch scontrol; do
  command -v "$p" >/dev/null || [ -x "/usr/sbin/$p" ] ||
    { echo "local_cluster.sh: $p not found (Debian: slurmctld slurmd munge slurm-client; ./test.sh installs them)" >&2; exit 2; }
done
export PATH="$PATH:/usr/sbin"
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
mkdir -p "$dir/munge" "$dir/state" "$dir/spool"
chmod 700 "$dir/munge"
trap 'stop "$dir"' ERR

# munge: a key of this cluster's own.
if [ ! -f "$dir/munge/munge.key" ]; then
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$dir/munge/munge.key"
fi
force=()
[ "$(id -u)" -eq 0 ] && force=(--force) # munged refuses root without it
munged "${force[@]}" --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.sock" \
  --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" \
  --seed-file="$dir/munge/munged.seed"

read -r ctld_port slurmd_port < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
host=$(hostname -s)
user=$(id -un)
cpus=$(nproc)
cat >"$dir/slurm.conf" <<CONF
# Written by bench/slurm/local_cluster.sh: a single-node cluster in $dir.
ClusterName=rtb-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.sock
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=rtb Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"
slurmctld
slurmd
# Up when the node takes jobs.
for _ in $(seq 100); do
  state=$(sinfo -h -n "$host" -o %T 2>/dev/null || true)
  [ "$state" = idle ] && { echo "export SLURM_CONF=$dir/slurm.conf"; exit 0; }
  sleep 0.2
done
echo "local_cluster.sh: the node did not come up (state '${state:-none}'); see $dir/*.log" >&2
stop "$dir"
exit 1
