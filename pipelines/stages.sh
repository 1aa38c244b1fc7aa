#!/usr/bin/env bash
# Place the analysis stages relative to the measured eps_cv and eps_peak (pass 1),
# one file per stage holding its eps1, rewritten only when the value changes so
# that the windows of unchanged stages are not recomputed.
# usage: stages.sh DIR PEAKS "DIV_DELTAS" "SHEAR_DELTAS" BIG_WINDOW
#   d<D>: eps1 = eps_cv (1 - D)    s<D>: eps1 = eps_peak (1 - D)
#   cv, peak: the maxima themselves; p0 p1 p2: three successive windows of width
#   BIG_WINDOW centred on the peak, starting at eps_peak + (k - 1.5) BIG_WINDOW.
set -euo pipefail
dir=$1 peaks=$2 div_deltas=$3 shear_deltas=$4 big_w=$5
mkdir -p "$dir"
get() { awk -v k="$1" '$1 == k { print $2; found = 1 } END { exit !found }' "$peaks"; }
cv=$(get eps_cv) peak=$(get eps_peak)
put() { # put NAME VALUE: write-if-changed
    local f=$dir/$1 v
    v=$(awk -v x="$2" 'BEGIN { printf "%.6g\n", x }')
    [ -f "$f" ] && [ "$(cat "$f")" = "$v" ] && return 0
    # make has already read the stage's old time stamp in this run, so the windows of a
    # moved stage are recomputed only by the next make: say so.
    [ -f "$f" ] && echo "stages.sh: stage $1 moved from $(cat "$f") to $v: run make again to recompute its windows (until make -q is quiet)" >&2
    echo "$v" > "$f.tmp.$$" && mv "$f.tmp.$$" "$f"
}
put cv "$cv"
put peak "$peak"
for d in $div_deltas; do put "d$d" "$(awk -v e="$cv" -v d="$d" 'BEGIN { print e * (1 - d) }')"; done
for d in $shear_deltas; do put "s$d" "$(awk -v e="$peak" -v d="$d" 'BEGIN { print e * (1 - d) }')"; done
for k in 0 1 2; do put "p$k" "$(awk -v e="$peak" -v k="$k" -v w="$big_w" 'BEGIN { print e + (k - 1.5) * w }')"; done
