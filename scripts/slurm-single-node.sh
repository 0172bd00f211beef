#!/usr/bin/env bash
# A throw-away single-node SLURM cluster on this machine, for trying the workflow's
# SLURM profile (profiles/slurm) without a real cluster. Everything lives in one
# state directory: munge key and socket, slurm.conf, spool, state, logs, pid files.
#
#   sudo scripts/slurm-single-node.sh start DIR   # install if needed, start, wait for the node
#   export SLURM_CONF=DIR/slurm.conf              # point sinfo/sbatch/squeue at it
#   sudo scripts/slurm-single-node.sh stop DIR    # cancel its jobs, stop its daemons
#
# One node (this host, its cores and memory from `slurmd -C`), one partition
# ("local", the default), no accounting database (so `sacct` does not work: use
# `--slurm-status-command squeue`, the profile's default). munged, slurmctld and
# slurmd run as root in the foreground under this script's control; their process
# ids are kept in DIR/pids and `stop` ends exactly those. A watchdog stops the
# cluster when the process given by SLURM_SINGLE_NODE_OWNER_PID exits (the test
# suite passes its own pid) or after SLURM_SINGLE_NODE_MAX_S seconds (default 3600),
# so a killed caller leaves no daemons behind.
#
# While it runs, /etc/slurm/slurm.conf is a link to DIR/slurm.conf (job steps read
# the default path); `start` refuses if that file exists already.
#
# Debian/Ubuntu packages slurm-wlm and munge are installed with apt-get when missing
# (needs root). Exit status 3: SLURM is not installed and cannot be installed here,
# or this host has a SLURM configuration of its own (the reason is printed); any
# other non-zero status is a real failure.
set -euo pipefail

