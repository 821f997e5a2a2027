#!/usr/bin/env bash
# A one-node Slurm on this machine, for `make cluster-test`: munged, slurmctld and slurmd on 127.0.0.1.
#
#   cluster/slurm_local.sh up       install (apt-get, as root) if absent, write the config, start, wait for the node
#   cluster/slurm_local.sh down     cancel the jobs, stop the daemons (nothing if none runs)
#   cluster/slurm_local.sh status   say what runs; exit 0 if the node takes jobs, 1 otherwise
#   cluster/slurm_local.sh env      print `export SLURM_CONF=...` for sbatch, squeue, scancel
#
# Everything lives in one state folder, $SINKTILT_SLURM_DIR (default /tmp/sinktilt-slurm): slurm.conf,
# the munge key and socket, the daemons' spool, pid and log files. Nothing is written to /etc, and a
# munged or Slurm of the machine's own is left alone (other socket, other ports). Every command is
# idempotent: `up` on a running cluster checks it and returns, `down` on a stopped one does nothing.
#
# The daemons run as root with proctrack/linuxproc and task/none: cgroups are not writable in a
# container, and linuxproc follows a job's processes by their parent, so scancel reaches a Dask
# worker's YADE runs too (they run in a session of their own, which proctrack/pgid would miss).
set -euo pipefail

STATE=${SINKTILT_SLURM_DIR:-/tmp/sinktilt-slurm}
CONF=$STATE/slurm.conf
MUNGE_SOCKET=$STATE/munge/munge.socket.2
# not Slurm's default ports (6817, 6818), so that a Slurm of the machine's own keeps them
CTLD_PORT=${SINKTILT_SLURMCTLD_PORT:-16817}
SLURMD_PORT=${SINKTILT_SLURMD_PORT:-16818}
# a job cancelled gets SIGTERM, then SIGKILL this many seconds later (Slurm's default is 30)
KILL_WAIT=5
NODE=localhost

say() { echo "slurm_local: $*"; }
die() { echo "slurm_local: error: $*" >&2; exit 1; }

