#!/usr/bin/env bash
# slurm-cluster.sh — a throwaway one-node Slurm cluster on localhost, for tests.
#
#   bash tests/engines/slurm-cluster.sh start DIR   # prints `export SLURM_CONF=DIR/slurm.conf`
#   bash tests/engines/slurm-cluster.sh stop DIR
# or, sourced (defines functions, exports SLURM_CONF on start):
#   source tests/engines/slurm-cluster.sh
#   slurm_cluster_start DIR; sbatch ...; slurm_cluster_stop DIR
#
# Everything lives in DIR (a fresh `mktemp -d` is best): a generated munge key
# and a private munged (own socket, pid, log, seed), a generated slurm.conf,
# slurmctld/slurmd state, spool, logs and pid files, and ports picked free at
# start. Nothing in /etc, /run or /var is read or written, and no systemd is
# needed: the daemons are started directly, which is what works in a container.
# Clients (sbatch, sinfo, ...) find this cluster through SLURM_CONF; the
# AuthInfo=socket= line in slurm.conf points them and the daemons at our munged.
#
# Needs root (SlurmUser=root: slurmd must be root to launch jobs) and Debian's
# slurm-wlm + munge (tested with Slurm 22.05 / munge 0.5.15 on Debian 12).
# `start` waits at most SLURM_CLUSTER_TIMEOUT seconds (default 60) for the node
# to be idle and prints the daemons' logs if it is not; `stop` is idempotent
# and bounded (TERM, then KILL after 10 s). Neither ever waits unboundedly.

# Options are set only when executed (bottom of the file), so that sourcing
# this file does not change the caller's shell; the functions work either way.

_sc_log() { echo "[slurm-cluster] $*" >&2; }

# Whether the daemon NAME whose pid file is PIDFILE is running. Checks the
# process name too, so a pid reused by another process after a crash is not
# taken for (or killed as) our daemon.
_sc_alive() {
  local pidfile=$1 name=$2 pid comm
  [[ -s $pidfile ]] || return 1
  pid=$(<"$pidfile")
  [[ $pid =~ ^[0-9]+$ ]] || return 1
  comm=$(cat "/proc/$pid/comm" 2>/dev/null) || return 1
  [[ $comm == "$name" ]]
}

