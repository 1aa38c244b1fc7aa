#!/usr/bin/env bash
# A private single-node Slurm on this machine, for tests and for trying the cluster
# routes on a workstation (Debian's slurmctld, slurmd, slurm-client and munge:
# make deps-slurm). Nothing system-wide is touched: the configuration, the munge key
# and socket, the state, the logs and the pid files all live in DIR.
#
#   scripts/slurm-local.sh start DIR   write DIR/slurm.conf, start munged, slurmctld, slurmd
#                                      (each in the foreground of a background job), wait
#                                      until the node is idle; prints the line to eval:
#                                      export SLURM_CONF=DIR/slurm.conf
#   scripts/slurm-local.sh stop DIR    scancel every job, wait for them, stop the daemons
#                                      (by the pids recorded at start), never by name
#
# Facts this relies on (no systemd here): the daemons run with -D from a private
# configuration and state folder; munged refuses a socket folder that others cannot
# enter (so mode 0711); SelectTypeParameters=CR_Core, or each job takes the node's
# whole memory and jobs run one at a time; the state folder is wiped before each
# start, or slurmctld revives dead jobs; NodeName must be `hostname -s` (NodeAddr
# 127.0.0.1); scancel before stopping the daemons, or job steps are orphaned.
# Root is needed (slurmd runs jobs as their users).
set -euo pipefail
die() { echo "slurm-local: $*" >&2; exit 1; }
[ $# = 2 ] || die "usage: slurm-local.sh start|stop DIR"
cmd=$1 d=$2
mkdir -p "$d"
d=$(cd "$d" && pwd)
conf=$d/slurm.conf
export SLURM_CONF=$conf

# A TCP port nobody listens on (ss from iproute2; /proc/net/tcp as the fallback).
free_port() {
    local p
    for _ in $(seq 50); do
        p=$((20000 + RANDOM % 20000))
        if command -v ss > /dev/null; then
            ss -Hltn "sport = :$p" 2> /dev/null | grep -q . || { echo "$p"; return; }
        else
            grep -qi ":$(printf '%04X' "$p") " /proc/net/tcp /proc/net/tcp6 2> /dev/null || { echo "$p"; return; }
        fi
    done
    die "no free TCP port found"
}

alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2> /dev/null; }

# stop_pid FILE NAME: TERM, then KILL after 10 s, by the recorded pid only.
stop_pid() {
    local f=$1 name=$2 pid
    [ -f "$f" ] || return 0
    pid=$(cat "$f")
    if kill -0 "$pid" 2> /dev/null; then
        kill -TERM "$pid" 2> /dev/null || true
        for _ in $(seq 100); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
        if kill -0 "$pid" 2> /dev/null; then
            echo "slurm-local: $name (pid $pid) ignored TERM for 10 s: KILL" >&2
            kill -KILL "$pid" 2> /dev/null || true
        fi
    fi
    rm -f "$f"
}

stop() {
    [ -f "$conf" ] || return 0
    if alive "$d/run/slurmctld.pid"; then
        # Jobs first: their steps would outlive slurmd otherwise.
        scancel --quiet --full --user "$(id -un)" 2> /dev/null || true
        for _ in $(seq 100); do
            [ -z "$(squeue -h -o %i 2> /dev/null)" ] && break
            sleep 0.2
        done
        [ -z "$(squeue -h -o %i 2> /dev/null)" ] || echo "slurm-local: jobs still listed after 20 s: $(squeue -h -o '%i %T' | paste -sd' ')" >&2
    fi
    stop_pid "$d/run/slurmd.pid" slurmd
    stop_pid "$d/run/slurmctld.pid" slurmctld
    stop_pid "$d/run/munged.pid" munged
}

