#!/usr/bin/env bash
# Place the analysis stages relative to the measured eps_cv and eps_peak (pass 1):
# prints the makefile pipelines/figures.mk includes ($(P_O)/stages.mk), one line
# 'P_STAGE_NAME := eps1' per stage (%.6g); make writes each stage's file from it.
# usage: stages.sh PEAKS "DIV_DELTAS" "SHEAR_DELTAS" BIG_WINDOW ["BAND_DELTAS"] > stages.mk
#   d<D>: eps1 = eps_cv (1 - D)    s<D>: eps1 = eps_peak (1 - D)
#   b<D>: eps1 = eps_peak (1 - D), a stage of the band crossover (beside eps_cs)
#   cv, peak: the maxima themselves; p0 p1 p2: three successive windows of width
#   BIG_WINDOW centred on the peak, starting at eps_peak + (k - 1.5) BIG_WINDOW.
set -euo pipefail
peaks=$1 div_deltas=$2 shear_deltas=$3 big_w=$4 band_deltas=${5:-}
get() { awk -v k="$1" '$1 == k { print $2; found = 1 } END { exit !found }' "$peaks" ||
    { echo "stages.sh: $peaks: no '$1' row" >&2; exit 1; }; }
cv=$(get eps_cv) peak=$(get eps_peak)
put() { awk -v n="$1" -v x="$2" 'BEGIN { printf "P_STAGE_%s := %.6g\n", n, x }'; }
echo "# The stages of $peaks (pipelines/stages.sh): eps1 of each; made by make, re-read by it."
put cv "$cv"
put peak "$peak"
for d in $div_deltas; do put "d$d" "$(awk -v e="$cv" -v d="$d" 'BEGIN { print e * (1 - d) }')"; done
for d in $shear_deltas; do put "s$d" "$(awk -v e="$peak" -v d="$d" 'BEGIN { print e * (1 - d) }')"; done
for d in $band_deltas; do put "b$d" "$(awk -v e="$peak" -v d="$d" 'BEGIN { print e * (1 - d) }')"; done
for k in 0 1 2; do put "p$k" "$(awk -v e="$peak" -v k="$k" -v w="$big_w" 'BEGIN { print e + (k - 1.5) * w }')"; done
