#!/usr/bin/env bash
# slurm-local.sh start|stop|status
#
# Runs a real single-node Slurm (Debian 12: slurmctld, slurmd, slurm-client,
# munge; Slurm 22.05) on this machine, so the tests of
# `goalbench sweep run --executor slurm` (sbatch arrays, squeue/scontrol for
# status, scancel, requeue) talk to a real scheduler, not a mock.
#
#   start   installs the packages if missing (apt-get, as root or via sudo),
#           starts a private munged, slurmctld and slurmd, waits (60 s) until
#           sinfo shows the node idle and prints ONE line to source:
#             export SLURM_CONF=$STATE/slurm.conf
#           (also written to $STATE/env). Idempotent: if it is already up it
#           only prints that line.
#   stop    cancels all jobs, stops slurmd, slurmctld and munged started by
#           this script (pids in $STATE) and any job step left behind.
#   status  prints sinfo and squeue (exit 3 if not running).
#
# State folder: $GOALBENCH_SLURM_DIR, default ${TMPDIR:-/tmp}/goalbench-slurm.
# Everything (munge key/socket, slurm.conf, spool, state, logs, pids) lives
# there; nothing in /etc, /run or /var is used, so a system munge/Slurm is not
# touched. Each start begins with an empty queue (slurmctld -c); the previous
# session's jobcomp.txt is kept as jobcomp.txt.prev.
# Ports: GOALBENCH_SLURM_PORT (slurmctld, default 6817) and that +1 (slurmd).
#
# What a caller should use for job state and exit code (no slurmdbd here;
# all of this was checked on Slurm 22.05.8):
#   - plain sacct does NOT work: with accounting_storage/none it prints
#     "Slurm accounting storage is disabled" and exits 1.
#   - sacct -c (--completion) reads the jobcomp file instead and works:
#       sacct -c -j RAWID -P -n -o jobid,state,exitcode 2>/dev/null
#     but it only knows raw job ids (an array task shows as its raw id, not
#     ARRAY_TASK), prints "Unknown type ArrayJobId" errors on stderr for
#     array tasks (harmless, exit 0), lists one row per completion event
#     (a requeue adds a row with state PENDING) and has no running jobs.
#     Its ExitCode for TIMEOUT/CANCELLED is 0:0; scontrol says 0:15.
#   - squeue -h -t all -j ID -o '%i %A %T %r': state of pending/running jobs
#     and of finished ones still held by slurmctld (MinJobAge: 1 h);
#     %i is ARRAY_TASK, %A the raw id.
#   - scontrol -o show job ID (or ARRAY_TASK): JobState=, ExitCode=code:signal,
#     Restarts= (the one source with correct exit codes for every state).
#   - $STATE/jobcomp.txt (jobcomp/filetxt): one line per completion event with
#     JobId= JobState= ArrayJobId= ArrayTaskId= ExitCode=; kept until the
#     next start, unlike slurmctld's memory. Take the last line per job.
# Other things seen here that a caller must know:
#   - scancel RAWID of an array task is silently refused (exit 0, slurmctld
#     logs "invalid JobId"); scancel ARRAYID_TASK or ARRAYID works. scontrol
#     requeue RAWID does work.
#   - scontrol requeue works on RUNNING and on finished (COMPLETED, FAILED,
#     TIMEOUT, CANCELLED) batch jobs; the job then waits cred_expire (10 s)
#     in PENDING/BeginTime and runs again with SLURM_RESTART_COUNT set.
#   - --time limits are enforced by a 30 s sweep: a --time=0:01 (1 min) job
#     turns TIMEOUT 60-90 s after it starts.
#
# Needs root: slurmd has to start job steps as the submitting user, and
# SlurmUser=root keeps the rig free of a separate slurm account.
set -euo pipefail

PKGS=(slurmctld slurmd slurm-client munge)
STATE=${GOALBENCH_SLURM_DIR:-${TMPDIR:-/tmp}/goalbench-slurm}
CONF=$STATE/slurm.conf
MUNGE_DIR=$STATE/munge
MUNGE_SOCK=$MUNGE_DIR/munge.socket.2
PORT=${GOALBENCH_SLURM_PORT:-6817}
HOST=$(hostname -s)
START_TIMEOUT=60

log() { echo "slurm-local: $*" >&2; }
die() { echo "slurm-local: error: $*" >&2; exit 1; }

