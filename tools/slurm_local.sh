#!/usr/bin/env bash
# A private single-node Slurm cluster for tests and trials, run as root on this machine.
#
#   tools/slurm_local.sh start  STATE_DIR   write slurm.conf + a munge key under STATE_DIR, start
#                                           munged, slurmctld and slurmd, wait until the node is idle
#   tools/slurm_local.sh status STATE_DIR   the daemons' pids and what sinfo says
#   tools/slurm_local.sh stop   STATE_DIR   cancel the private cluster's jobs, then stop exactly the
#                                           daemons `start` started (by their pid files under STATE_DIR)
#
# Everything lives under STATE_DIR: slurm.conf, the munge key and socket, state, spool, pid and
# log files. Nothing under /etc is touched and a system munged/slurmctld, if any, is left alone.
# Clients find the cluster through SLURM_CONF=STATE_DIR/slurm.conf (`start` prints the line).
# Environment: SLURM_LOCAL_TIMEOUT (seconds to wait for an idle node, default 60),
# SLURM_LOCAL_PORT (slurmctld port, default 6817; slurmd uses the next one).
set -euo pipefail

usage() {
    echo "usage: $0 start|stop|status STATE_DIR" >&2
    exit 2
}
[ $# -eq 2 ] || usage
verb=$1
[ -n "$2" ] || usage
mkdir -p "$2"
state=$(cd "$2" && pwd)
conf=$state/slurm.conf
timeout=${SLURM_LOCAL_TIMEOUT:-60}
port=${SLURM_LOCAL_PORT:-6817}
export SLURM_CONF=$conf

say() { echo "slurm_local: $*"; }
die() {
    echo "slurm_local: $*" >&2
    exit 1
}

# The pid recorded in a pid file, when that process is still alive.
live_pid() {
    local file=$1 pid
    [ -s "$file" ] || return 1
    pid=$(tr -dc '0-9' <"$file")
    [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null && echo "$pid"
}

# Stops the process of one pid file: SIGTERM, then SIGKILL after 10 s.
stop_pid_file() {
    local name=$1 file=$2 pid i
    if ! pid=$(live_pid "$file"); then
        rm -f "$file"
        return 0
    fi
    kill -TERM "$pid" 2>/dev/null || true
    for i in $(seq 100); do
        kill -0 "$pid" 2>/dev/null || break
        sleep 0.1
    done
    if kill -0 "$pid" 2>/dev/null; then
        say "$name (pid $pid) ignored SIGTERM, sending SIGKILL"
        kill -KILL "$pid" 2>/dev/null || true
    fi
    rm -f "$file"
    say "stopped $name (pid $pid)"
}

write_conf() {
    local host cpus mem_mib
    host=$(hostname -s)
    cpus=$(nproc)
    mem_mib=$(($(awk '/^MemTotal:/ {print $2}' /proc/meminfo) / 1024 - 2048))
    [ "$mem_mib" -ge 512 ] || mem_mib=512
    mkdir -p "$state/ctld" "$state/spool" "$state/log" "$state/munge"
    cat >"$conf" <<EOF
# Written by tools/slurm_local.sh: a private single-node cluster under $state.
ClusterName=local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$state/munge/munge.socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
ReturnToService=2
MpiDefault=none
MailProg=/bin/true
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$state/log/jobcomp.txt
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mib State=UNKNOWN
PartitionName=main Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
    echo "$host" >"$state/host"
}

start() {
    for tool in munged slurmctld slurmd sinfo; do
        command -v "$tool" >/dev/null || die "$tool not found: install slurm-wlm and munge (tools/setup.sh)"
    done
    [ "$(id -u)" -eq 0 ] || die "must run as root (slurmd runs jobs as their users)"
    if live_pid "$state/slurmctld.pid" >/dev/null || live_pid "$state/slurmd.pid" >/dev/null ||
        live_pid "$state/munged.pid" >/dev/null; then
        die "a cluster is already running under $state (stop it first)"
    fi
    write_conf
    local host
    host=$(cat "$state/host")

    # munge: a private key (mode 400, owned by the user munged runs as) and socket.
    chmod 700 "$state/munge"
    if [ ! -s "$state/munge/munge.key" ]; then
        head -c 1024 /dev/urandom >"$state/munge/munge.key"
    fi
    chmod 400 "$state/munge/munge.key"
    munged --force --key-file="$state/munge/munge.key" --socket="$state/munge/munge.socket" \
        --pid-file="$state/munged.pid" --log-file="$state/log/munged.log" \
        --seed-file="$state/munge/munged.seed" ||
        die "munged failed to start (see $state/log/munged.log)"
    say "started munged (pid $(cat "$state/munged.pid"))"

    slurmctld -f "$conf" -c || die "slurmctld failed to start (see $state/log/slurmctld.log)"
    local i
    for i in $(seq 50); do
        live_pid "$state/slurmctld.pid" >/dev/null && break
        sleep 0.1
    done
    live_pid "$state/slurmctld.pid" >/dev/null || die "slurmctld exited (see $state/log/slurmctld.log)"
    say "started slurmctld (pid $(cat "$state/slurmctld.pid"))"

    slurmd -f "$conf" || die "slurmd failed to start (see $state/log/slurmd.log)"
    for i in $(seq 50); do
        live_pid "$state/slurmd.pid" >/dev/null && break
        sleep 0.1
    done
    live_pid "$state/slurmd.pid" >/dev/null || die "slurmd exited (see $state/log/slurmd.log)"
    say "started slurmd (pid $(cat "$state/slurmd.pid"))"

    local deadline=$((SECONDS + timeout)) node_state=""
    while [ $SECONDS -lt $deadline ]; do
        node_state=$(sinfo -h -n "$host" -o %t 2>/dev/null || true)
        [ "$node_state" = idle ] && break
        sleep 0.5
    done
    if [ "$node_state" != idle ]; then
        echo "slurm_local: node $host is '${node_state:-not reported}' after ${timeout}s, not idle;" \
            "logs in $state/log" >&2
        stop
        exit 1
    fi
    say "node $host idle ($(nproc) CPUs); use: export SLURM_CONF=$conf"
}

stop() {
    if live_pid "$state/slurmctld.pid" >/dev/null && command -v squeue >/dev/null; then
        local jobs
        jobs=$(squeue -h -o %A 2>/dev/null | sort -u | tr '\n' ' ' || true)
        if [ -n "${jobs// /}" ]; then
            # shellcheck disable=SC2086
            scancel $jobs 2>/dev/null || true
            say "cancelled jobs $jobs"
            sleep 1
        fi
    fi
    stop_pid_file slurmd "$state/slurmd.pid"
    stop_pid_file slurmctld "$state/slurmctld.pid"
    stop_pid_file munged "$state/munged.pid"
}

status() {
    local name pid running=0
    for name in munged slurmctld slurmd; do
        if pid=$(live_pid "$state/$name.pid"); then
            echo "$name: running (pid $pid)"
            running=$((running + 1))
        else
            echo "$name: not running"
        fi
    done
    if [ $running -gt 0 ] && [ -f "$conf" ]; then
        sinfo 2>&1 || true
    fi
    [ $running -eq 3 ]
}

case "$verb" in
start) start ;;
stop) stop ;;
status) status ;;
*) usage ;;
esac
