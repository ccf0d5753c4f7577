#!/usr/bin/env bash
# A single-node Slurm cluster on localhost for the dataset tests (spec/dataset.md, DS-30):
#   slurm_single_node.sh start STATE_DIR   configures and starts munged, slurmctld and slurmd,
#                                          waits until the node is idle (bounded), prints the
#                                          environment to use (SLURM_CONF=…)
#   slurm_single_node.sh stop STATE_DIR    stops every daemon it started (by its pid file)
# Everything lives under STATE_DIR (configuration, key, sockets, spool, logs), so that nothing
# of the machine's own configuration is touched. Needs root, munge and slurm-wlm (Debian 12).
set -euo pipefail
action=${1:?usage: slurm_single_node.sh start|stop STATE_DIR}
state=${2:?usage: slurm_single_node.sh start|stop STATE_DIR}
ctld_port=${SM_SLURMCTLD_PORT:-16817}
slurmd_port=${SM_SLURMD_PORT:-16818}

stop_daemon() {  # pid file: the daemon it names is stopped, then killed if it lingers
  local file=$1
  [ -f "$file" ] || return 0
  local pid
  pid=$(cat "$file" 2>/dev/null || true)
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  fi
  rm -f "$file"
}

if [ "$action" = stop ]; then
  stop_daemon "$state/slurmd.pid"
  stop_daemon "$state/slurmctld.pid"
  stop_daemon "$state/munged.pid"
  exit 0
fi
[ "$action" = start ] || { echo "unknown action $action" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || { echo "needs root" >&2; exit 3; }
for tool in munged slurmctld slurmd sbatch squeue sinfo; do
  command -v "$tool" >/dev/null || { echo "missing $tool (apt-get install munge slurm-wlm)" >&2; exit 3; }
done

state=$(realpath -m "$state")
mkdir -p "$state"/{munge,spool,ctld,log}
chmod 700 "$state/munge"
# munged: a private key and socket; as root it needs --force (it prefers its own user).
dd if=/dev/urandom of="$state/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$state/munge/munge.key"
munged --force --key-file="$state/munge/munge.key" --socket="$state/munge/munge.socket" \
       --pid-file="$state/munged.pid" --log-file="$state/log/munged.log" --seed-file="$state/munge/munge.seed"

# Which cgroup interface the machine mounts: a unified hierarchy (v2) has cgroup.controllers at
# its root; otherwise the legacy per-controller mounts (v1).
if [ -f /sys/fs/cgroup/cgroup.controllers ]; then cgroup_plugin=cgroup/v2; else cgroup_plugin=cgroup/v1; fi
node=$(hostname -s)
cpus=$(nproc)
memory=$(awk '/MemTotal/ {print int($2 / 1024 * 0.8)}' /proc/meminfo)
cat > "$state/slurm.conf" <<CONF
ClusterName=scenemark-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$state/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool/slurmd-%n
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
KillWait=5
MaxArraySize=100000
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=debug Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
echo "CgroupPlugin=$cgroup_plugin" > "$state/cgroup.conf"
export SLURM_CONF="$state/slurm.conf"
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF" -N "$node"
# Bounded wait for the node to report idle.
for _ in $(seq 1 100); do
  if sinfo -h -N -o '%T' 2>/dev/null | grep -q '^idle'; then
    echo "SLURM_CONF=$SLURM_CONF"
    exit 0
  fi
  sleep 0.2
done
echo "the node did not become idle in 20 s:" >&2
sinfo -N -l >&2 || true
tail -n 20 "$state/log/slurmctld.log" "$state/log/slurmd.log" >&2 || true
exit 4
