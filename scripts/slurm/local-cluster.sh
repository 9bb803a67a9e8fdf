#!/usr/bin/env bash
# A one-node Slurm cluster on localhost, for testing job arrays (scripts/ci/slurm-test.sh).
#
#   scripts/slurm/local-cluster.sh start    install Slurm and munge if missing (root, apt), start
#                                           munged, slurmctld and slurmd, wait for the node to be idle
#   scripts/slurm/local-cluster.sh stop     cancel its jobs, stop the daemons it started, remove its folder
#   scripts/slurm/local-cluster.sh status   exit 0 when all three daemons run and the node is up
#   scripts/slurm/local-cluster.sh env      print `export SLURM_CONF=...` for the client commands
#   scripts/slurm/local-cluster.sh install  only install the packages
#
# Everything lives in one folder, REACH_SLURM_DIR (default /tmp/reach-slurm): slurm.conf,
# state, spool, logs, pid files and a private munge socket. The daemons are found again by
# their pid files and checked to be ours (their command line names that folder), so `stop`
# never touches a system munged or any other Slurm. `start` is idempotent (a healthy cluster
# is left as it is; a partial one is stopped and started again) and stops what it started
# when it fails.
#
# Environment: REACH_SLURM_DIR; REACH_SLURM_PORT (slurmctld's port, default 6817; slurmd
# uses the next one); REACH_SLURM_TIMEOUT (seconds to wait for each step, default 60).
set -euo pipefail

DIR=${REACH_SLURM_DIR:-/tmp/reach-slurm}
DIR=${DIR%/}
PORT=${REACH_SLURM_PORT:-6817}
TIMEOUT=${REACH_SLURM_TIMEOUT:-60}
CONF=$DIR/slurm.conf
SOCKET=$DIR/munge/munge.socket
export SLURM_CONF=$CONF
# Packages: slurm-wlm pulls slurmctld, slurmd, slurm-client and their plugins; munge is the
# authentication daemon. Without recommends: 9 packages, about 4 MB to download.
PACKAGES=(slurm-wlm munge)
TOOLS=(munged munge slurmctld slurmd sbatch squeue scontrol sinfo scancel)

say() { echo "local-cluster: $*" >&2; }
die() {
  say "$*"
  exit 1
}

