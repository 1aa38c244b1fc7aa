#!/usr/bin/env bash
# Pass 1, one sample: load it to EPS, writing its curve and keeping checkpoints in
# RUN/ckpt (listed in RUN/ckpt/index.txt) for the windows of pass 2. Checkpoints
# are kept every KEEP_EVERY up to KEEP_UNTIL (where the stages lie, so that a
# window re-runs little), then every CKPT_EVERY; the two legs are one run, the
# second resumed from the first's checkpoint (resume is exact, so the curve is
# the same as one uninterrupted run's).
# usage: pass1.sh BIN SAMPLE RUN EPS CURVE_EVERY CKPT_EVERY KEEP_UNTIL KEEP_EVERY THREADS [DEM OPTION]...
#   (KEEP_UNTIL and KEEP_EVERY may be empty: one leg, a checkpoint every CKPT_EVERY)
set -euo pipefail
bin=$1 sample=$2 run=$3 eps=$4 curve_every=$5 ckpt_every=$6 keep_until=$7 keep_every=$8 threads=$9
shift 9
common=(--curve-every "$curve_every" --checkpoint "$run/last.ckpt" --keep-checkpoints "$run/ckpt"
        --threads "$threads" -q)
if [ -n "$keep_until" ] && awk -v a="$keep_until" -v b="$eps" 'BEGIN { exit !(a < b) }'; then
    "$bin/gran-biaxial" "$sample" --until "$keep_until" --curve "$run/curve-leg1.txt" \
        --checkpoint-every "$keep_every" "${common[@]}" "$@"
    rm -f "$run/curve-leg1.txt"
    "$bin/gran-biaxial" --resume "$run/last.ckpt" --until "$eps" --curve "$run/curve.txt" \
        --checkpoint-every "$ckpt_every" "${common[@]}"
else
    "$bin/gran-biaxial" "$sample" --until "$eps" --curve "$run/curve.txt" \
        --checkpoint-every "$ckpt_every" "${common[@]}" "$@"
fi
