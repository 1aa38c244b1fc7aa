#!/usr/bin/env bash
# The summary rows of issue 26's observables, "key value err kind" (DESIGN section 8),
# lengths in units of D_max; summary.txt is summary.sh's rows followed by these
# (pipelines/observables.mk makes the inputs, docs/figures.md lists the keys). kind:
# bootstrap (over whole samples), fit (a fit's own error), scatter (standard error of
# per-sample estimates), lower-bound / upper-bound (the value is the bound, err none),
# none (nothing measured: value and err none). A number the data do not bound is never
# written as a value with an error.
# usage: summary_observables.sh --dmax F --slope F --div F --null F --fluct F
#            --fluct-slope F --fluct-slopes F --xi F [--band F]... [--succ F --succ-spread F]
#            [--method F --method-null F --method-delta D]
#   --slope, --fluct-slope: gran-slope at the critical stage (raw, fluctuation);
#   --div, --null, --fluct: gran-collapse of the raw, reshuffled and fluctuation
#   divergence means; --fluct-slopes: pipelines/fluct_slopes.sh's table; --xi: gran-corr --summary of the critical stage; --band: one
#   gran-crossover table per window of the window-size study at eps_cs; --succ:
#   gran-slope of the critical stage's successive windows averaged per sample, and
#   --succ-spread their gran-mean --window-spread table (the number of windows);
#   --method, --method-null: the raw and reshuffled divergence collapses over the
#   stages Delta <= D alone (the method's stages).
set -euo pipefail
die() { echo "summary_observables.sh: $*" >&2; exit 1; }
band=()
while [ $# -gt 0 ]; do
    [ $# -ge 2 ] || { echo "summary_observables.sh: $1 needs a file" >&2; exit 2; }
    case $1 in
    --dmax) dmax=$2 ;; --slope) slope=$2 ;; --div) div=$2 ;; --null) null=$2 ;;
    --fluct) fluct=$2 ;; --fluct-slope) fslope=$2 ;; --fluct-slopes) fslopes=$2 ;; --xi) xi=$2 ;; --band) band+=("$2") ;;
    --succ) succ=$2 ;; --succ-spread) spread=$2 ;;
    --method) method=$2 ;; --method-null) methodnull=$2 ;; --method-delta) mdelta=$2 ;;
    *) echo "summary_observables.sh: unknown option $1" >&2; exit 2 ;;
    esac
    shift 2
done
for v in dmax slope div null fluct fslope fslopes xi; do
    [ -n "${!v:-}" ] || { o=${v/fslopes/fluct-slopes}; echo "summary_observables.sh: missing --${o/fslope/fluct-slope}" >&2; exit 2; }
    [ -r "${!v}" ] || die "${!v}: cannot read"
done
d=$(cat "$dmax")

SUMMARY_TOOL=summary_observables.sh
. "$(dirname "$0")/summary_lib.sh"   # kind, row (as summary.sh)
param() { row "$@"; }
# get FILE PARAM COL: column COL (2 value, 3 err) of PARAM's '# param value err' row.
get() {
    awk -v p="$2" -v c="$3" '$1 == p { print $c; found = 1; exit } END { exit !found }' "$1" ||
        die "$1: no '$2' row"
}

echo "# issue 26's observables (pipelines/summary_observables.sh)"
# rho_v at the critical stage: the slope over the full range of L, and that range.
param rho_v_critical "$slope" rho
awk -v l="$(get "$slope" L_min 2)" -v u="$(get "$slope" L_max 2)" -v d="$d" \
    'BEGIN { printf "rho_v_critical_Lmin_over_Dmax %.6g 0 none\nrho_v_critical_Lmax_over_Dmax %.6g 0 none\n", l / d, u / d }'
# rho_v x nu_v of the measured collapse: the product of the two values, its relative
# error the two relative errors in quadrature (their covariance left out).
dk=$(kind "$div" rho) nk=$(kind "$div" nu)
case "$dk $nk" in
*none*|*bound*) echo "rho_nu_v none none none" ;;   # a bound or nothing: no product
*) awk -v r="$(get "$div" rho 2)" -v re="$(get "$div" rho 3)" -v n="$(get "$div" nu 2)" -v ne="$(get "$div" nu 3)" \
        -v k="$dk" 'BEGIN { p = r * n; printf "rho_nu_v %.6g %.3g %s\n", p, sqrt((re * n) ^ 2 + (ne * r) ^ 2), k }' ;;