[[ $DIR == /* && $DIR != / ]] || die "REACH_SLURM_DIR must be an absolute path, not \`$DIR\`"
[[ $PORT =~ ^[0-9]+$ ]] || die "REACH_SLURM_PORT must be a port number, not \`$PORT\`"
[[ $TIMEOUT =~ ^[0-9]+$ ]] || die "REACH_SLURM_TIMEOUT must be whole seconds, not \`$TIMEOUT\`"

installed() {
  local t
  for t in "${TOOLS[@]}"; do
    command -v "$t" >/dev/null 2>&1 || return 1
  done
}

install_packages() {
  installed && return 0
  [[ $(id -u) == 0 ]] || die "Slurm or munge is missing and installing needs root: apt-get install ${PACKAGES[*]}"
  command -v apt-get >/dev/null || die "Slurm or munge is missing and there is no apt-get to install ${PACKAGES[*]}"
  say "installing ${PACKAGES[*]} from the distribution's packages"
  # The packages' maintainer scripts would start system-wide munge/slurm services (where an
  # init system runs); a policy-rc.d that says 101 stops that. Only while we install, and
  # only if the machine has none of its own.
  local policy=/usr/sbin/policy-rc.d made=0
  if [[ ! -e $policy ]]; then
    printf '#!/bin/sh\nexit 101\n' >"$policy"
    chmod 755 "$policy"
    made=1
    trap 'rm -f /usr/sbin/policy-rc.d' EXIT # also when apt is interrupted
  fi
  local started=$SECONDS rc=0
  {
    # Wait for (not fail on) another apt holding the lock.
    # Bounded: at most 5 minutes for another apt's lock, 10 minutes for each command.
    timeout 600 apt-get -o DPkg::Lock::Timeout=300 update -qq &&
      DEBIAN_FRONTEND=noninteractive timeout 600 apt-get -o DPkg::Lock::Timeout=300 install -y -qq \
        --no-install-recommends "${PACKAGES[@]}"
  } >"/tmp/reach-slurm-apt.log" 2>&1 || rc=$?
  if [[ $made == 1 ]]; then
    rm -f "$policy"
    trap - EXIT
  fi
  if [[ $rc != 0 ]]; then
    tail -20 /tmp/reach-slurm-apt.log >&2
    die "apt-get failed (exit $rc); the whole log is /tmp/reach-slurm-apt.log"
  fi
  installed || die "installed ${PACKAGES[*]} but some of ${TOOLS[*]} is still missing"
  say "installed in $((SECONDS - started)) s"
}

# The pid in FILE when that process is alive (not a zombie: nothing reaps orphans quickly on
# some machines) and its command line names our folder; nothing otherwise.
ours() {
  local file=$1 pid state
  [[ -r $file ]] || return 1
  pid=$(<"$file")
  [[ $pid =~ ^[0-9]+$ ]] || return 1
  state=$(sed 's/^.*) //' "/proc/$pid/stat" 2>/dev/null | cut -d' ' -f1) || return 1
  [[ -n $state && $state != Z ]] || return 1
  { tr '\0' ' ' <"/proc/$pid/cmdline"; } 2>/dev/null | grep -qF -- "$DIR/" || return 1
  echo "$pid"
}

alive() {
  local state
  state=$(sed 's/^.*) //' "/proc/$1/stat" 2>/dev/null | cut -d' ' -f1) || return 1
  [[ -n $state && $state != Z ]]
}

# SIGTERM, then SIGKILL after 10 s; waits until the process is gone.
stop_pid() {
  local name=$1 pid=$2 i
  kill -TERM "$pid" 2>/dev/null || return 0
  for ((i = 0; i < 100; i++)); do
    alive "$pid" || {
      say "stopped $name (pid $pid)"
      return 0
    }
    sleep 0.1
  done
  say "$name (pid $pid) ignored SIGTERM for 10 s; killing it"
  kill -KILL "$pid" 2>/dev/null || true
  for ((i = 0; i < 50; i++)); do
    alive "$pid" || return 0
    sleep 0.1
  done
  say "$name (pid $pid) is still there after SIGKILL"
  return 1
}

# slurmd starts with this marker in its environment and job steps (slurmstepd) inherit it: after
# slurmd stops, any process still holding it is a leftover step of this cluster.
MARKER="REACH_SLURM_DAEMON=$DIR"
leftovers() {
  local p
  for p in /proc/[0-9]*; do
    [[ ${p#/proc/} == "$$" ]] && continue
    if { tr '\0' '\n' <"$p/environ"; } 2>/dev/null | grep -qxF -- "$MARKER"; then
      alive "${p#/proc/}" && echo "${p#/proc/}"
    fi
  done
  return 0
}

stop_cluster() {
  local pid jobs i rc=0
  if ours "$DIR/slurmctld.pid" >/dev/null && ours "$DIR/slurmd.pid" >/dev/null; then
    jobs=$(timeout 10 squeue -h -o %A 2>/dev/null | sort -u) || true
    if [[ -n $jobs ]]; then
      say "cancelling jobs: ${jobs//$'\n'/ }"
      # shellcheck disable=SC2086
      timeout 10 scancel $jobs 2>/dev/null || true
      for ((i = 0; i < 150; i++)); do
        [[ -z $(timeout 5 squeue -h -o %A 2>/dev/null) ]] && break
        sleep 0.1
      done
    fi
  fi
  if pid=$(ours "$DIR/slurmd.pid"); then stop_pid slurmd "$pid" || rc=1; fi
  for pid in $(leftovers); do stop_pid "job step" "$pid" || rc=1; done
  if pid=$(ours "$DIR/slurmctld.pid"); then stop_pid slurmctld "$pid" || rc=1; fi
  if pid=$(ours "$DIR/munge/munged.pid"); then stop_pid munged "$pid" || rc=1; fi
  [[ $rc == 0 ]] || die "some process of $DIR would not stop; left $DIR in place"
  rm -rf "$DIR"
}

port_busy() {
  local hex
  hex=$(printf ':%04X' "$1")
  # /proc/net/tcp: column 2 is the local address:port in hex, column 4 the state (0A = listen).
  cat /proc/net/tcp /proc/net/tcp6 2>/dev/null |
    awk -v p="$hex" 'substr($2, length($2) - 4) == p && $4 == "0A" { f = 1 } END { exit !f }'
}

# The node line: what slurmd itself detects (CPUs, sockets, cores, threads, memory), so the
# node is never drained for having less than configured.
node_line() {
  local line
  line=$(timeout 30 slurmd -C 2>/dev/null | grep '^NodeName=') || true
  if [[ -z $line ]]; then
    line="NodeName=$(hostname -s) CPUs=$(nproc) RealMemory=$(($(awk '/^MemTotal:/ {print $2}' /proc/meminfo) / 1024))"
  fi
  echo "$line"
}

write_conf() {
  local node host cpus mem
  node=$(node_line)
  host=${node#NodeName=}
  host=${host%% *}
  cpus=$(sed -n 's/.* CPUs=\([0-9]*\).*/\1/p' <<<"$node")
  mem=$(sed -n 's/.* RealMemory=\([0-9]*\).*/\1/p' <<<"$node")
  [[ -n $host && -n $cpus && -n $mem ]] || die "cannot read the node's CPUs and memory from: $node"
  cat >"$CONF" <<EOF
# One-node cluster on localhost, written by scripts/slurm/local-cluster.sh.
ClusterName=reach-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCKET
# No cgroups: plain process tracking and no task binding work in containers and VMs alike.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
DefMemPerCPU=$((mem / cpus))
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MailProg=/bin/true
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/slurmctld.log
SlurmdLogFile=$DIR/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  echo "$host"
}

# Waits until CMD succeeds, at most TIMEOUT seconds.
wait_for() {
  local what=$1 deadline=$((SECONDS + TIMEOUT))
  shift
  until "$@" >/dev/null 2>&1; do
    ((SECONDS < deadline)) || {
      say "timed out after $TIMEOUT s waiting for $what"
      return 1
    }
    sleep 0.2
  done
}

node_state() {
  timeout 10 scontrol -o show node 2>/dev/null | sed -n 's/.* State=\([^ ]*\).*/\1/p' | head -1
}
node_ready() {
  local s
  s=$(node_state)
  [[ $s == IDLE || $s == MIXED || $s == ALLOCATED ]]
}
node_idle() { [[ $(node_state) == IDLE ]]; }
munge_up() { timeout 10 munge -S "$SOCKET" -n </dev/null | timeout 10 unmunge -S "$SOCKET" >/dev/null; }
ctld_up() { ours "$DIR/slurmctld.pid" >/dev/null && timeout 10 scontrol ping | grep -q UP; }
daemons_up() {
  ours "$DIR/munge/munged.pid" >/dev/null && ours "$DIR/slurmctld.pid" >/dev/null &&
    ours "$DIR/slurmd.pid" >/dev/null
}

show_logs() {
  local f
  for f in "$DIR/munge/munged.log" "$DIR/slurmctld.log" "$DIR/slurmd.log"; do
    [[ -r $f ]] || continue
    echo "---- last lines of $f" >&2
    tail -15 "$f" >&2
  done
}

# The steps of `start`; each failure returns (set -e does not apply inside a `||`).
start_daemons() {
  mkdir -m 755 "$DIR" || return 1
  mkdir -m 755 "$DIR/munge" "$DIR/state" "$DIR/spool" || return 1
  chown munge:munge "$DIR/munge" || return 1
  local host
  host=$(write_conf) || return 1
  # (9>&-: the daemons must not inherit the lock.)
  # munged as the munge user (it insists the key belongs to whoever runs it), with the key the
  # package made and a socket of our own, so a system munged is never touched.
  runuser -u munge -- munged --socket="$SOCKET" --key-file=/etc/munge/munge.key \
    --pid-file="$DIR/munge/munged.pid" --log-file="$DIR/munge/munged.log" \
    --seed-file="$DIR/munge/munged.seed" </dev/null >/dev/null 2>&1 9>&- || return 1
  wait_for munged munge_up || return 1
  slurmctld -c -f "$CONF" </dev/null >"$DIR/slurmctld.out" 2>&1 9>&- || return 1
  wait_for slurmctld ctld_up || return 1
  env "$MARKER" slurmd -f "$CONF" </dev/null >"$DIR/slurmd.out" 2>&1 9>&- || return 1
  wait_for "node $host to be idle" node_idle || return 1
  say "node $host idle; SLURM_CONF=$CONF"
}

start_cluster() {
  install_packages
  if daemons_up && node_ready; then
    say "already running (SLURM_CONF=$CONF)"
    return 0
  fi
  [[ $(id -u) == 0 ]] || die "starting the daemons needs root"
  [[ -r /etc/munge/munge.key ]] || die "/etc/munge/munge.key is missing (the munge package creates it; \`mungekey --create\` makes one)"
  stop_cluster # a partial cluster of ours from before
  # munged runs as the munge user and refuses a socket it cannot reach.
  local up=${DIR%/*}
  while [[ -n $up ]]; do
    [[ $(($(stat -c %#a "$up") & 1)) == 1 ]] ||
      die "$up is not searchable by others (chmod o+x), and munged must reach its socket below it"
    up=${up%/*}
  done
  local p
  for p in "$PORT" "$((PORT + 1))"; do
    ! port_busy "$p" || die "port $p is in use (another Slurm?); choose others with REACH_SLURM_PORT"
  done
  local started=$SECONDS
  if ! start_daemons; then
    say "start failed; stopping what it started"
    show_logs
    stop_cluster
    exit 1
  fi
  say "started in $((SECONDS - started)) s"
}

status() {
  local d f rc=0
  for d in munged:munge/munged.pid slurmctld:slurmctld.pid slurmd:slurmd.pid; do
    f=$DIR/${d#*:}
    if pid=$(ours "$f"); then echo "${d%%:*}: running (pid $pid)"; else
      echo "${d%%:*}: not running"
      rc=1
    fi
  done
  if [[ $rc == 0 ]]; then
    echo "node: $(node_state)"
    node_ready || rc=1
    echo "SLURM_CONF=$CONF"
  fi
  return $rc
}

# One command at a time on a folder (a second `start` waits for the first).
lock() {
  exec 9>"$DIR.lock"
  flock -w "$((TIMEOUT * 3))" 9 || die "another local-cluster.sh holds $DIR.lock"
}

case ${1:-} in
start) lock && start_cluster ;;
stop) lock && stop_cluster ;;
status) status ;;
env) echo "export SLURM_CONF=$CONF" ;;
install) install_packages ;;
*) die "usage: $0 start|stop|status|env|install" ;;
esac