# Stop the daemons given as PIDFILE NAME pairs, together (each takes about 2 s
# to shut down): TERM, up to 10 s to exit, then KILL. Not running: no-op.
_sc_kill() {
  local pids=() pidfiles=() pid i alive
  while (($# >= 2)); do
    if _sc_alive "$1" "$2"; then
      pid=$(<"$1")
      _sc_log "stopping $2 (pid $pid)"
      kill -TERM "$pid" 2>/dev/null || true
      pids+=("$pid")
    fi
    pidfiles+=("$1")
    shift 2
  done
  for ((i = 0; i < 50; i++)); do
    alive=()
    for pid in ${pids[@]+"${pids[@]}"}; do
      if [[ -d /proc/$pid ]]; then alive+=("$pid"); fi
    done
    ((${#alive[@]} > 0)) || break
    sleep 0.2
  done
  for pid in ${alive[@]+"${alive[@]}"}; do
    _sc_log "pid $pid ignored TERM for 10 s; killing it"
    kill -KILL "$pid" 2>/dev/null || true
  done
  # The daemons remove their pid files as they exit; not after a KILL.
  rm -f "${pidfiles[@]}"
}

# Whether something listens on TCP port $1 (ss is in iproute2, present on
# Debian; without it, fall back to trying to connect).
_sc_port_busy() {
  if command -v ss >/dev/null 2>&1; then
    [[ -n $(ss -Hltn "sport = :$1" 2>/dev/null) ]]
  else
    (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null
  fi
}

# Print a free TCP port, below the kernel's ephemeral range so that an
# outgoing connection cannot grab it between now and the daemon's bind().
# Random rather than fixed, so two clusters (e.g. parallel CI jobs) do not clash.
_sc_free_port() {
  local low=32768 port i exclude=${1:-0}
  if [[ -r /proc/sys/net/ipv4/ip_local_port_range ]]; then
    read -r low _ </proc/sys/net/ipv4/ip_local_port_range
  fi
  ((low > 12000)) || low=32768
  for ((i = 0; i < 200; i++)); do
    port=$((10000 + RANDOM % (low - 10000)))
    ((port != exclude)) || continue
    _sc_port_busy "$port" || { echo "$port"; return 0; }
  done
  _sc_log "no free TCP port found in 10000..$((low - 1))"
  return 1
}

# Print the last lines of every log in DIR, to explain a failed start.
_sc_dump_logs() {
  local dir=$1 f
  for f in "$dir"/munge/munged.log "$dir"/log/*; do
    [[ -f $f ]] || continue
    echo "----- $f (last 40 lines) -----" >&2
    tail -n 40 "$f" >&2
  done
}

slurm_cluster_stop() {
  local dir=${1:?usage: slurm_cluster_stop DIR}
  [[ -d $dir ]] || return 0
  dir=$(cd "$dir" && pwd)
  local conf=$dir/slurm.conf i
  # Cancel our jobs first: slurmd leaves running job steps (slurmstepd and the
  # job's processes) alive when it stops, and they would outlive the cluster.
  # scancel only reaches this cluster's slurmctld (SLURM_CONF). Bounded by
  # `timeout`: clients retry for a long time when the controller is gone.
  if [[ -f $conf ]] && _sc_alive "$dir/run/slurmctld.pid" slurmctld; then
    SLURM_CONF=$conf timeout 10 scancel --user="$(id -un)" 2>/dev/null || true
    for ((i = 0; i < 15; i++)); do
      [[ -z $(SLURM_CONF=$conf timeout 5 squeue -h -o %i -t running,completing 2>/dev/null) ]] && break
      sleep 1
    done
  fi
  # munged last: the Slurm daemons authenticate through it until they exit.
  _sc_kill "$dir/run/slurmd.pid" slurmd "$dir/run/slurmctld.pid" slurmctld
  _sc_kill "$dir/munge-run/munged.pid" munged
  return 0
}

slurm_cluster_start() {
  local dir=${1:?usage: slurm_cluster_start DIR}
  local timeout_s=${SLURM_CLUSTER_TIMEOUT:-60}
  local cmd
  for cmd in munged slurmctld slurmd sinfo scontrol scancel squeue timeout; do
    if ! command -v "$cmd" >/dev/null 2>&1; then
      _sc_log "missing command '$cmd' (apt-get install slurm-wlm munge)"
      return 1
    fi
  done
  if [[ $(id -u) -ne 0 ]]; then
    _sc_log "must run as root: slurm.conf uses SlurmUser=root, and slurmd needs root to launch jobs"
    return 1
  fi
  mkdir -p "$dir"
  dir=$(cd "$dir" && pwd)
  # slurm.conf has no quoting: a path with whitespace would be cut there.
  if [[ $dir =~ [[:space:]] ]]; then
    _sc_log "DIR must not contain whitespace: '$dir'"
    return 1
  fi
  local conf=$dir/slurm.conf
  local host
  host=$(hostname -s)

  # Idempotent: a cluster already running in DIR is reused, not started twice.
  if _sc_alive "$dir/munge-run/munged.pid" munged &&
    _sc_alive "$dir/run/slurmctld.pid" slurmctld &&
    _sc_alive "$dir/run/slurmd.pid" slurmd; then
    _sc_log "cluster already running in $dir"
  else
    # Half a cluster (one daemon died) is not worth repairing: start afresh.
    slurm_cluster_stop "$dir"

    # --- munge -------------------------------------------------------------
    # munged refuses a socket whose directory or any parent is not
    # executable by all ("Socket is inaccessible: execute permissions for all
    # required"), and mktemp -d makes DIR 0700: hence a+x on DIR and a 0755
    # socket directory, while the key, seed and log stay in a 0700 directory.
    # With --socket/--key-file/--pid-file/--log-file/--seed-file munged needs
    # none of the system paths (/etc/munge, /run/munge, /var/lib/munge), so it
    # does not disturb, nor depend on, a system munged.
    chmod a+x "$dir"
    local up=$dir
    while up=$(dirname "$up") && [[ $up != / ]]; do
      if [[ $(stat -c %A "$up") != d??[xs]??[xs]??[xt]* ]]; then
        _sc_log "munged needs every directory above its socket to be executable by all," \
          "and $up ($(stat -c %A "$up")) is not: chmod a+x it, or use another DIR"
        return 1
      fi
    done
    mkdir -p "$dir/munge" "$dir/munge-run" "$dir/state" "$dir/spool" "$dir/log" "$dir/run"
    chmod 0700 "$dir/munge"
    chmod 0755 "$dir/munge-run"
    local key=$dir/munge/munge.key sock=$dir/munge-run/munge.socket
    if [[ ! -s $key ]]; then
      if command -v mungekey >/dev/null 2>&1; then
        mungekey --create --keyfile="$key" 2>/dev/null
      else # munge < 0.5.14 has no mungekey
        dd if=/dev/urandom of="$key" bs=1 count=1024 status=none
      fi
    fi
    chmod 0600 "$key"
    # munged forks and returns once its socket is ready. Its stdio goes to a
    # file: a daemon holding the caller's stdout open would hang a caller that
    # pipes our output (`... | tee log`) until the daemon exits.
    if ! timeout 30 munged --key-file="$key" --socket="$sock" \
      --pid-file="$dir/munge-run/munged.pid" --log-file="$dir/munge/munged.log" \
      --seed-file="$dir/munge/munged.seed" </dev/null >>"$dir/munge/munged.stdio" 2>&1; then
      _sc_log "munged failed to start:"
      cat "$dir/munge/munged.stdio" >&2
      _sc_dump_logs "$dir"
      return 1
    fi
    if ! timeout 10 munge --socket="$sock" --no-input 2>/dev/null |
      timeout 10 unmunge --socket="$sock" >/dev/null 2>&1; then
      _sc_log "munged is running but a munge/unmunge round trip through $sock failed"
      _sc_dump_logs "$dir"
      slurm_cluster_stop "$dir"
      return 1
    fi

    # --- slurm.conf ----------------------------------------------------------
    local ctld_port slurmd_port cpus mem_mb
    ctld_port=$(_sc_free_port) || return 1
    slurmd_port=$(_sc_free_port "$ctld_port") || return 1
    cpus=$(nproc)
    # slurmd reports the MemTotal it sees; a RealMemory above it would drain the
    # node ("Low RealMemory"). `free -m` shows the same MemTotal, so use it as is.
    mem_mb=$(free -m | awk '/^Mem:/ {print $2}')
    cat >"$conf" <<EOF
# Generated by tests/engines/slurm-cluster.sh for a throwaway test cluster;
# every path is under $dir.
ClusterName=courtesy-test
# The address in parentheses: no DNS lookup of the host name is needed.
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
# Our munged, not the system one at /run/munge (used by daemons and clients).
AuthInfo=socket=$sock
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
# An empty one of our own, not /etc/slurm/plugstack.conf (no SPANK plugins).
PlugStackConfig=$dir/plugstack.conf
# No cgroups (none in containers, or not delegated): track processes via
# /proc, bind no tasks, gather no accounting, store no accounting (no slurmdbd).
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
# CPUs are the consumable resource, so array tasks run side by side.
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
SwitchType=switch/none
# A node that was DOWN (e.g. slurmd restarted) comes back by itself.
ReturnToService=2
# No mail is ever sent (and /usr/bin/mail may be missing).
MailProg=/bin/true
SlurmctldTimeout=30
SlurmdTimeout=30
# Short: a failed test should not keep a node busy for minutes.
KillWait=5
# Keep finished jobs (and each array task's state and exit code) visible to
# scontrol for an hour, not the default 5 minutes, for a test to check them.
MinJobAge=3600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
    : >"$dir/plugstack.conf"

    # --- daemons -------------------------------------------------------------
    # Both fork into the background and write their pid files themselves.
    # -c clears state a previous cluster in DIR left (jobs, a DOWN node): a
    # test cluster always starts empty. -N names the node explicitly.
    _sc_log "starting slurmctld (port $ctld_port) and slurmd (port $slurmd_port) for node $host: $cpus CPUs, $mem_mb MB"
    if ! timeout 30 slurmctld -c -f "$conf" </dev/null >>"$dir/log/slurmctld.stdio" 2>&1; then
      _sc_log "slurmctld failed to start"
      _sc_dump_logs "$dir"
      slurm_cluster_stop "$dir"
      return 1
    fi
    if ! timeout 30 slurmd -c -N "$host" -f "$conf" </dev/null >>"$dir/log/slurmd.stdio" 2>&1; then
      _sc_log "slurmd failed to start"
      _sc_dump_logs "$dir"
      slurm_cluster_stop "$dir"
      return 1
    fi
  fi

  # --- wait until the node is idle -------------------------------------------
  local start=$SECONDS state=""
  while ((SECONDS - start < timeout_s)); do
    state=$(SLURM_CONF=$conf timeout 5 sinfo -h -N -n "$host" -o %t 2>/dev/null || true)
    if [[ $state == idle ]]; then
      _sc_log "node $host idle after $((SECONDS - start)) s; SLURM_CONF=$conf"
      export SLURM_CONF=$conf
      return 0
    fi
    # A daemon that died will not come back: fail now rather than at the
    # timeout. (Their pid files appear just after they fork, hence the grace.)
    if ((SECONDS - start >= 5)); then
      local d
      for d in slurmctld slurmd; do
        if ! _sc_alive "$dir/run/$d.pid" "$d"; then
          _sc_log "$d is not running (node state: '${state:-no answer}')"
          _sc_dump_logs "$dir"
          slurm_cluster_stop "$dir"
          return 1
        fi
      done
    fi
    sleep 1
  done
  _sc_log "node $host not idle after $timeout_s s (last state: '${state:-no answer from slurmctld}')"
  SLURM_CONF=$conf timeout 5 scontrol show node "$host" >&2 || true
  _sc_dump_logs "$dir"
  slurm_cluster_stop "$dir"
  return 1
}

if [[ ${BASH_SOURCE[0]} == "$0" ]]; then
  set -euo pipefail
  case ${1:-} in
    start)
      [[ $# -eq 2 ]] || { echo "usage: $0 start DIR" >&2; exit 2; }
      slurm_cluster_start "$2"
      # On stdout, for: eval "$(bash slurm-cluster.sh start DIR)"
      echo "export SLURM_CONF=$(cd "$2" && pwd)/slurm.conf"
      ;;
    stop)
      [[ $# -eq 2 ]] || { echo "usage: $0 stop DIR" >&2; exit 2; }
      slurm_cluster_stop "$2"
      ;;
    *)
      echo "usage: $0 start DIR | stop DIR" >&2
      exit 2
      ;;
  esac
fi