usage() {
    echo "usage: $0 start|stop|status STATE_DIR" >&2
    exit 2
}
[ $# -eq 2 ] || usage
action="$1"
state="$(mkdir -p "$2" && cd "$2" && pwd)"
conf="$state/slurm.conf"
pids="$state/pids"
wait_s="${SLURM_SINGLE_NODE_WAIT_S:-60}"
default_conf=/etc/slurm/slurm.conf

log() { echo "slurm-single-node: $*" >&2; }

cannot_run() {
    log "cannot set up a single-node SLURM here: $*"
    exit 3
}

install_if_missing() {
    local missing=0 tool
    for tool in munged slurmctld slurmd sbatch squeue; do
        command -v "$tool" >/dev/null || missing=1
    done
    [ "$missing" -eq 0 ] && return 0
    [ "$(id -u)" -eq 0 ] || cannot_run "not root (run as root, or install slurm-wlm and munge)"
    command -v apt-get >/dev/null || cannot_run "no apt-get (install slurm-wlm and munge by hand)"
    log "installing slurm-wlm and munge with apt-get"
    export DEBIAN_FRONTEND=noninteractive
    timeout 600 apt-get update -qq >"$state/apt.log" 2>&1 ||
        cannot_run "apt-get update failed (see $state/apt.log)"
    timeout 900 apt-get install -y -qq --no-install-recommends slurm-wlm munge \
        >>"$state/apt.log" 2>&1 ||
        cannot_run "apt-get install slurm-wlm munge failed (see $state/apt.log)"
}

free_port() {
    # A TCP port nobody listens on, from a range away from common services.
    local used port
    used="$(ss -Htln 2>/dev/null | awk '{print $4}' | sed 's/.*://')"
    for _ in $(seq 200); do
        port=$((20000 + RANDOM % 20000))
        grep -qx "$port" <<<"$used" || { echo "$port"; return 0; }
    done
    log "no free TCP port found"
    return 1
}

# Start "$@" in the background (its own session, so a Ctrl-C of the caller does not
# reach it), record "name pid" in DIR/pids.
spawn() {
    local name="$1"
    shift
    setsid "$@" >"$state/log/$name.out" 2>&1 </dev/null &
    echo "$name $!" >>"$pids"
}

# True while process $1 runs. An exited daemon that its parent (here: init, which some
# containers' init does only every second or two) has not reaped yet is a zombie: done.
running() {
    kill -0 "$1" 2>/dev/null || return 1
    local stat
    stat="$(cat "/proc/$1/stat" 2>/dev/null)" || return 1
    stat="${stat##*) }"
    [ "${stat%% *}" != Z ]
}

stop_cluster() {
    [ -f "$pids" ] || return 0
    # Cancel whatever is still queued or running, so no job step outlives slurmd.
    if [ -f "$conf" ]; then
        SLURM_CONF="$conf" timeout 10 scancel --quiet --full --user="$(id -un)" 2>/dev/null || true
        for _ in $(seq 20); do
            [ -z "$(SLURM_CONF="$conf" timeout 5 squeue --noheader 2>/dev/null)" ] && break
            sleep 0.5
        done
    fi
    local name pid
    # Stop in reverse start order: the watchdog, slurmd, slurmctld, munged.
    tac "$pids" | while read -r name pid; do
        [ "$pid" = "$$" ] && continue # the watchdog, running this stop itself
        if [ "$name" = watchdog ]; then
            # its whole process group: bash acts on TERM only once its `sleep` is over
            kill -TERM -- "-$pid" 2>/dev/null || kill -TERM "$pid" 2>/dev/null || continue
        else
            kill -TERM "$pid" 2>/dev/null || continue
        fi
        for _ in $(seq 100); do
            running "$pid" || break
            sleep 0.1
        done
        if running "$pid"; then
            kill -KILL "$pid" 2>/dev/null && log "killed $name ($pid) after TERM did not stop it" || true
        fi
    done
    # Job step daemons (slurmstepd) detach from slurmd; end those of this cluster,
    # recognised by the SLURM_CONF they inherited.
    for env in /proc/[0-9]*/environ; do
        pid="${env#/proc/}"
        pid="${pid%/environ}"
        [ "$pid" = "$$" ] && continue
        if [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = slurmstepd ] &&
            tr '\0' '\n' <"$env" 2>/dev/null | grep -qx "SLURM_CONF=$conf"; then
            kill -KILL "$pid" 2>/dev/null || true
        fi
    done
    if [ "$(readlink "$default_conf" 2>/dev/null)" = "$conf" ]; then
        rm -f "$default_conf"
    fi
    rm -f "$pids"
}

start_cluster() {
    [ -f "$pids" ] && { log "already started (see $pids); stop it first"; exit 1; }
    install_if_missing
    [ "$(id -u)" -eq 0 ] || { log "run as root (slurmd must start jobs as any user)"; exit 1; }
    mkdir -p "$state"/{munge,munge-socket,ctld,spool,log}
    # Key private to root; the socket reachable by every user who submits jobs.
    chmod 700 "$state/munge"
    chmod 755 "$state/munge-socket"
    local host node ctld_port d_port
    host="$(hostname -s)"
    # This host's CPUs, sockets, cores, threads and memory, as slurmd sees them.
    node="$(slurmd -C 2>/dev/null | head -1)"
    [[ "$node" == NodeName=* ]] || { log "slurmd -C gave no node line: $node"; exit 1; }
    ctld_port="$(free_port)"
    d_port="$(free_port)"
    [ "$ctld_port" != "$d_port" ] || d_port=$((ctld_port + 1))

    dd if=/dev/urandom of="$state/munge/munge.key" bs=1024 count=1 status=none
    chmod 400 "$state/munge/munge.key"

    cat >"$conf" <<EOF
# Written by scripts/slurm-single-node.sh: one node, one partition, no accounting.
ClusterName=single$$
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$state/munge-socket/munge.socket
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
# No cgroups: works in containers and on hosts without a delegated cgroup tree.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
# Finished jobs stay visible to squeue for 5 min (status checks by squeue need this).
MinJobAge=300
SlurmdTimeout=60
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
    export SLURM_CONF="$conf"
    : >"$pids"
    # The job step inside each sbatch job (Snakemake's slurm-jobstep executor) runs
    # `srun` with every SLURM_* variable removed, SLURM_CONF too, so srun reads the
    # default path: link it to this cluster's file for as long as the cluster runs.
    if [ -L "$default_conf" ] && [ ! -e "$default_conf" ]; then
        rm -f "$default_conf" # left by a cluster that was killed hard
    fi
    if [ -e "$default_conf" ] || [ -L "$default_conf" ]; then
        rm -f "$pids"
        cannot_run "$default_conf exists (this host has a SLURM configuration of its own)"
    fi
    mkdir -p "$(dirname "$default_conf")"
    ln -s "$conf" "$default_conf"
    spawn munged munged --foreground --force --socket="$state/munge-socket/munge.socket" \
        --key-file="$state/munge/munge.key" --pid-file="$state/munge/munged.pid" \
        --log-file="$state/log/munged.log" --seed-file="$state/munge/munged.seed"
    for _ in $(seq 50); do
        [ -S "$state/munge-socket/munge.socket" ] && break
        sleep 0.1
    done
    [ -S "$state/munge-socket/munge.socket" ] || { log "munged did not start (see $state/log)"; stop_cluster; exit 1; }
    spawn slurmctld slurmctld -D -f "$conf"
    spawn slurmd slurmd -D -f "$conf" -N "$host"
    # Watchdog: stop everything when the owner exits or the lifetime is over.
    local owner="${SLURM_SINGLE_NODE_OWNER_PID:-}" max_s="${SLURM_SINGLE_NODE_MAX_S:-3600}"
    setsid bash -c '
        end=$((SECONDS + $3))
        while [ $SECONDS -lt $end ]; do
            [ -n "$2" ] && ! kill -0 "$2" 2>/dev/null && break
            [ -f "$4/pids" ] || exit 0
            sleep 2
        done
        exec "$1" stop "$4"' watchdog "$(readlink -f "$0")" "$owner" "$max_s" "$state" \
        >"$state/log/watchdog.out" 2>&1 </dev/null &
    echo "watchdog $!" >>"$pids"

    local t0=$SECONDS out=""
    while [ $((SECONDS - t0)) -lt "$wait_s" ]; do
        out="$(timeout 5 sinfo --noheader --format=%T 2>/dev/null || true)"
        [ "$out" = idle ] && break
        sleep 1
    done
    if [ "$out" != idle ]; then
        log "node not idle after ${wait_s}s (state: '${out}'); logs:"
        tail -n 20 "$state"/log/*.log >&2 || true
        stop_cluster
        exit 1
    fi
    log "node $host idle in partition 'local' after $((SECONDS - t0)) s; SLURM_CONF=$conf"
    echo "export SLURM_CONF=$conf"
}

case "$action" in
start) start_cluster ;;
stop) stop_cluster ;;
status) SLURM_CONF="$conf" sinfo ;;
*) usage ;;
esac