esac
# The null's collapse and the fluctuation's, with the raw divergence collapse's options.
param null_rho_v "$null" rho
param null_nu_v "$null" nu
param fluct_rho_v "$fluct" rho
param fluct_nu_v "$fluct" nu
param fluct_rho_v_critical "$fslope" rho
# How well each fit describes its data: the collapses' chi2/dof and rejection level, the
# power laws' chi2/dof (a slope whose chi2/dof is far above 1 is not a power law).
verdict_rows null "$null"
verdict_rows fluct "$fluct"
# The fluctuation field's power law over the middle scales (fluct_slopes.sh), at the
# critical stage (the smallest Delta) and at the stage farthest from it (the largest).
awk '$1 == "#" && $2 == "errors" { k = $3; next } /^#/ || !NF { next }
     { n++; if (n == 1 || $1 < dl) { dl = $1; c = $0 } if (n == 1 || $1 > dh) { dh = $1; f = $0 } }
     END { if (!n) { print "summary_observables.sh: " FILENAME ": no slope rows" > "/dev/stderr"; exit 1 }
           split(c, C, " "); split(f, F, " ")
           if (C[3] == "none") print "fluct_rho_mid_critical none none none\nfluct_rho_mid_critical_chi2_dof none none none"
           else printf "fluct_rho_mid_critical %.6g %.3g %s\nfluct_rho_mid_critical_chi2_dof %.4g 0 none\n", C[3], C[4], k, C[5]
           if (F[3] == "none") printf "fluct_rho_mid_far none none none\nfluct_rho_mid_far_delta %.4g 0 none\nfluct_rho_mid_far_chi2_dof none none none\n", F[1]
           else printf "fluct_rho_mid_far %.6g %.3g %s\nfluct_rho_mid_far_delta %.4g 0 none\nfluct_rho_mid_far_chi2_dof %.4g 0 none\n", F[3], F[4], k, F[1], F[5]
           printf "fluct_rho_mid_Lmin_over_Dmax %.4g 0 none\nfluct_rho_mid_Lmax_over_Dmax %.4g 0 none\n", C[6], C[7] }' "$fslopes"
awk -v a="$(get "$slope" chi2_dof 2)" -v b="$(get "$fslope" chi2_dof 2)" \
    'BEGIN { printf "rho_v_critical_chi2_dof %.6g 0 none\nfluct_rho_v_critical_chi2_dof %.6g 0 none\n", a, b }'
# xi at the critical stage (gran-corr, lengths already in D_max): found 0 means C stays
# above 1/e out to half the cell, a lower bound.
awk '!/^#/ && NF { if ($3 == 1) printf "xi_cv_over_Dmax %.6g %.3g scatter\n", $1, $2
                   else printf "xi_cv_over_Dmax %.6g none lower-bound\n", $1; found = 1; exit }
     END { if (!found) { print "summary_observables.sh: " FILENAME ": no xi row" > "/dev/stderr"; exit 1 } }' "$xi"
