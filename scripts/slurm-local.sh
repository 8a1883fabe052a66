#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for the test suite (jobs/slurm/nightly.sbatch).
#
#     scripts/slurm-local.sh start        start it (munged, slurmctld, slurmd); prints SLURM_CONF
#     scripts/slurm-local.sh stop         stop what start started; nothing is left running
#     scripts/slurm-local.sh run CMD...   start it, run CMD with SLURM_CONF set, stop it again
#                                         (also when CMD fails or is interrupted); CMD's status
#
# Needs root on Debian 12 and the packages slurm-wlm and munge (scripts/setup.sh installs them).
# Everything lives in STATE_DIR (default /var/tmp/pipegrasp-slurm): slurm.conf, the spool and
# state directories, logs and pid files. /etc/slurm is never touched; the clients find the
# cluster through SLURM_CONF=STATE_DIR/slurm.conf. The node is this machine as `slurmd -C`
# describes it. Process tracking is proctrack/linuxproc and task/none, which need no cgroups
# (the default cgroup plugins fail in containers: "task 0 launch failed: Plugin initialization
# failed"). A munged that is already running is used as it is and left running; one that this
# script starts runs as the munge user and is stopped by `stop`. `start` on a cluster that is
# already up does nothing, and `run` then leaves it up as it found it.
set -euo pipefail

STATE_DIR=${PIPEGRASP_SLURM_DIR:-/var/tmp/pipegrasp-slurm}
CONF=$STATE_DIR/slurm.conf
MUNGE_SOCKET=/run/munge/munge.socket.2

log() { echo "slurm-local: $*" >&2; }
die() { log "$*"; exit 1; }

alive() { [[ -f "$1" ]] && kill -0 "$(cat "$1")" 2>/dev/null; }

controller_answers() { SLURM_CONF=$CONF scontrol ping >/dev/null 2>&1; }

munge_answers() { munge -n -S "$MUNGE_SOCKET" 2>/dev/null | unmunge -S "$MUNGE_SOCKET" >/dev/null 2>&1; }

# Waits up to $2 seconds for the command $1 to succeed.
wait_for() {
  local what=$1 seconds=$2
  for ((i = 0; i < seconds * 10; ++i)); do
    if "$what"; then return 0; fi
    sleep 0.1
  done
  return 1
}

write_conf() {
  local host node
  host=$(hostname -s)
  # `slurmd -C` prints the node line (NodeName=... CPUs=... RealMemory=...) and then UpTime.
  node=$(slurmd -C | head -n 1)
  [[ "$node" == NodeName=* ]] || die "slurmd -C did not describe this node: $node"
  mkdir -p "$STATE_DIR"/{ctld,spool,log}
  cat >"$CONF.tmp" <<EOF
# Written by scripts/slurm-local.sh: a one-node cluster for pipegrasp's tests.
ClusterName=pipegrasp-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=6817
SlurmdPort=6818
AuthType=auth/munge
StateSaveLocation=$STATE_DIR/ctld
SlurmdSpoolDir=$STATE_DIR/spool
SlurmctldPidFile=$STATE_DIR/slurmctld.pid
SlurmdPidFile=$STATE_DIR/slurmd.pid
SlurmctldLogFile=$STATE_DIR/log/slurmctld.log
SlurmdLogFile=$STATE_DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
  mv "$CONF.tmp" "$CONF"
}

start() {
  [[ $(id -u) -eq 0 ]] || die "run as root"
  for tool in slurmctld slurmd scontrol munged munge; do
    command -v "$tool" >/dev/null || die "$tool is missing: run scripts/setup.sh (slurm-wlm, munge)"
  done
  if alive "$STATE_DIR/slurmctld.pid" && alive "$STATE_DIR/slurmd.pid" && controller_answers; then
    log "already running (SLURM_CONF=$CONF)"
    return 0
  fi
  stop_daemons  # whatever a killed earlier start left
  write_conf
  if ! munge_answers; then
    [[ -s /etc/munge/munge.key ]] || { mungekey --create --keyfile=/etc/munge/munge.key && chown munge:munge /etc/munge/munge.key && chmod 0400 /etc/munge/munge.key; }
    install -d -o munge -g munge -m 0755 /run/munge
    install -d -o munge -g munge -m 0700 /var/lib/munge /var/log/munge
    runuser -u munge -- munged --socket="$MUNGE_SOCKET"
    wait_for munge_answers 10 || die "munged did not answer (see /var/log/munge/munged.log)"
    cp /run/munge/munged.pid "$STATE_DIR/munged.pid"
  fi
  slurmctld -c -f "$CONF"  # -c: no jobs recovered from a run that was killed
  slurmd -f "$CONF"
  wait_for controller_answers 30 || die "slurmctld did not answer scontrol ping (see $STATE_DIR/log/slurmctld.log)"
  # The node registers with the controller a moment after slurmd starts.
  node_idle() { SLURM_CONF=$CONF sinfo -h -o %t 2>/dev/null | grep -qx 'idle\|mix\|alloc'; }
  wait_for node_idle 30 || die "the node did not come up (see $STATE_DIR/log/slurmd.log)"
  log "running (SLURM_CONF=$CONF)"
  echo "export SLURM_CONF=$CONF"
}

# Stops a daemon from its pid file and waits until it is gone.
stop_one() {
  local pidfile=$1 pid
  alive "$pidfile" || { rm -f "$pidfile"; return 0; }
  pid=$(cat "$pidfile")
  kill "$pid" 2>/dev/null || true
  for ((i = 0; i < 100; ++i)); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  kill -0 "$pid" 2>/dev/null && kill -9 "$pid" 2>/dev/null || true
  rm -f "$pidfile"
}

stop_daemons() {
  # Jobs still running belong to this cluster: end them first, so that their job step
  # processes (slurmstepd) end with them rather than outlive slurmd.
  if alive "$STATE_DIR/slurmctld.pid"; then
    SLURM_CONF=$CONF scancel --full --quiet 2>/dev/null || true
    no_jobs() { [[ -z "$(SLURM_CONF=$CONF squeue -h -o %i 2>/dev/null)" ]]; }
    wait_for no_jobs 20 || log "jobs still listed after scancel; stopping anyway"
  fi
  stop_one "$STATE_DIR/slurmd.pid"
  stop_one "$STATE_DIR/slurmctld.pid"
  stop_one "$STATE_DIR/munged.pid"
}

stop() {
  [[ $(id -u) -eq 0 ]] || die "run as root"
  stop_daemons
  log "stopped"
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  run)
    shift
    [[ $# -gt 0 ]] || die "usage: $0 run COMMAND [ARGS...]"
    started=1
    if alive "$STATE_DIR/slurmctld.pid" && controller_answers; then started=0; fi
    if ((started)); then trap stop_daemons EXIT; trap 'exit 130' INT; trap 'exit 143' TERM; fi
    start >/dev/null
    status=0
    SLURM_CONF=$CONF "$@" || status=$?
    exit "$status"
    ;;
  *) die "usage: $0 start|stop|run COMMAND [ARGS...]" ;;
esac