usage() {
  echo "usage: $0 start|stop|status   (state folder: $STATE)" >&2
  exit 2
}

need_root() {
  [[ $EUID -eq 0 ]] && return 0
  command -v sudo >/dev/null ||
    die "must run as root (slurmd starts jobs as their user) and sudo is not installed"
  exec sudo GOALBENCH_SLURM_DIR="$STATE" GOALBENCH_SLURM_PORT="$PORT" "$0" "$@"
}

install_packages() {
  local missing=()
  command -v slurmctld >/dev/null || missing+=(slurmctld)
  command -v slurmd >/dev/null || missing+=(slurmd)
  command -v sbatch >/dev/null || missing+=(slurm-client)
  { command -v munged && command -v mungekey; } >/dev/null || missing+=(munge)
  [[ ${#missing[@]} -eq 0 ]] && return 0
  log "installing ${PKGS[*]} (missing: ${missing[*]})"
  # The package scripts try to start the system services; policy-rc.d usually
  # refuses in containers, and we never use those services anyway.
  if ! DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${PKGS[@]}" >&2; then
    log "apt-get install failed; running apt-get update and retrying"
    apt-get update >&2 || die "apt-get update failed"
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${PKGS[@]}" >&2 ||
      die "apt-get install ${PKGS[*]} failed"
  fi
}

# pid_alive NAME: true if $STATE/NAME.pid names a live process.
pid_alive() {
  local f=$STATE/$1.pid pid
  [[ -s $f ]] || return 1
  pid=$(<"$f")
  [[ $pid =~ ^[0-9]+$ ]] && kill -0 "$pid" 2>/dev/null
}

node_state() { sinfo -h -N -n "$HOST" -o %t 2>/dev/null | head -n1; }

# Epoch seconds at which the running slurmd registered (0 if unknown):
# after a restart slurmctld reports the saved node state (idle) before the
# new slurmd has registered, so "idle" alone is not proof it is up.
slurmd_start_time() {
  local t
  t=$(scontrol show node "$HOST" 2>/dev/null | grep -o 'SlurmdStartTime=[^ ]*' | cut -d= -f2)
  [[ -n $t && $t != None ]] && date -d "$t" +%s 2>/dev/null || echo 0
}

show_logs() {
  local f
  for f in "$MUNGE_DIR"/munged.log "$STATE"/log/slurmctld.log "$STATE"/log/slurmd.log; do
    [[ -s $f ]] || continue
    echo "---- last lines of $f" >&2
    tail -n 15 "$f" >&2
  done
}

start_munge() {
  if pid_alive munged && munge -n -S "$MUNGE_SOCK" </dev/null | unmunge -S "$MUNGE_SOCK" >/dev/null 2>&1; then
    return 0
  fi
  # A unix socket path is limited to 107 bytes.
  (( ${#MUNGE_SOCK} < 108 )) || die "munge socket path too long (${#MUNGE_SOCK} > 107): $MUNGE_SOCK; set a shorter GOALBENCH_SLURM_DIR"
  local as=() force=()
  # munged refuses to run as root by default; run it as the munge user that
  # the package creates, with its own key, socket, pid, log and seed files in
  # $MUNGE_DIR (munged wants that folder searchable by all, writable only by
  # it, and the key readable only by it).
  if id munge >/dev/null 2>&1; then
    as=(runuser -u munge --)
    install -d -o munge -g munge -m 0755 "$MUNGE_DIR"
  else
    force=(--force)
    install -d -m 0755 "$MUNGE_DIR"
  fi
  if [[ ! -s $MUNGE_DIR/munge.key ]]; then
    "${as[@]}" mungekey -c -k "$MUNGE_DIR/munge.key" || die "mungekey -c -k $MUNGE_DIR/munge.key failed"
  fi
  rm -f "$MUNGE_SOCK" "$MUNGE_SOCK.lock"
  "${as[@]}" munged "${force[@]}" --key-file="$MUNGE_DIR/munge.key" --socket="$MUNGE_SOCK" \
    --pid-file="$MUNGE_DIR/munged.pid" --log-file="$MUNGE_DIR/munged.log" \
    --seed-file="$MUNGE_DIR/munged.seed" || { show_logs; die "munged failed to start"; }
  ln -sf "$MUNGE_DIR/munged.pid" "$STATE/munged.pid"
  local i
  for ((i = 0; i < 50; i++)); do
    munge -n -S "$MUNGE_SOCK" </dev/null | unmunge -S "$MUNGE_SOCK" >/dev/null 2>&1 && return 0
    sleep 0.1
  done
  show_logs
  die "munged started but 'munge -n | unmunge' on $MUNGE_SOCK fails"
}

write_conf() {
  local cpus tmp
  cpus=$(nproc)
  tmp=$(mktemp "$STATE/slurm.conf.XXXXXX")
  cat >"$tmp" <<EOF
# Written by scripts/slurm-local.sh; regenerated on every start.
ClusterName=goalbench
SlurmctldHost=$HOST
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
# root runs everything: no separate slurm account needed for a test rig.
SlurmUser=root
SlurmdUser=root
# Private munge daemon (clients read this file too, so sbatch finds it).
# cred_expire is also how long a requeued job waits before it may start again
# (default 120 s); 10 s keeps requeue tests short.
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MUNGE_SOCK,cred_expire=10
# The main scheduler loop tests all pending jobs every sched_interval (default
# 60 s); a requeued job only becomes eligible later, so without this it would
# sit up to a minute more after its wait is over.
SchedulerParameters=sched_interval=2
# No mail on this rig (the default /bin/mail is not installed).
MailProg=/bin/true
# No cgroups: linuxproc tracks job processes by parent pid, task/none does no
# binding. Both work in containers without a writable cgroup hierarchy.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
SwitchType=switch/none
# Allocate by core so an array's tasks run side by side, one per core.
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
# A node that was DOWN (e.g. slurmd restarted) comes back by itself.
ReturnToService=2
# Jobs may be requeued (scontrol requeue, sbatch --requeue); they default to
# requeueable, and preemption (if ever configured) requeues instead of killing.
# Slurm never requeues a TIMEOUT job by itself: the caller requeues it with
# 'scontrol requeue ID' (that works on finished batch jobs too).
JobRequeue=1
PreemptMode=REQUEUE
PreemptType=preempt/partition_prio
# Keep finished jobs visible to squeue -t all / scontrol show job for 1 h.
MinJobAge=3600
# Short waits so cancel/timeout tests finish quickly: SIGTERM->SIGKILL after
# 5 s, no grace time over the limit.
KillWait=5
OverTimeLimit=0
# No slurmdbd: no accounting storage (sacct will not work), a text file of
# completed jobs instead.
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$STATE/jobcomp.txt
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/spool
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/log/slurmctld.log
SlurmdLogFile=$STATE/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
  mv "$tmp" "$CONF"
  chmod 0644 "$CONF"
}

cmd_start() {
  need_root start
  install_packages
  mkdir -p "$STATE"/{log,ctld,spool}
  chmod 0755 "$STATE"
  export SLURM_CONF=$CONF
  local line="export SLURM_CONF=$CONF"
  if pid_alive munged && pid_alive slurmctld && pid_alive slurmd && [[ -s $CONF ]]; then
    log "already running (state folder $STATE)"
    echo "$line" >"$STATE/env"
    echo "$line"
    return 0
  fi
  start_munge
  # Rewrite the config only while no Slurm daemon of ours runs.
  pid_alive slurmctld || pid_alive slurmd || write_conf
  if ! pid_alive slurmctld; then
    # -c: start with no jobs (stop cancels them anyway; a job recovered as
    # running from a crashed session would keep the node busy). The old
    # completion file is moved aside so jobcomp.txt holds this session only.
    [[ -s $STATE/jobcomp.txt ]] && mv -f "$STATE/jobcomp.txt" "$STATE/jobcomp.txt.prev"
    slurmctld -c -f "$CONF" || { show_logs; die "slurmctld failed to start (log: $STATE/log/slurmctld.log)"; }
  fi
  local started=0
  if ! pid_alive slurmd; then
    started=$(date +%s)
    slurmd -f "$CONF" || { show_logs; die "slurmd failed to start (log: $STATE/log/slurmd.log)"; }
  fi
  local t0=$SECONDS st='' up=0
  while ((SECONDS - t0 < START_TIMEOUT)); do
    st=$(node_state || true)
    if [[ $st == idle ]] && (($(slurmd_start_time) >= started)); then up=1; break; fi
    sleep 0.5
  done
  if ((up == 0)); then
    show_logs
    log "node $HOST not idle with a registered slurmd after ${START_TIMEOUT}s (sinfo state: '${st:-no answer}'); stopping"
    cmd_stop >&2 || true
    die "start failed; see the logs above (in $STATE/log)"
  fi
  echo "$line" >"$STATE/env"
  log "up: node $HOST idle, $(nproc) CPUs, state folder $STATE"
  echo "$line"
}

# stop_pid NAME: SIGTERM the process in $STATE/NAME.pid, SIGKILL after 10 s.
stop_pid() {
  local name=$1 pid i
  pid_alive "$name" || { rm -f "$STATE/$name.pid"; return 0; }
  pid=$(<"$STATE/$name.pid")
  kill -TERM "$pid" 2>/dev/null || true
  for ((i = 0; i < 100; i++)); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  if kill -0 "$pid" 2>/dev/null; then
    log "$name (pid $pid) ignored SIGTERM for 10 s; sending SIGKILL"
    kill -KILL "$pid" 2>/dev/null || true
    sleep 0.2
  fi
  rm -f "$STATE/$name.pid"
}

# Pids of slurmstepd processes started by our slurmd: they outlive slurmd and
# carry SLURM_CONF=$CONF in their environment (slurmd passes its own on).
our_stepds() {
  local p
  for p in /proc/[0-9]*; do
    [[ $(cat "$p/comm" 2>/dev/null) == slurmstepd ]] || continue
    tr '\0' '\n' <"$p/environ" 2>/dev/null | grep -qxF "SLURM_CONF=$CONF" && echo "${p#/proc/}"
  done
  return 0
}

# descendants PID...: all processes below the given ones.
descendants() {
  local table kids p k
  table=$(ps -e -o pid=,ppid=)
  for p in "$@"; do
    kids=$(awk -v p="$p" '$2 == p { print $1 }' <<<"$table")
    for k in $kids; do echo "$k"; descendants "$k"; done
  done
}

cmd_stop() {
  need_root stop
  [[ -d $STATE ]] || { log "nothing to stop (no state folder $STATE)"; return 0; }
  export SLURM_CONF=$CONF
  local i
  if pid_alive slurmctld; then
    # Cancel jobs first: with proctrack/linuxproc their steps outlive slurmd.
    # Cancel by array id (%F; the job id for non-array jobs): in 22.05.8
    # 'scancel RAWID' of an array task is refused ("invalid JobId") with exit
    # status 0, while 'scancel ARRAYID' cancels every task.
    if [[ -n $(squeue -h -o %i 2>/dev/null) ]]; then
      log "cancelling all jobs"
      squeue -h -o %F | sort -u | xargs -r scancel || true
      for ((i = 0; i < 40; i++)); do
        [[ -z $(squeue -h -t PENDING,RUNNING,SUSPENDED,COMPLETING,CONFIGURING -o %i 2>/dev/null) ]] && break
        sleep 0.25
      done
    fi
  fi
  stop_pid slurmd
  stop_pid slurmctld
  local left
  left=$(our_stepds)
  if [[ -n $left ]]; then
    log "killing leftover slurmstepd and their job processes: $left"
    # shellcheck disable=SC2046,SC2086 # pid lists, split on purpose
    kill -KILL $(descendants $left) $left 2>/dev/null || true
    sleep 0.2
  fi
  stop_pid munged
  rm -f "$MUNGE_SOCK" "$MUNGE_SOCK.lock"
  local still=()
  for n in munged slurmctld slurmd; do pid_alive "$n" && still+=("$n"); done
  [[ ${#still[@]} -eq 0 ]] || die "still running after stop: ${still[*]}"
  [[ -z $(our_stepds) ]] || die "slurmstepd still running after stop: $(our_stepds)"
  log "stopped (state kept in $STATE)"
}

cmd_status() {
  export SLURM_CONF=$CONF
  local n down=()
  for n in munged slurmctld slurmd; do pid_alive "$n" || down+=("$n"); done
  if [[ ${#down[@]} -gt 0 ]]; then
    echo "slurm-local: not running: ${down[*]} (state folder $STATE)"
    return 3
  fi
  echo "SLURM_CONF=$CONF"
  sinfo
  squeue
}

[[ $# -eq 1 ]] || usage
case $1 in
  start) cmd_start ;;
  stop) cmd_stop ;;
  status) cmd_status ;;
  *) usage ;;
esac