# The band crossover: the crossover length of each window-size curve from P_BAND_MIN_W
# on, both definitions, per stage (eps_cs: keys band_*; a band stage b<D> at
# eps_peak (1 - D): keys band_*_peak<1 - D>); the error-weighted mean over the windows
# that have one (error: the weighted mean's, times sqrt(chi2/dof) when the windows
# disagree); a row per window as well. Onsets: onset_found -1 is an upper bound (inside
# the plateau band from the first L), 0 no onset inside the scales.
# band_rows SUFFIX FILE...: one stage's rows.
band_rows() {
    local x=$1; shift
    for f in "$@"; do
        w=$(basename "$f" .txt); w=${w#*-w}
        awk -v w="$w" -v d="$d" '/^#/ { n = split(substr($0, 2), h, " "); for (i = 1; i <= n; i++) c[h[i]] = i; next }
            NF { k = split("Lstar Lstar_err found Lonset Lonset_err onset_found", need, " ")
                 for (i = 1; i <= k; i++) if (!(need[i] in c)) { print "summary_observables.sh: " FILENAME ": no column " need[i] > "/dev/stderr"; exit 1 }
                 print w, $c["Lstar"] / d, $c["Lstar_err"] / d, $c["found"], $c["Lonset"] / d, $c["Lonset_err"] / d, $c["onset_found"]; ok = 1; exit }
            END { if (!ok) { print "summary_observables.sh: " FILENAME ": no crossover row" > "/dev/stderr"; exit 1 } }' "$f"
    done | awk -v x="$x" '
        function wmean(key, a, i, s, sw, m, chi, e) {
            if (!nv[a]) return 0
            for (i = 1; i <= nv[a]; i++) { sw += 1 / E[a, i] ^ 2; s += V[a, i] / E[a, i] ^ 2 }
            m = s / sw; for (i = 1; i <= nv[a]; i++) chi += ((V[a, i] - m) / E[a, i]) ^ 2
            e = sqrt(1 / sw); if (nv[a] > 1 && chi / (nv[a] - 1) > 1) e *= sqrt(chi / (nv[a] - 1))
            printf "%s %.6g %.3g fit\n", key, m, e; return 1
        }
        { nw++
          if ($4 == 1 && $3 > 0) { nv["c"]++; V["c", nv["c"]] = $2; E["c", nv["c"]] = $3 }
          if ($7 == 1 && $6 > 0) { nv["o"]++; V["o", nv["o"]] = $5; E["o", nv["o"]] = $6 }
          if ($7 == -1) { nup++; if (up == "" || $5 > up) up = $5 }
          row[nw] = sprintf("band_crossover_over_Dmax%s_w%s %s\nband_onset_over_Dmax%s_w%s %s", x, $1,
              $4 == 1 ? sprintf("%.6g %.3g fit", $2, $3) : "none none none", x, $1,
              $7 == 1 ? sprintf("%.6g %.3g fit", $5, $6) : ($7 == -1 ? sprintf("%.6g none upper-bound", $5) : "none none none")) }
        END {
            if (!wmean("band_crossover_over_Dmax" x, "c")) print "band_crossover_over_Dmax" x " none none none"
            if (!wmean("band_onset_over_Dmax" x, "o")) {
                if (nup == nw) printf "band_onset_over_Dmax%s %.6g none upper-bound\n", x, up
                else print "band_onset_over_Dmax" x " none none none"
            }
            printf "band_windows%s %d %d count\n", x, nv["c"] + 0, nw
            for (i = 1; i <= nw; i++) print row[i]
        }'
}
if [ ${#band[@]} -eq 0 ]; then
    echo "band_crossover_over_Dmax none none none"
    echo "band_onset_over_Dmax none none none"
else
    # The stages in order of appearance (a file is STAGE-wW.txt): cs first, then the band stages.
    stages=$(for f in "${band[@]}"; do b=$(basename "$f" .txt); echo "${b%%-w*}"; done | awk '!seen[$0]++')
    for st in $stages; do
        files=()
        for f in "${band[@]}"; do b=$(basename "$f" .txt); [ "${b%%-w*}" = "$st" ] && files+=("$f"); done
        case $st in
        cs) x= ;;
        b*) x=_peak$(awk -v d="${st#b}" 'BEGIN { printf "%.6g", 1 - d }') ;;
        *) die "$st: a band stage is cs or b<D>" ;;
        esac
        band_rows "$x" "${files[@]}"
    done
fi
# Successive windows: the critical stage's slope on the window-averaged samples.
if [ -n "${succ:-}" ]; then
    [ -n "${spread:-}" ] || { echo "summary_observables.sh: --succ needs --succ-spread" >&2; exit 2; }
    param succ_rho_v_critical "$succ" rho
    awk '/^#/ { n = split(substr($0, 2), h, " "); for (i = 1; i <= n; i++) c[h[i]] = i; next }
        NF { if (!("windows" in c)) { print "summary_observables.sh: " FILENAME ": no windows column" > "/dev/stderr"; exit 1 }
             printf "succ_windows %d %d count\n", $c["windows"], $c["samples"]; ok = 1; exit }
        END { if (!ok) exit 1 }' "$spread" || die "$spread: no spread row"
else
    echo "succ_rho_v_critical none none none"
    echo "succ_windows 1 0 count"
fi
# The collapses over the method's stages alone (Delta <= method_max_delta).
if [ -n "${method:-}" ]; then
    [ -n "${methodnull:-}" ] && [ -n "${mdelta:-}" ] || { echo "summary_observables.sh: --method needs --method-null and --method-delta" >&2; exit 2; }
    echo "method_max_delta $mdelta 0 none"
    param rho_v_method "$method" rho
    param nu_v_method "$method" nu
    verdict_rows div_method "$method"
    param null_rho_v_method "$methodnull" rho
    param null_nu_v_method "$methodnull" nu
    verdict_rows null_method "$methodnull"
else
    echo "method_max_delta none none none"
fi
