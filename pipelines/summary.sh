#!/usr/bin/env bash
# figures/SCALE/summary.txt: the key numbers of DESIGN section 8, "key value err kind",
# lengths in units of D_max (the largest grain diameter of the ensemble). kind is the
# kind of error, as the tool that measured the number states it on its "# errors" line:
# bootstrap (over whole samples), scatter (standard error of per-sample estimates),
# curvature or profile (gran-collapse's rules for a fit without samples), none; the
# saturation length carries "fit" (its crossover fits), the band width "scatter+bin".
# The rows after the contract's nine: the band's maps and resolution, and the null
# test at the critical stages (gran-null, errors by bootstrap over samples).
# usage: summary.sh PEAKS DIV_COLLAPSE SHEAR_COLLAPSE SATURATION BAND DMAX NULL_DIV NULL_SHEAR RATTLERS
#   (NULL_DIV, NULL_SHEAR: gran-null --summary files of the critical stages; RATTLERS:
#   the pipeline's rattler choice, recorded as a '# rattlers' line)
set -euo pipefail
peaks=$1 div=$2 shear=$3 sat=$4 band=$5 dmax=$6 nulldiv=$7 nullshear=$8 rattlers=$9
SUMMARY_TOOL=summary.sh
. "$(dirname "$0")/summary_lib.sh"   # kind, row
d=$(cat "$dmax")
read -r rchoice rmin < "$rattlers"
echo "# rattlers $rchoice min_contacts $rmin"
echo "# key value err kind"
row eps_cv "$peaks" eps_cv
row eps_peak "$peaks" eps_peak
row rho_v "$div" rho
row nu_v "$div" nu
row rho_s "$shear" rho
row nu_s "$shear" nu
row eps_cs "$shear" ec
awk -v d="$d" '$1 == "Lsat" { printf "Lsat_over_Dmax %.6g %.3g fit\n", $2 / d, $3 / d; found = 1 } END { exit !found }' "$sat" ||
    { echo "summary.sh: $sat: no 'Lsat' row" >&2; exit 1; }
# Band width (gran-band blocks, one per map, lengths in map units): the mean over
# the maps that have a band, its standard error combined with the profile's step
# (bin / sqrt(12)); 'none none' when no map has one. The contract's nine keys end here.
awk -v d="$d" '$1 == "found" { maps++; f = $2 } $1 == "width" && f { n++; w[n] = $2; s += $2 }
    $1 == "bin" && f { bin = $2 } $1 == "resolution" { res += $2 } $1 == "below_resolution" && $2 == 1 { below++ }
    END {
        if (!maps) { print "summary.sh: no band measurement" > "/dev/stderr"; exit 1 }
        if (!n) print "band_width_over_Dmax none none scatter+bin"
        else {
            m = s / n; v = 0; for (i = 1; i <= n; i++) v += (w[i] - m) ^ 2
            se2 = n > 1 ? v / (n - 1) / n : 0
            printf "band_width_over_Dmax %.6g %.3g scatter+bin\n", m / d, sqrt(se2 + bin * bin / 12) / d
        }
        printf "band_maps %d %d count\n", n, maps
        printf "band_below_resolution %d %d count\n", below + 0, n
        printf "band_resolution_over_Dmax %.6g 0 none\n", res / maps / d
    }' "$band"
# The null test at the critical stages (gran-null's summary, lengths already in D_max).
null_rows() { # FIELD FILE
    awk -v p="$1" '$1 ~ "^" p "_" { k = $1; sub("_L$", "_L_over_Dmax", k)
        if ($2 == "none") print "null_" k, "none none bootstrap"; else printf "null_%s %.6g %.3g bootstrap\n", k, $2, $3 }' "$2"
}
null_rows div "$nulldiv"
null_rows shear "$nullshear"
# The collapses' goodness of fit: chi2/dof and the level above which a fit is rejected.
verdict_rows div "$div"
verdict_rows shear "$shear"