alive() {  # alive PIDFILE: the daemon whose pid the file holds runs
  [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null
}

install_packages() {
  local missing=()
  for prog in munged mungekey slurmctld slurmd sbatch; do
    command -v "$prog" >/dev/null || missing+=("$prog")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" != 0 ]; then
    die "${missing[*]} not installed, and only root can install them: sudo apt-get install slurm-wlm munge"
  fi
  command -v apt-get >/dev/null || die "${missing[*]} not installed and no apt-get here: install Slurm and MUNGE"
  say "installing slurm-wlm and munge from Debian (missing: ${missing[*]})"
  # no daemon of the packages' own (policy-rc.d 101: do not start services): this script starts its own
  local policy=/usr/sbin/policy-rc.d made=""
  if [ ! -e "$policy" ]; then
    printf '#!/bin/sh\nexit 101\n' > "$policy" && chmod +x "$policy" && made=1
  fi
  local rc=0
  { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge; } || rc=$?
  [ -n "$made" ] && rm -f "$policy"
  [ $rc = 0 ] || die "apt-get install slurm-wlm munge failed (exit status $rc)"
}

write_config() {
  # the node as slurmd sees it (CPUs, RealMemory in MB): a node configured with more is drained
  local hw cpus mem
  hw=$(slurmd -C)
  cpus=$(sed -n 's/.*CPUs=\([0-9]*\).*/\1/p' <<<"$hw" | head -1)
  mem=$(sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' <<<"$hw" | head -1)
  [ -n "$cpus" ] && [ -n "$mem" ] || die "could not read CPUs and RealMemory from 'slurmd -C': $hw"
  cat > "$CONF" <<EOF
# written by cluster/slurm_local.sh: a one-node Slurm on 127.0.0.1
ClusterName=sinktilt
SlurmctldHost=$NODE(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MUNGE_SOCKET
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/slurmd
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/log/slurmctld.log
SlurmdLogFile=$STATE/log/slurmd.log
PlugStackConfig=$STATE/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
KillWait=$KILL_WAIT
# no mail is sent from here
MailProg=/bin/true
InactiveLimit=0
SlurmctldTimeout=60
SlurmdTimeout=60
NodeName=$NODE NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
  # no SPANK plugins: the machine's plugstack.conf.d is not ours to load
  : > "$STATE/plugstack.conf"
}

start_munge() {
  alive "$STATE/munge/munged.pid" && return 0
  mkdir -p "$STATE/munge"
  # readable, not writable, by others: munged checks both (the key itself is 0400)
  chmod 0755 "$STATE/munge"
  if [ ! -s "$STATE/munge/munge.key" ]; then
    mungekey --create --keyfile="$STATE/munge/munge.key"
  fi
  chmod 0400 "$STATE/munge/munge.key"
  # --force: munged as root, its socket in a folder of its own rather than /run/munge
  munged --force --socket="$MUNGE_SOCKET" --key-file="$STATE/munge/munge.key" \
    --pid-file="$STATE/munge/munged.pid" --log-file="$STATE/log/munged.log" \
    --seed-file="$STATE/munge/munged.seed"
  local i
  for i in $(seq 50); do
    [ -S "$MUNGE_SOCKET" ] && munge -n --socket="$MUNGE_SOCKET" | unmunge --socket="$MUNGE_SOCKET" >/dev/null 2>&1 \
      && return 0
    sleep 0.1
  done
  die "munged did not answer on $MUNGE_SOCKET; its log: $(tail -5 "$STATE/log/munged.log" 2>/dev/null)"
}

node_state() {
  SLURM_CONF=$CONF sinfo -h -n "$NODE" -o %t 2>/dev/null | head -1
}

up() {
  install_packages
  if alive "$STATE/munge/munged.pid" && alive "$STATE/slurmctld.pid" && alive "$STATE/slurmd.pid"; then
    case "$(node_state)" in
      idle*|mix*|alloc*) say "already up ($CONF)"; return 0 ;;
    esac
  fi
  down quiet
  # a fresh controller state: no job of an earlier cluster comes back
  rm -rf "$STATE/ctld" "$STATE/slurmd"
  mkdir -p "$STATE/ctld" "$STATE/slurmd" "$STATE/log"
  chmod 0755 "$STATE"
  write_config
  start_munge
  slurmctld -f "$CONF" || die "slurmctld did not start; its log: $(tail -5 "$STATE/log/slurmctld.log" 2>/dev/null)"
  # -N: the node's name is 'localhost' whatever the machine's host name
  slurmd -f "$CONF" -N "$NODE" || die "slurmd did not start; its log: $(tail -5 "$STATE/log/slurmd.log" 2>/dev/null)"
  local i state=""
  for i in $(seq 60); do
    state=$(node_state)
    case "$state" in
      idle*|mix*|alloc*) say "up: node $NODE $state, SLURM_CONF=$CONF"; return 0 ;;
    esac
    sleep 0.5
  done
  die "node $NODE is '${state:-unknown}' after 30 s, not idle; logs in $STATE/log:
$(tail -5 "$STATE/log/slurmctld.log" 2>/dev/null)
$(tail -5 "$STATE/log/slurmd.log" 2>/dev/null)"
}

stop_daemon() {  # stop_daemon NAME PIDFILE: SIGTERM, then SIGKILL after 10 s
  local pidfile=$2 pid i
  alive "$pidfile" || { rm -f "$pidfile"; return 0; }
  pid=$(cat "$pidfile")
  kill "$pid" 2>/dev/null || true
  for i in $(seq 100); do
    kill -0 "$pid" 2>/dev/null || { rm -f "$pidfile"; return 0; }
    sleep 0.1
  done
  say "$1 ($pid) did not stop on SIGTERM: SIGKILL"
  kill -9 "$pid" 2>/dev/null || true
  rm -f "$pidfile"
}

down() {
  local quiet=${1:-}
  if alive "$STATE/slurmctld.pid" && [ -f "$CONF" ]; then
    # the jobs first: a job's processes outlive slurmd, and SIGKILL comes KillWait s after SIGTERM
    SLURM_CONF=$CONF scancel --full --quiet --partition=debug 2>/dev/null || true
    local i
    for i in $(seq $((4 * KILL_WAIT + 40))); do
      [ -z "$(SLURM_CONF=$CONF squeue -h -o %i 2>/dev/null)" ] && break
      sleep 0.5
    done
  fi
  stop_daemon slurmd "$STATE/slurmd.pid"
  stop_daemon slurmctld "$STATE/slurmctld.pid"
  stop_daemon munged "$STATE/munge/munged.pid"
  [ -z "$quiet" ] && say "down (logs kept in $STATE/log)"
  return 0
}

status() {
  local ok=0 name pidfile
  for name in munged slurmctld slurmd; do
    case $name in munged) pidfile=$STATE/munge/munged.pid ;; *) pidfile=$STATE/$name.pid ;; esac
    if alive "$pidfile"; then say "$name runs (pid $(cat "$pidfile"))"; else say "$name does not run"; ok=1; fi
  done
  if [ $ok = 0 ]; then
    SLURM_CONF=$CONF sinfo -h -N -o "node %N: %t, %c CPUs, %m MB" | sed 's/^/slurm_local: /'
    case "$(node_state)" in idle*|mix*|alloc*) ;; *) ok=1 ;; esac
  fi
  return $ok
}

case "${1:-}" in
  up) up ;;
  down) down ;;
  status) status ;;
  env) echo "export SLURM_CONF=$CONF" ;;
  *) echo "usage: $0 up|down|status|env" >&2; exit 2 ;;
esac
