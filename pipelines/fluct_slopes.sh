#!/usr/bin/env bash
# The fluctuation field's power law at every divergence stage (issue 26): gran-slope of
# each stage's fluctuation mean (gran-cg --subtract-mean, averaged over samples) over the
# middle scales, a range fixed by the geometry, not by the data: from 1.5 D_max (four
# times the grain-scale correlation length xi of fig-corr) to a quarter of the cell (the
# two coarsest levels feel the fluctuation field's zero mean over the cell, which pulls
# them down towards the cell). An uncorrelated zero-mean field gives rho = 1.
# usage: fluct_slopes.sh BIN OUT DMAX_FILE BOOT "WIN..."  > obs/fluct-slopes.txt
#   OUT/mean/fcg/WIN.txt and .samples per window WIN = dD-wW; BOOT: gran-slope's
#   bootstrap replicates (0: its least-squares error inflated by sqrt(chi2/dof)).
# Writes one row per window: delta eps1 rho rho_err chi2_dof Lmin Lmax npoints (lengths
# in D_max), after '# errors KIND' and a header line; rho, rho_err and chi2_dof none
# where fewer than three scales lie in the range (a cell too small for a middle range).
set -euo pipefail
[ $# -eq 5 ] || { echo "usage: fluct_slopes.sh BIN OUT DMAX_FILE BOOT \"WIN...\"" >&2; exit 2; }
bin=$1 out=$2 dmaxf=$3 boot=$4 wins=$5
d=$(cat "$dmaxf")
tmp=$(mktemp) && trap 'rm -f "$tmp"' EXIT
kind=
rows=()
for w in $wins; do
    mean=$out/mean/fcg/$w.txt
    delta=${w%%-w*}; delta=${delta#d}
    # a quarter of the cell: half the coarsest level's L (the fluctuation table has no
    # level 0; level 1 is half the cell).
    lmax=$(awk '!/^#/ && NF && $1 == 1 { printf "%.17g", $3 / 2 * 1.001; f = 1 } END { exit !f }' "$mean") ||
        { echo "fluct_slopes.sh: $mean: no level-1 row" >&2; exit 1; }
    lmin=$(awk -v d="$d" 'BEGIN { printf "%.17g", 1.5 * d }')
    # gran-slope needs three scales: a smaller cell has no middle range (a row of none).
    n=$(awk -v a="$lmin" -v b="$lmax" '!/^#/ && NF && $1 >= 1 && $3 >= a && $3 <= b { n++ } END { print n + 0 }' "$mean")
    if [ "$n" -lt 3 ]; then
        rows+=("$(awk -v delta="$delta" -v a="$lmin" -v b="$lmax" -v d="$d" -v n="$n" '/^#/ || !NF { next } { e = $NF; exit }
            END { printf "%s %s none none none %.4g %.4g %d\n", delta, e, a / d, b / d, n }' "$mean")")
        continue
    fi
    opts=()
    [ "$boot" -gt 0 ] && opts=(--samples "$out/mean/fcg/$w.samples" --bootstrap "$boot")
    "$bin/gran-slope" --y div --l-min "$lmin" --l-max "$lmax" "${opts[@]}" -q "$mean" -o "$tmp"
    k=$(awk '$1 == "#" && $2 == "errors" { print $3 }' "$tmp"); [ "$k" = lsq ] && k=fit
    kind=$k
    rows+=("$(awk -v delta="$delta" -v d="$d" '$1 == "#" && $2 == "eps1" { e = $3 } !/^#/ { v[$1] = $2; err[$1] = $3 }
        END { printf "%s %s %.6g %.3g %.4g %.4g %.4g %d\n", delta, e, v["rho"], err["rho"], v["chi2_dof"], v["L_min"] / d, v["L_max"] / d, v["npoints"] }' "$tmp")")
done
echo "# errors ${kind:-none}"
echo "# delta eps1 rho rho_err chi2_dof Lmin Lmax npoints"
printf '%s\n' "${rows[@]}"
