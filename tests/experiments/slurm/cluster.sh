#!/usr/bin/env bash
# A one-node Slurm cluster on this machine for the Slurm tests (Debian's slurm-wlm and munge, run
# as root): its own munged, slurmctld and slurmd with all state in STATE_DIR, on free ports, so it
# neither needs nor touches a system Slurm or munge.
#
#   cluster.sh start STATE_DIR [OWNER_PID]   starts the daemons; prints `SLURM_CONF=...`
#   cluster.sh stop STATE_DIR                stops exactly the processes it started, removes STATE_DIR
#
# The daemons' pids are in STATE_DIR/*.pid; stop kills only those. A watchdog (its pid also kept)
# stops them if OWNER_PID (the test) dies without calling stop. Node CPUs and memory come from
# `slurmd -C`; proctrack/linuxproc and task/none need no cgroups, select/cons_tres hands out CPUs.
set -euo pipefail

cmd=${1:-}
state=${2:-}
[ -n "$cmd" ] && [ -n "$state" ] || { echo "usage: cluster.sh start|stop STATE_DIR [OWNER_PID]" >&2; exit 2; }

daemons=(slurmd slurmctld munged)

stop_daemons() {
  local pids=()
  for name in watchdog "${daemons[@]}"; do
    local file="$state/$name.pid"
    [ -s "$file" ] || continue
    local pid
    pid=$(cat "$file")
    # Only a process still running the program we started (pids are reused).
    if [ -d "/proc/$pid" ] && { [ "$name" = watchdog ] || grep -q "$name" "/proc/$pid/comm" 2>/dev/null; }; then
      kill "$pid" 2>/dev/null || true
      pids+=("$pid")
    fi
    rm -f "$file"
  done
  for _ in $(seq 50); do
    local alive=0
    for pid in "${pids[@]}"; do [ -d "/proc/$pid" ] && alive=1; done
    [ $alive -eq 0 ] && return 0
    sleep 0.1
  done
  for pid in "${pids[@]}"; do kill -9 "$pid" 2>/dev/null || true; done
}

free_port() {
  python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'
}

wait_for() {  # wait_for SECONDS COMMAND...
  local deadline=$((SECONDS + $1)); shift
  until "$@" >/dev/null 2>&1; do
    [ $SECONDS -lt $deadline ] || return 1
    sleep 0.2
  done
}

start() {
  local owner=${1:-}
  mkdir -p "$state"/{ctld,spool,munge,logs}
  chmod 700 "$state/munge"
  state=$(cd "$state" && pwd)
  local host
  host=$(hostname -s)
  # munged insists on a key of its own mode and owner.
  dd if=/dev/urandom of="$state/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$state/munge/munge.key"
  munged --force --socket="$state/munge/munge.socket" --key-file="$state/munge/munge.key" \
    --pid-file="$state/munged.pid" --log-file="$state/logs/munged.log" \
    --seed-file="$state/munge/munged.seed"
  local node
  node=$(slurmd -C | head -1)
  cat > "$state/slurm.conf" <<CONF
ClusterName=ttlabtest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$state/munge/munge.socket
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/logs/slurmctld.log
SlurmdLogFile=$state/logs/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MinJobAge=3600
SlurmctldTimeout=30
SlurmdTimeout=30
$node State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF="$state/slurm.conf"
  slurmctld -f "$SLURM_CONF"
  wait_for 20 scontrol ping || { echo "cluster.sh: slurmctld did not start (see $state/logs)" >&2; exit 1; }
  slurmd -f "$SLURM_CONF"
  wait_for 30 sh -c "sinfo -h -o %T | grep -Eq '^(idle|mixed|allocated)'" ||
    { echo "cluster.sh: the node did not come up (see $state/logs)" >&2; exit 1; }
  if [ -n "$owner" ]; then
    (
      trap '' HUP
      while [ -d "/proc/$owner" ] && [ -e "$state/slurm.conf" ]; do sleep 1; done
      [ -e "$state/slurm.conf" ] && "$0" stop "$state" >/dev/null 2>&1
    ) </dev/null >/dev/null 2>&1 &
    echo $! > "$state/watchdog.pid"
  fi
  echo "SLURM_CONF=$SLURM_CONF"
}

case "$cmd" in
  start) start "${3:-}" ;;
  stop)
    [ -d "$state" ] || exit 0
    # The watchdog itself calls stop: it must not kill itself first.
    if [ -s "$state/watchdog.pid" ] && [ "$(cat "$state/watchdog.pid")" = "$PPID" ]; then rm -f "$state/watchdog.pid"; fi
    # Jobs still running on this cluster (a test that failed midway) end with it.
    if [ -e "$state/slurm.conf" ] && [ -s "$state/slurmctld.pid" ]; then
      SLURM_CONF="$state/slurm.conf" timeout 10 scancel --quiet --user="$(id -un)" 2>/dev/null || true
      sleep 1
    fi
    stop_daemons
    rm -rf "$state"
    ;;
  *) echo "usage: cluster.sh start|stop STATE_DIR [OWNER_PID]" >&2; exit 2 ;;
esac
