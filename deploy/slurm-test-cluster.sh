#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for the Slurm executor's integration tests: configures and
# starts munged, slurmctld and slurmd (Debian's munge and slurm-wlm) with every file, socket and state
# directory under one directory, and stops them again. Nothing under /etc is used or changed: clients
# find the cluster through SLURM_CONF=<dir>/slurm.conf (printed by `env`).
#
#   deploy/slurm-test-cluster.sh start [DIR]   start (idempotent); waits until the node is idle
#   deploy/slurm-test-cluster.sh stop  [DIR]   stop the daemons started from DIR
#   deploy/slurm-test-cluster.sh env   [DIR]   print `export SLURM_CONF=…`
#   deploy/slurm-test-cluster.sh check         exit 0 when the Slurm and munge binaries are installed
# DIR defaults to $MUDCRACK_SLURM_DIR, else /tmp/mudcrack-slurm. The cluster has one partition, `debug`
# (default), on this host with all of its CPUs. Its two ports (controller, slurmd) come from DIR
# (16800 + 2 (cksum(DIR) mod 500)), so that clusters of two checkouts can run side by side.
# Runs as root (slurmd must), or as a user that may start munged and slurmd.
set -euo pipefail

cmd=${1:-}
dir=${2:-${MUDCRACK_SLURM_DIR:-/tmp/mudcrack-slurm}}
binaries=(munged slurmctld slurmd sbatch squeue scancel sinfo scontrol)

find_bin() { PATH="$PATH:/usr/sbin:/sbin" command -v "$1"; }

check() {
  local missing=()
  for b in "${binaries[@]}"; do find_bin "$b" >/dev/null || missing+=("$b"); done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "slurm-test-cluster: missing ${missing[*]} (install slurm-wlm and munge: deploy/install-deps.sh)" >&2
    return 1
  fi
}

running() {  # running <pidfile>
  [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null
}

write_config() {
  local host cpus mem
  host=$(hostname -s)
  local base=$((16800 + 2 * ($(printf %s "$dir" | cksum | cut -d' ' -f1) % 500)))
  cpus=$(nproc)
  mem=$(awk '/MemTotal/ {printf "%d", $2 / 1024 * 0.8}' /proc/meminfo)
  mkdir -p "$dir"/{state,spool,log,munge}
  chmod 700 "$dir/munge"
  cat >"$dir/slurm.conf" <<EOF
# written by deploy/slurm-test-cluster.sh: a one-node test cluster
ClusterName=mudcrack-test
SlurmctldHost=$host
SlurmctldPort=$base
SlurmdPort=$((base + 1))
SlurmUser=$(id -un)
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool/%n
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MinJobAge=600
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  : >"$dir/cgroup.conf"
  if [ ! -s "$dir/munge/munge.key" ]; then
    dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
    chmod 400 "$dir/munge/munge.key"
  fi
}

start() {
  check
  write_config
  export SLURM_CONF="$dir/slurm.conf"
  if ! running "$dir/munge/munged.pid"; then
    "$(find_bin munged)" --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
      --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed"
  fi
  if ! running "$dir/slurmctld.pid"; then "$(find_bin slurmctld)" -f "$SLURM_CONF"; fi
  if ! running "$dir/slurmd.pid"; then "$(find_bin slurmd)" -f "$SLURM_CONF"; fi
  # wait (up to 60 s) for the node to be schedulable
  local state=""
  for _ in $(seq 1 120); do
    state=$(sinfo -h -N -o %T 2>/dev/null | head -1 || true)
    case "$state" in idle|mixed|allocated) break ;; esac
    sleep 0.5
  done
  case "$state" in
    idle|mixed|allocated) echo "slurm-test-cluster: up in $dir (node $(hostname -s) $state); export SLURM_CONF=$SLURM_CONF" ;;
    *)
      echo "slurm-test-cluster: the node did not become idle (state '${state}'); logs in $dir/log" >&2
      tail -n 20 "$dir"/log/*.log >&2 || true
      return 1 ;;
  esac
}

stop_one() {  # stop_one <pidfile> <name>
  if running "$1"; then
    local pid
    pid=$(cat "$1")
    kill "$pid"
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2>/dev/null && kill -9 "$pid"
  fi
  rm -f "$1"
}

stop() {
  stop_one "$dir/slurmd.pid" slurmd
  stop_one "$dir/slurmctld.pid" slurmctld
  stop_one "$dir/munge/munged.pid" munged
  echo "slurm-test-cluster: stopped ($dir)"
}

case "$cmd" in
  start) start ;;
  stop) stop ;;
  env) echo "export SLURM_CONF=$dir/slurm.conf" ;;
  check) check ;;
  *) echo "usage: $0 start|stop|env|check [DIR]" >&2; exit 2 ;;
esac