start() {
    local host me uid
    host=$(hostname -s) me=$(id -un) uid=$(id -u)
    [ "$uid" = 0 ] || die "needs root (slurmd starts jobs as their users)"
    for t in munged mungekey slurmctld slurmd sbatch srun squeue scancel scontrol sinfo; do
        command -v "$t" > /dev/null || [ -x "/usr/sbin/$t" ] || die "$t not found: run 'make deps-slurm'"
    done
    export PATH=$PATH:/usr/sbin
    # A previous instance in the same folder: stop it, then wipe its state.
    stop
    rm -rf "$d/state" "$d/run" "$d/log" "$d/munge"
    mkdir -p "$d/state/ctld" "$d/state/d" "$d/run" "$d/log" "$d/munge"
    chmod 0711 "$d" "$d/munge"   # munged refuses a socket folder that others cannot enter
    chmod 0700 "$d/state"
    mungekey --create --keyfile "$d/munge/munge.key" --force 2> /dev/null ||
        { dd if=/dev/urandom of="$d/munge/munge.key" bs=1024 count=1 status=none; }
    chmod 0400 "$d/munge/munge.key"
    local ctld_port d_port node
    ctld_port=$(free_port) d_port=$(free_port)
    [ "$ctld_port" != "$d_port" ] || d_port=$((ctld_port + 1))
    # The node as slurmd sees it (CPUs, sockets, cores, memory), at 127.0.0.1.
    node=$(slurmd -C 2> /dev/null | awk 'NR == 1' || true)
    [ -n "$node" ] || node="NodeName=$host CPUs=$(nproc)"
    node=$(echo "$node" | sed "s/^NodeName=[^ ]*/NodeName=$host NodeAddr=127.0.0.1/")
    cat > "$conf" << EOF
# A private single-node Slurm (scripts/slurm-local.sh); everything under $d.
ClusterName=granlocal
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=$me
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$d/munge/munge.socket
StateSaveLocation=$d/state/ctld
SlurmdSpoolDir=$d/state/d
SlurmctldPidFile=$d/run/slurmctld.pid.daemon
SlurmdPidFile=$d/run/slurmd.pid.daemon
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
PlugStackConfig=$d/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
ReturnToService=2
KillWait=10
MinJobAge=600
InactiveLimit=0
$node State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF
    : > "$d/plugstack.conf"
    munged --foreground --force --socket "$d/munge/munge.socket" --key-file "$d/munge/munge.key" \
        --pid-file "$d/run/munged.pid.daemon" --seed-file "$d/munge/seed" --log-file "$d/log/munged.log" \
        > "$d/log/munged.out" 2>&1 &
    echo $! > "$d/run/munged.pid"
    for _ in $(seq 100); do [ -S "$d/munge/munge.socket" ] && break; alive "$d/run/munged.pid" || break; sleep 0.05; done
    [ -S "$d/munge/munge.socket" ] || { cat "$d/log/munged.out" "$d/log/munged.log" >&2 2> /dev/null; stop; die "munged did not start"; }
    slurmctld -D -c -f "$conf" > "$d/log/slurmctld.out" 2>&1 &
    echo $! > "$d/run/slurmctld.pid"
    for _ in $(seq 100); do scontrol ping 2> /dev/null | grep -q "is UP" && break; alive "$d/run/slurmctld.pid" || break; sleep 0.1; done
    scontrol ping 2> /dev/null | grep -q "is UP" || { tail -20 "$d/log/slurmctld.log" "$d/log/slurmctld.out" >&2; stop; die "slurmctld did not start"; }
    slurmd -D -f "$conf" > "$d/log/slurmd.out" 2>&1 &
    echo $! > "$d/run/slurmd.pid"
    local state=""
    for _ in $(seq 150); do
        state=$(sinfo -h -n "$host" -o %t 2> /dev/null || true)
        case $state in idle*) break ;; esac
        alive "$d/run/slurmd.pid" || break
        sleep 0.1
    done
    case $state in idle*) ;; *) tail -20 "$d/log/slurmd.log" "$d/log/slurmd.out" >&2; stop; die "the node did not come up (state '$state')" ;; esac
    echo "export SLURM_CONF=$conf"
}

case $cmd in
start) start ;;
stop) stop ;;
*) die "usage: slurm-local.sh start|stop DIR" ;;
esac
