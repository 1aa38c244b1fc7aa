#!/usr/bin/env bash
# One job (or one job-array task) of scripts/slurm-study.sh: make one target of the
# study, or the final goal. Not meant to be run by hand.
#
# usage: slurm-task.sh [--requeue] LIST SHARED LOCK -- MAKE-COMMAND...
#   LIST    a file of targets, one task a line: the array task makes the targets of
#           line SLURM_ARRAY_TASK_ID + 1 (LIST '-': MAKE-COMMAND alone, the final job)
#   SHARED  a file of targets every task needs first (the stages), made under
#           flock LOCK so that parallel tasks do not write them together ('-': none)
#
# Stopping: Slurm signals every process of the job on scancel, at the time limit and
# on preemption (SIGTERM, then SIGKILL after KillWait); slurm-study.sh also asks for
# SIGUSR1 to this shell alone shortly before the time limit (--signal=B:USR1@...).
# Either way the signal is passed on to every process below this one and the task
# waits for them: gran-biaxial writes its checkpoint (pipelines/pass1.sh waits for
# it), make removes what it had not finished, and the next make resumes from the
# checkpoint. With --requeue, the warning signal requeues the task after that, so
# it goes on from its checkpoint without a new submission.
set -uo pipefail
requeue=0
[ "${1:-}" = --requeue ] && { requeue=1; shift; }
[ $# -ge 5 ] && [ "$4" = -- ] || { echo "slurm-task.sh: usage: slurm-task.sh [--requeue] LIST SHARED LOCK -- MAKE-COMMAND..." >&2; exit 2; }
list=$1 shared=$2 lock=$3
shift 4
cmd=("$@")
target=()
if [ "$list" != - ]; then
    i=${SLURM_ARRAY_TASK_ID:-0}
    read -r -a target < <(sed -n "$((i + 1))p" "$list")
    [ ${#target[@]} -gt 0 ] || { echo "slurm-task.sh: $list has no line $((i + 1))" >&2; exit 2; }
fi
job=${SLURM_JOB_ID:-local}${SLURM_ARRAY_TASK_ID:+ (array task ${SLURM_ARRAY_JOB_ID:-}_${SLURM_ARRAY_TASK_ID})}
echo "slurm-task: job $job on $(hostname -s) at $(date '+%F %T'): ${target[*]:-${cmd[*]}}"
start=$(date +%s)

descendants() {
    local c
    for c in $(ps -o pid= --ppid "$1" 2> /dev/null); do
        echo "$c"
        descendants "$c"
    done
}
signalled=""
stop_work() {
    signalled=$1
    local p
    p=$(descendants $$)
    # shellcheck disable=SC2086 # a list of pids
    [ -z "$p" ] || kill -TERM $p 2> /dev/null || true
}
trap 'stop_work TERM' TERM
trap 'stop_work INT' INT
trap 'stop_work USR1' USR1

# run CMD...: in the background, waiting through the signals above until it ends.
run() {
    "$@" &
    local pid=$! rc
    while :; do
        wait "$pid" && rc=0 || rc=$?
        kill -0 "$pid" 2> /dev/null || break
    done
    wait "$pid" && rc=0 || rc=$?
    return "$rc"
}

rc=0
if [ "$shared" != - ] && [ -s "$shared" ]; then
    mapfile -t pre < "$shared"
    run flock "$lock" "${cmd[@]}" "${pre[@]}" || rc=$?
fi
[ "$rc" != 0 ] || [ -n "$signalled" ] || run "${cmd[@]}" "${target[@]}" || rc=$?
[ -z "$signalled" ] || [ "$rc" != 0 ] || rc=1
echo "slurm-task: job $job ended after $(($(date +%s) - start)) s: exit $rc${signalled:+ (stopped by SIG$signalled)}"
if [ "$signalled" = USR1 ] && [ "$requeue" = 1 ] && [ -n "${SLURM_JOB_ID:-}" ]; then
    echo "slurm-task: near the time limit: requeueing job $SLURM_JOB_ID, which resumes from its checkpoint"
    scontrol requeue "$SLURM_JOB_ID"
fi
exit "$rc"
