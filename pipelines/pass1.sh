#!/usr/bin/env bash
# Pass 1, one sample: load it to EPS, writing its curve and keeping checkpoints in
# RUN/ckpt (listed in RUN/ckpt/index.txt) for the windows of pass 2. Checkpoints
# are kept every KEEP_EVERY up to KEEP_UNTIL (where the stages lie, so that a
# window re-runs little), then every CKPT_EVERY; the two legs are one run, the
# second resumed from the first's checkpoint (resume is exact, so the curve is
# the same as one uninterrupted run's).
#
# A run that was stopped (SIGTERM or SIGINT: scancel, a Slurm time limit or
# preemption, Ctrl-C; gran-biaxial then writes RUN/last.ckpt) or killed (the last
# rolling checkpoint stays) is resumed from RUN/last.ckpt the next time, when
# RUN/run.key shows it was started with the same arguments on the same sample;
# resume is exact, so the curve and the kept checkpoints' states are those of one
# uninterrupted run (only an extra kept checkpoint at the stop may be listed).
# Otherwise RUN is emptied and the run starts from the sample.
# usage: pass1.sh BIN SAMPLE RUN EPS CURVE_EVERY CKPT_EVERY KEEP_UNTIL KEEP_EVERY THREADS [DEM OPTION]...
#   (KEEP_UNTIL and KEEP_EVERY may be empty: one leg, a checkpoint every CKPT_EVERY)
set -euo pipefail
bin=$1 sample=$2 run=$3 eps=$4 curve_every=$5 ckpt_every=$6 keep_until=$7 keep_every=$8 threads=$9
shift 9
# Each gran-biaxial runs in the background and this script waits for it: a SIGTERM or
# SIGINT that reaches this script alone (make, srun or a batch script passing it on)
# is passed to gran-biaxial, and the script ends only once its checkpoint is written.
child=
trap '[ -z "$child" ] || kill -TERM "$child" 2> /dev/null || true' TERM INT
biaxial() {
    "$bin/gran-biaxial" "$@" & child=$!
    local rc
    while :; do
        wait "$child" && rc=0 || rc=$?
        kill -0 "$child" 2> /dev/null || break   # a signal interrupted the wait, not the run
    done
    wait "$child" && rc=0 || rc=$?
    child=
    return "$rc"
}
# What the run's states depend on (threads do not change results, so they are left out).
key="pass1 v1 eps $eps curve_every $curve_every ckpt_every $ckpt_every keep $keep_until $keep_every dem $* sample $(cksum < "$sample")"
# One run per RUN at a time: scales that share pass 1 (a study's variants) may ask for
# the same run from two makes at once, and two writers in one RUN corrupt it. The
# second waits here, then finds the run done (RUN/done.key) and leaves it alone.
mkdir -p "$(dirname "$run")"
exec 9> "$run.lock"
flock 9
if [ -f "$run/done.key" ] && [ "$(cat "$run/done.key")" = "$key" ] && [ -f "$run/curve.txt" ] &&
   [ "$run/curve.txt" -nt "$sample" ]; then
    echo "pass1.sh: $run: done meanwhile by another make" >&2
    exit 0
fi
rm -f "$run/done.key"
if [ -f "$run/last.ckpt" ] && [ -f "$run/run.key" ] && [ "$(cat "$run/run.key")" = "$key" ]; then
    echo "pass1.sh: $run: resuming the stopped run from $run/last.ckpt" >&2
    resume=1
else
    rm -rf "$run" && mkdir -p "$run/ckpt"
    echo "$key" > "$run/run.key"
    resume=0
fi
common=(--curve-every "$curve_every" --checkpoint "$run/last.ckpt" --keep-checkpoints "$run/ckpt"
        --threads "$threads" -q)
if [ "$resume" = 1 ]; then
    # Both legs from the checkpoint (physics options come from it): a leg the checkpoint
    # is already past ends at once, on the same state.
    if [ -n "$keep_until" ] && awk -v a="$keep_until" -v b="$eps" 'BEGIN { exit !(a < b) }'; then
        biaxial --resume "$run/last.ckpt" --until "$keep_until" --curve "$run/curve-leg1.txt" \
            --checkpoint-every "$keep_every" "${common[@]}"
        rm -f "$run/curve-leg1.txt"
    fi
    biaxial --resume "$run/last.ckpt" --until "$eps" --curve "$run/curve.txt" \
        --checkpoint-every "$ckpt_every" "${common[@]}"
elif [ -n "$keep_until" ] && awk -v a="$keep_until" -v b="$eps" 'BEGIN { exit !(a < b) }'; then
    biaxial "$sample" --until "$keep_until" --curve "$run/curve-leg1.txt" \
        --checkpoint-every "$keep_every" "${common[@]}" "$@"
    rm -f "$run/curve-leg1.txt"
    biaxial --resume "$run/last.ckpt" --until "$eps" --curve "$run/curve.txt" \
        --checkpoint-every "$ckpt_every" "${common[@]}"
else
    biaxial "$sample" --until "$eps" --curve "$run/curve.txt" \
        --checkpoint-every "$ckpt_every" "${common[@]}" "$@"
fi
echo "$key" > "$run/done.key"
