#!/usr/bin/env bash
# A one-node Slurm cluster of its own, for wingbeat's farm test and for trying
# `wingbeat farm --submit` on one machine: munged, slurmctld and slurmd
# started as root without systemd, everything (key, socket, config, state,
# spool, logs, pid files) inside one folder, on ports of its own, so that it
# touches neither /etc/slurm, /etc/munge nor a cluster the machine already
# runs. After ../shared/tools/slurm/start-single-node-slurm.sh, which writes
# /etc/slurm/slurm.conf and uses the system's munge instead.
#
#   tools/slurm/cluster.sh start DIR [CPUS]   # prints: export SLURM_CONF=DIR/slurm.conf
#   tools/slurm/cluster.sh stop DIR           # cancels its jobs, stops its daemons by pid file
#
# Packages: slurmctld slurmd slurm-client munge (tools/install-deps.sh).
set -uo pipefail

usage() { sed -n '11,13p' "$0" >&2; exit 2; }
(($# >= 2)) || usage
action=$1 dir=$(realpath -m "$2") cpus=${3:-2}
conf=$dir/slurm.conf
export SLURM_CONF=$conf
# Ports of its own, derived from the folder so two such clusters can coexist.
port_base=$((20000 + $(printf '%s' "$dir" | cksum | cut -d' ' -f1) % 20000 / 4 * 4))
node=$(hostname -s)

die() { echo "cluster.sh: $*" >&2; exit 1; }

# running PID NAME: a live, non-zombie process of that name.
running() {
  local st
  [[ $1 =~ ^[0-9]+$ ]] && [[ -r /proc/$1/comm ]] && [[ $(cat "/proc/$1/comm" 2>/dev/null) == "$2" ]] || return 1
  st=$(sed 's/^.*) //' "/proc/$1/stat" 2>/dev/null | cut -d' ' -f1)
  [[ -n $st && $st != Z && $st != X ]]
}

# wait_for SECONDS CMD...: polls CMD every 0.2 s.
wait_for() {
  local deadline=$(($(date +%s) + $1))
  shift
  until "$@" >/dev/null 2>&1; do
    (($(date +%s) < deadline)) || return 1
    sleep 0.2
  done
}

stop_pidfile() {  # stop_pidfile FILE NAME
  local pid i
  [[ -s $1 ]] || return 0
  pid=$(cat "$1")
  if running "$pid" "$2"; then
    kill -TERM "$pid" 2>/dev/null
    for i in $(seq 50); do running "$pid" "$2" || break; sleep 0.1; done
    running "$pid" "$2" && kill -KILL "$pid" 2>/dev/null
    echo "cluster.sh: stopped $2 (pid $pid)" >&2
  fi
  rm -f "$1"
}

start() {
  (($(id -u) == 0)) || die "must run as root (the daemons and the jobs run as root)"
  local b
  for b in munged munge slurmctld slurmd scontrol sinfo sbatch squeue scancel; do
    command -v "$b" >/dev/null || die "'$b' is missing: run tools/install-deps.sh"
  done
  getent hosts "$node" >/dev/null || die "host name '$node' does not resolve"
  mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
  chmod 700 "$dir/munge"
  # munge: a fresh key and a socket in the folder.
  [[ -s $dir/munge/munge.key ]] || dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$dir/munge/munge.key"
  if ! running "$(cat "$dir/munged.pid" 2>/dev/null)" munged; then
    munged --force --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
      --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge/seed" \
      </dev/null >>"$dir/munged.log" 2>&1 || die "munged did not start (see $dir/munged.log)"
  fi
  wait_for 20 sh -c "munge -S '$dir/munge/munge.socket' -n | unmunge -S '$dir/munge/munge.socket'" ||
    die "munge does not work (see $dir/munged.log)"
  cat >"$conf" <<CONF
# written by wingbeat's tools/slurm/cluster.sh
ClusterName=wingbeat
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port_base
SlurmdPort=$((port_base + 1))
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MailProg=/bin/true
ReturnToService=2
MinJobAge=2
KillWait=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=1024 State=UNKNOWN
PartitionName=wingbeat Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
  # Daemons fork into the background with their own pid files; -c: no saved
  # jobs from an earlier run.
  slurmctld -c </dev/null >>"$dir/slurmctld.log" 2>&1 || die "slurmctld did not start (see $dir/slurmctld.log)"
  wait_for 30 sh -c 'scontrol ping | grep -q UP' || die "slurmctld does not answer (see $dir/slurmctld.log)"
  slurmd </dev/null >>"$dir/slurmd.log" 2>&1 || die "slurmd did not start (see $dir/slurmd.log)"
  ready() { case "$(sinfo -h -n "$node" -o %T 2>/dev/null | head -1)" in idle | mixed | allocated) return 0 ;; *) return 1 ;; esac }
  wait_for 30 ready || die "node $node is not ready: $(sinfo -h -o '%T %E' 2>&1) (see $dir/slurmd.log)"
  echo "export SLURM_CONF=$conf"
}

stop() {
  if [[ -f $conf ]] && running "$(cat "$dir/slurmctld.pid" 2>/dev/null)" slurmctld; then
    local jobs
    jobs=$(squeue -h -o %A 2>/dev/null | sort -u)
    if [[ -n $jobs ]]; then
      scancel $jobs 2>/dev/null
      wait_for 10 sh -c '[ -z "$(squeue -h 2>/dev/null)" ]'
    fi
  fi
  stop_pidfile "$dir/slurmd.pid" slurmd
  stop_pidfile "$dir/slurmctld.pid" slurmctld
  stop_pidfile "$dir/munged.pid" munged
  return 0
}

case $action in
  start) start ;;
  stop) stop ;;
  *) usage ;;
esac
