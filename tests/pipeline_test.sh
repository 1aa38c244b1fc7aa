#!/usr/bin/env bash
# The figure pipelines end to end at SCALE=tiny (two 300-grain samples), in a
# temporary folder: every figure and the summary are produced, the numbers match
# the golden files numerically, a second run does nothing, fig4 alone plans no work
# it does not need, and deleting one window recomputes only what depends on it.
# The tools the pipeline leans on are checked first against synthetic inputs with known answers.
# usage: tests/pipeline_test.sh BIN [--update]   (--update rewrites the golden files)
set -euo pipefail
# The nested makes below are independent runs: do not inherit the parent's jobserver
# (its file descriptors are not passed to this script, and make warns about that).
unset MAKEFLAGS MFLAGS MAKELEVEL
bin=$1 update=${2:-}
root=$(cd "$(dirname "$0")/.." && pwd)
golden=$root/data_samples/pipe/golden-tiny
tmp=$(mktemp -d "${TMPDIR:-/tmp}/gran-pipe.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fails=0
ok() { echo "pipeline: ok   $*"; }
bad() { echo "pipeline: FAIL $*" >&2; fails=$((fails + 1)); }
# near A B TOL: |A - B| <= TOL
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t) }'; }
P=$root/pipelines

# --- helpers on synthetic inputs -------------------------------------------------
# Curves with epsv = 0.002 sin(pi eps1 / 0.01) (maximum at 0.005) and
# tau = 2 x e^(1 - x), x = eps1 / 0.008 (peak at 0.008), three samples.
for s in 1 2 3; do
    awk -v s="$s" 'BEGIN { print "# step time eps1 eps2 epsv sigma1 sigma2 tau coord sliding ke"
        for (k = 0; k <= 300; k++) { e = k * 1e-4 + s * 1e-9; x = e / 0.008
            printf "%d %g %.10g 0 %.10g 1 1 %.10g 4 0 0\n", k, k, e, 0.002 * sin(3.14159265358979 * e / 0.01), 2 * x * exp(1 - x) } }' > "$tmp/c$s.txt"
done
"$bin/gran-curve" --bin 1e-4 --smooth 5e-4 --mean "$tmp/mean.txt" "$tmp"/c?.txt > "$tmp/peaks.txt"
ecv=$(awk '$1 == "eps_cv" { print $2 }' "$tmp/peaks.txt") epk=$(awk '$1 == "eps_peak" { print $2 }' "$tmp/peaks.txt")
if near "$ecv" 0.005 1e-4 && near "$epk" 0.008 1e-4; then ok "gran-curve: maxima at 0.005 and 0.008"; else bad "gran-curve: eps_cv $ecv eps_peak $epk"; fi
rows=$(awk '!/^#/' "$tmp/mean.txt" | wc -l)
[ "$rows" = 301 ] && ok "gran-curve: 301 mean rows" || bad "gran-curve: $rows mean rows, expected 301"
# A curve that has not reached its peak is refused (exit 1, a message).
awk 'NR <= 60' "$tmp/c1.txt" > "$tmp/short.txt"
if "$bin/gran-curve" --bin 1e-4 --smooth 5e-4 "$tmp/short.txt" > /dev/null 2> "$tmp/err"; then
    bad "gran-curve: accepted a curve without a peak"
else grep -q "run the curves further" "$tmp/err" && ok "gran-curve: refuses a curve before its peak" || bad "gran-curve: wrong message"; fi
# Stages placed relative to the maxima: the makefile make includes (one line a stage).
bash "$P/stages.sh" "$tmp/peaks.txt" "0.5" "0.25 0" 1e-3 "0.35" > "$tmp/st.mk"
stv() { awk -v k="P_STAGE_$1" '$1 == k && $2 == ":=" { print $3 }' "$tmp/st.mk"; }
if near "$(stv d0.5)" 0.0025 1e-4 && near "$(stv s0.25)" 0.006 1e-4 && near "$(stv p0)" 0.0065 1e-4 && near "$(stv cv)" 0.005 1e-4 &&
    near "$(stv b0.35)" 0.0052 1e-4; then
    ok "stages: eps_cv (1 - D), eps_peak (1 - D), eps_peak + (k - 1.5) W, band stages eps_peak (1 - D)"
else bad "stages: d0.5 $(stv d0.5) s0.25 $(stv s0.25) p0 $(stv p0) b0.35 $(stv b0.35)"; fi
# A band along x - y = const (p = 1, q = -1) of Gaussian profile, sigma = 0.03 of
# the spacing, on a 64 x 64 map of a 40 x 30 cell: FWHM = 2.3548 sigma x spacing
# (gran-band, as the pipeline's band.txt is made).
awk 'BEGIN { lx = 40; ly = 30; n = 64; print "# cell " lx " " ly; print "# origin 0 0"; print "# level 6"
    print "# cellsize " lx / n " " ly / n; print "# cx cy L div absdiv shear"
    for (j = 0; j < n; j++) for (i = 0; i < n; i++) { x = (i + .5) * lx / n; y = (j + .5) * ly / n
        s = x / lx - y / ly; s -= int(s); if (s < 0) s += 1; d = s - 0.6
        print x, y, 1, 0, 0, 0.01 + exp(-d * d / (2 * 0.03 ^ 2)) } }' > "$tmp/map.txt"
"$bin/gran-band" "$tmp/map.txt" > "$tmp/band.txt"
want=$(awk 'BEGIN { print 2.3548 * 0.03 / sqrt(1 / 1600 + 1 / 900) }')
got=$(awk '$1 == "found" || $1 == "width" || $1 == "p" || $1 == "q" { printf "%s ", $2 }' "$tmp/band.txt")
set -- $got
if [ "$1 $3 $4" = "1 1 -1" ] && near "$2" "$want" 0.1; then ok "band: direction (1,-1), width $2 (expected $want)"; else bad "band: got '$got', expected width $want along (1,-1)"; fi
# A single sample's mean table (gran-mean with one table) is the mean of two copies
# of it: the same values, zero errors (only n differs).
printf '# cell 10 10\n# level W L ncells div shear\n-1 0 1 200 0.5 0.7\n0 10 10 1 0.1 0.2\n1 5 5 4 0.2 0.3\n' > "$tmp/cg.txt"
"$bin/gran-mean" "$tmp/cg.txt" --tag eps1=0.004 | awk '!/^#/ { $(NF - 1) = ""; print }' > "$tmp/one.txt"
"$bin/gran-mean" "$tmp/cg.txt" "$tmp/cg.txt" --tag eps1=0.004 | awk '!/^#/ { $(NF - 1) = ""; print }' > "$tmp/two.txt"
numdiff -q -a 1e-15 "$tmp/one.txt" "$tmp/two.txt" > /dev/null 2>&1 && ok "gran-mean: one table is the mean of two copies of it" ||
    bad "gran-mean of one table differs from two copies: $(paste -d'|' "$tmp/one.txt" "$tmp/two.txt" | head -2)"

# --- the pipeline end to end -----------------------------------------------------
# Under OUT_ROOT and FIG_ROOT, so that the studies below find the tiny scale as their
# base; $tmp/out and $tmp/fig are its folders.
mkdir -p "$tmp/outroot/tiny" "$tmp/figroot/tiny"
ln -s outroot/tiny "$tmp/out"
ln -s figroot/tiny "$tmp/fig"
mk=(make --no-print-directory -C "$root" BIN="$bin" SCALE=tiny OUT_ROOT="$tmp/outroot" FIG_ROOT="$tmp/figroot")
start=$(date +%s)
"${mk[@]}" -j2 figures > "$tmp/log" 2>&1 || { tail -20 "$tmp/log" >&2; bad "make figures failed"; exit 1; }
ok "make figures SCALE=tiny in $(($(date +%s) - start)) s"
missing=""
for f in fig1 fig2 fig3 fig4 fig5 fig6 fig7 fig-null fig-fluct fig-corr fig-plateau; do
    for e in png pdf; do [ -s "$tmp/fig/$f.$e" ] || missing="$missing $f.$e"; done
done
[ -z "$missing" ] && ok "every figure in PNG and PDF" || bad "missing:$missing"
# The contract's nine keys come first, in order; later keys may be added after them.
keys=$(awk '!/^#/ { print $1 }' "$tmp/fig/summary.txt" | head -9 | paste -sd' ')
[ "$keys" = "eps_cv eps_peak rho_v nu_v rho_s nu_s eps_cs Lsat_over_Dmax band_width_over_Dmax" ] &&
    ok "summary keys" || bad "summary keys: $keys"
for k in band_maps band_resolution_over_Dmax null_div_max_ratio null_div_onset_L_over_Dmax null_shear_max_ratio \
    null_shear_onset_L_over_Dmax; do
    grep -q "^$k " "$tmp/fig/summary.txt" || bad "summary: no key $k"
done
awk '!/^#/ && NF != 4 { exit 1 }' "$tmp/fig/summary.txt" && ok "summary rows are 'key value err kind'" || bad "summary rows"
# Issue 26's rows (pipelines/summary_observables.sh): every key present, its kind one of
# DESIGN section 8's (or gran-collapse's curvature/profile without a bootstrap), a 'none'
# kind with no value (or an exact one, error 0: the fitted range), a bound with no error; the critical stage's range inside the cell.
okinds=" bootstrap fit scatter curvature profile rejected lower-bound upper-bound none "
for k in rho_v_critical rho_v_critical_Lmin_over_Dmax rho_v_critical_Lmax_over_Dmax rho_nu_v null_rho_v null_nu_v \
    fluct_rho_v fluct_nu_v fluct_rho_v_critical xi_cv_over_Dmax band_crossover_over_Dmax band_onset_over_Dmax \
    band_crossover_over_Dmax_peak0.65 band_onset_over_Dmax_peak0.65 fluct_rho_mid_critical fluct_rho_mid_far \
    rho_v_method nu_v_method null_rho_v_method \
    succ_rho_v_critical; do
    r=$(awk -v k="$k" '$1 == k { print $2, $3, $4 }' "$tmp/fig/summary.txt")
    set -- $r
    if [ $# != 3 ]; then bad "summary: no key $k"
    elif [[ "$okinds" != *" $3 "* ]]; then bad "summary: $k has kind '$3'"
    elif [ "$3" = none ] && [ "$1" != none ] && [ "$2" != 0 ]; then bad "summary: $k kind none with value $1 +- $2"
    elif [ "${3%-bound}" != "$3" ] && [ "$2" != none ]; then bad "summary: $k is a bound with an error $2"
    elif [ "$1" != none ] && ! awk -v v="$1" 'BEGIN { exit !(v + 0 == v && v > 0) }'; then bad "summary: $k value '$1'"
    else ok "summary: $k $1 $2 $3"; fi
done
# Successive windows (tiny: P_SUCCESSIVE 2, from one resume): window 1 is the stage's
# own window byte for byte, window 2 starts where window 1 ends (its '# cell' is window
# 1's '# cell2'), and the spread table says 2 windows of 2 samples.
sc=$tmp/out/succ/s01
if cmp -s "$sc/d0.5-w5e-6-k1.tri" "$tmp/out/win/s01/d0.5-w5e-6.tri" &&
    [ "$(awk '$2 == "cell" { print $3, $4; exit }' "$sc/d0.5-w5e-6-k2.tri")" = "$(awk '$2 == "cell2" { print $3, $4; exit }' "$sc/d0.5-w5e-6-k1.tri")" ] &&
    awk '!/^#/ && NF { ok = ($7 == 2 && $8 == 2) } END { exit !ok }' "$tmp/out/mean/succ/d0-w5e-6.spread" &&
    grep -q "^succ_windows 2 2 count" "$tmp/fig/summary.txt"; then
    ok "successive windows: the first is the stage's window, the second follows it, spread over 2 windows"
else bad "successive windows: $(ls "$sc" 2>&1 | head -3 | paste -sd' ')"; fi
# The critical stage is Delta = 0 (tiny's P_DIV_DELTAS ends with 0): its slope is fitted
# at eps_cv, and no divergence collapse (raw, reshuffled, fluctuation) takes its curve.
[ "$(awk '$1 == "#" && $2 == "eps1" { print $3 }' "$tmp/out/obs/slope-critical.txt")" = "$(cat "$tmp/out/stages/cv")" ] &&
    ok "rho_v_critical is the slope at eps_cv" || bad "rho_v_critical not at eps_cv: $(head -3 "$tmp/out/obs/slope-critical.txt" | paste -sd' ')"
for c in div divnull fluct; do
    nc=$(awk '$1 == "ncurves" { print $2 }' "$tmp/out/$c/collapse.txt")
    [ "$nc" = 3 ] && ! awk '!/^#/ && $2 <= 0 { f = 1 } END { exit !f }' "$tmp/out/$c/collapsed.txt" &&
        ok "$c collapse: 3 curves, the Delta = 0 one left out" || bad "$c collapse: $nc curves (expected the 3 with Delta > 0)"
done
grep -qx '# key value err kind' "$tmp/fig/summary.txt" && ok "summary header names the kind column" || bad "summary header"
# The band maps at a fixed physical resolution (tiny: P_BAND_CELL 1): the finest dyadic
# level whose cell edge is at least one D_max, so 1 <= edge / D_max < 2 on every map.
res=$(for m in "$tmp"/out/map/*/cs-w2.4e-3-band.txt; do
    awk -v d="$(cat "$tmp/out/dmax.txt")" '$1 == "#" && $2 == "cellsize" { e = $3 < $4 ? $3 : $4; print (e / d >= 1 && e / d < 2) ? "ok" : "bad:" e / d; exit }' "$m"; done | sort -u | paste -sd' ')
[ "$res" = ok ] && ok "band maps: cell edge between 1 and 2 D_max" || bad "band maps' cell edges: '$res'"

# The numbers against the golden files (relative tolerance: fits are iterative).
compared="fig/summary.txt out/curves/peaks.txt out/curves/mean.txt out/div/collapse.txt out/shear/collapse.txt
    out/shear/crossover.txt out/mean/cg/d0.5-w5e-6.txt out/mean/cg/s0-w5e-6.txt out/mean/null/d0.5-w5e-6.txt
    out/mean/cg/cs-w2.4e-3.txt out/fig3/cg.txt out/band.txt out/nullratio/d0.2-w5e-6.txt out/nullratio/s0-w5e-6.sum"
if [ "$update" = --update ]; then
    for f in $compared; do mkdir -p "$golden/$(dirname "$f")"; cp "$tmp/$f" "$golden/$f"; done
    ok "golden files rewritten in data_samples/pipe/golden-tiny (review with git diff)"
else
    for f in $compared; do
        if numdiff -q -r 1e-6 -a 1e-12 "$golden/$f" "$tmp/$f" > /dev/null 2>&1; then ok "matches golden $f"
        else bad "differs from golden $f"; numdiff -r 1e-6 -a 1e-12 "$golden/$f" "$tmp/$f" | head -5 >&2 || true; fi
    done
fi

# A window resumed from a kept checkpoint is the window of one uninterrupted run.
e=$(cat "$tmp/out/stages/s0.15")
first=$(awk '!/^#/ { print $2; exit }' "$tmp/out/run/s01/ckpt/index.txt")
if awk -v e="$e" -v f="$first" 'BEGIN { exit !(e > f) }'; then
    "$bin/gran-biaxial" "$tmp/out/samples/s01.gran" --until "$(awk -v e="$e" 'BEGIN { print e + 1e-4 }')" --inertial 4e-4 \
        --curve "$tmp/direct-curve.txt" --snap-at "$e" --window 5e-6 --snap-dir "$tmp/direct" -q
    "$bin/gran-diff" "$tmp/direct/${e}_a.gran" "$tmp/direct/${e}_b.gran" | "$bin/gran-grad" > "$tmp/direct.tri"
    cmp -s "$tmp/direct.tri" "$tmp/out/win/s01/s0.15-w5e-6.tri" && ok "a resumed window equals the uninterrupted run's (stage $e)" ||
        bad "the resumed window s01/s0.15 differs from an uninterrupted run"
else bad "stage s0.15 ($e) lies before the first checkpoint ($first): the resume is not exercised"; fi

# Incremental: nothing to do the second time; fig4 plans only divergence windows;
# deleting one window recomputes that window and what depends on it only.
"${mk[@]}" -q figures && ok "a second make figures is a no-op" || bad "a second make figures would do work"
"${mk[@]}" -n figures > "$tmp/plan" 2>&1
[ ! -s "$tmp/plan" ] || grep -q "Nothing to be done" "$tmp/plan" || bad "make -n figures plans: $(head -3 "$tmp/plan")"
mk2=(make --no-print-directory -C "$root" BIN="$bin" SCALE=tiny PIPE_OUT="$tmp/out2" PIPE_FIG="$tmp/fig2")
"${mk2[@]}" -n fig4 > "$tmp/plan4" 2>&1
nw=$(grep -c "window.sh" "$tmp/plan4" || true)
other=$(grep "window.sh" "$tmp/plan4" | { grep -v -e "/stages/d" -e "/stages/cv " || true; } | wc -l)
[ "$nw" = 9 ] && [ "$other" = 0 ] && ! grep -q -e "fit-ec" -e "fig3" "$tmp/plan4" &&
    ok "make fig4 plans 9 windows (2 samples x 4 stages + the eps_cv map), nothing else" ||
    bad "make fig4 plans $nw windows, $other of them not divergence"
rm "$tmp/out/win/s02/d0.5-w5e-6.tri"
"${mk[@]}" figures > "$tmp/log2" 2>&1
nw=$(grep -c "window.sh" "$tmp/log2" || true)
[ "$nw" = 1 ] && grep -q "fig4.png\|fig4 " "$tmp/log2" && ! grep -q -e "gran-biaxial" -e "pass1.sh" -e "fig1 " -e "fig7 " "$tmp/log2" &&
    ok "deleting one window recomputes it and its figures only" || bad "after deleting one window: $nw windows, $(grep -c . "$tmp/log2") commands"

# A figure drawn again is the same file, PDF included (no creation date in it).
cp "$tmp/fig/fig1.pdf" "$tmp/fig1-first.pdf"
sleep 1
rm "$tmp/fig/fig1.pdf" "$tmp/fig/fig1.png"
"${mk[@]}" fig1 > "$tmp/log3" 2>&1
cmp -s "$tmp/fig1-first.pdf" "$tmp/fig/fig1.pdf" && ok "a redrawn PDF is byte-identical" || bad "a redrawn fig1.pdf differs from the first"

# make -n writes nothing (mk2's output folder above was only planned).
[ ! -e "$tmp/out2" ] && [ ! -e "$tmp/fig2" ] && ok "make -n fig4 wrote nothing" || bad "make -n fig4 wrote $(ls "$tmp/out2" 2>&1 | head -3)"

# Every figure states the stages of the summary: the values each was drawn with
# (OUT/plot/FIG/vars.gp) against summary.txt, so that no figure is left from an older fit.
consistent() { # consistent OUT FIG: prints the mismatches
    # Each figure against the stage file it names (OUT/stages/cv, peak, cs); each stage
    # file against summary.txt where the summary holds a value there (a bound's value is
    # the bound, and a rejected fit's stage is its optimum: the figure is drawn there).
    local o=$1 f=$2
    awk 'FNR == 1 { k++ } k == 1 && !/^#/ { v[$1] = $2; kind[$1] = $4; next }
        { n = split($0, a, ";"); for (i = 1; i <= n; i++) { split(a[i], kv, "="); gsub(/ /, "", kv[1]); g[FILENAME, kv[1]] = kv[2] } }
        END {
            split("fig1 ecv eps_cv cv|fig1 epeak eps_peak peak|fig7 ecs eps_cs cs|fig6 ec eps_cs cs|fig5 ec eps_cv cv|fig4 ecv eps_cv cv|fig-plateau ec eps_cv cv", c, "|")
            for (j in c) { split(c[j], w, " "); file = dir "/" w[1] "/vars.gp"
                if (!((file, w[2]) in g)) { print w[1] ": no " w[2]; continue }
                sf = stages "/" w[4]; if ((getline st < sf) <= 0) { print "no stage file " sf; continue }; close(sf)
                x = g[file, w[2]] + 0; y = st + 0
                if (x != y && (x - y) ^ 2 > (1e-5 * y) ^ 2) print w[1] " " w[2] " " x " but stage " w[4] " " y
                if (kind[w[3]] ~ /bound|none|rejected/) continue
                z = v[w[3]] + 0
                if (z != y && (z - y) ^ 2 > (1e-5 * y) ^ 2) print "stage " w[4] " " y " but summary " w[3] " " z }
        }' dir="$o/plot" stages="$o/stages" "$f/summary.txt" "$o"/plot/fig1/vars.gp "$o"/plot/fig4/vars.gp "$o"/plot/fig5/vars.gp \
        "$o"/plot/fig6/vars.gp "$o"/plot/fig7/vars.gp "$o"/plot/fig-plateau/vars.gp
}
m=$(consistent "$tmp/out" "$tmp/fig")
[ -z "$m" ] && ok "fig1, fig4-fig7 state the summary's eps_cv, eps_peak, eps_cs" || bad "figures and summary disagree: $m"

# A study of one's own: a file that includes the tiny study and changes two keys (the
# smoothing that finds the maxima, the divergence stages), sharing tiny's samples and
# pass-1 runs: one make figures STUDY=... runs it end to end into OUT_ROOT/mine and
# FIG_ROOT/mine, and converges (make -q quiet).
cat > "$tmp/mine.mk" << 'EOF2'
include studies/tiny.mk
P_SMOOTH := 2e-3
P_DIV_DELTAS := 0.7 0.4
P_SAMPLE_DIR := tiny/samples
P_RUN_DIR := tiny/run
EOF2
mm=(make --no-print-directory -C "$root" BIN="$bin" STUDY="$tmp/mine.mk" OUT_ROOT="$tmp/outroot" FIG_ROOT="$tmp/figroot")
"${mm[@]}" -j2 figures > "$tmp/m1" 2>&1 || { tail -5 "$tmp/m1" >&2; bad "make figures STUDY=mine.mk failed"; }
mo=$tmp/outroot/mine mf=$tmp/figroot/mine
[ -s "$mf/fig7.png" ] && [ -s "$mf/summary.txt" ] && [ -s "$mo/stages/d0.7" ] && [ ! -e "$mo/stages/d0.8" ] &&
    ! grep -q -e pass1.sh -e gran-prepare "$tmp/m1" && "${mm[@]}" -q figures &&
    ok "a study file with two changed keys: end to end, tiny's pass 1 shared, make -q quiet after one make" ||
    bad "make figures STUDY=mine.mk: $(ls "$mf" 2>&1 | paste -sd' ' | cut -c1-100)"
# Its stages move (a wider smoothing): one make recomputes the moved stages' windows and
# every figure, and converges; every figure states the new stages.
sed -i 's/^P_SMOOTH := 2e-3/P_SMOOTH := 4e-3/' "$tmp/mine.mk"
cp "$mo/stages/cv" "$tmp/cv-before"
rm "$mo/curves/peaks.txt"   # a key change alone is not a prerequisite: the maxima are found again
"${mm[@]}" -j2 figures > "$tmp/m2" 2>&1 || { tail -5 "$tmp/m2" >&2; bad "make figures after moving the stages failed"; }
want_cv=$(awk '$1 == "eps_cv" { printf "%.6g", $2 }' "$mo/curves/peaks.txt")
m=$(consistent "$mo" "$mf")
if ! cmp -s "$tmp/cv-before" "$mo/stages/cv" && [ "$(cat "$mo/stages/cv")" = "$want_cv" ] && [ -z "$m" ] &&
    "${mm[@]}" -q figures && ! grep -q "run make again" "$tmp/m2"; then
    ok "moved stages ($(cat "$tmp/cv-before") -> $want_cv): one make recomputes them, figures agree, make -q quiet"
else bad "after moving the stages: cv $(cat "$mo/stages/cv") (peaks: $want_cv), mismatches '$m', make -q: $("${mm[@]}" -q figures && echo quiet || echo 'work left')"; fi

# Hostile paths (issue 29): a blank in a path is refused when the makefile is read,
# naming the variable, before anything runs (a recipe's rm -rf would take the part
# before the blank).
mkdir -p "$tmp/host"
touch "$tmp/host/keep"
for v in OUT_ROOT FIG_ROOT PIPE_OUT; do
    if make --no-print-directory -C "$root" BIN="$bin" SCALE=tiny "$v=$tmp/host/a b" figures > "$tmp/h" 2>&1; then
        bad "$v with a blank was accepted"
    elif grep -q "$v=.*white space" "$tmp/h" && [ -e "$tmp/host/keep" ] && [ "$(ls "$tmp/host")" = keep ]; then
        ok "$v with a blank: refused by name, nothing written or removed"
    else bad "$v with a blank: $(head -2 "$tmp/h")"; fi
done

# --- studies over scales on the tiny base (make sweep, make fss, make systematics) --
st=(make --no-print-directory -C "$root" BIN="$bin" STUDY_BASE=tiny OUT_ROOT="$tmp/outroot" FIG_ROOT="$tmp/figroot"
    SYS_TABLE="$tmp/systematics.txt")
sw=$tmp/figroot/sweep-window
# A bad value is named before anything runs.
if "${st[@]}" sweep PARAM=inertial VALUES="4e-4 fast" > "$tmp/s0" 2>&1; then bad "make sweep accepted VALUES='4e-4 fast'"
elif grep -q "inertial must be a positive number (got 'fast')" "$tmp/s0" && ! grep -q -e gran-prepare -e pass1.sh "$tmp/s0"; then
    ok "make sweep names a bad value and runs nothing"
else bad "make sweep with a bad value: $(head -3 "$tmp/s0")"; fi
# The plan: the base's own window is the base itself (nothing left), the other
# setting re-runs windows from the base's checkpoints (no preparation, no pass 1).
"${st[@]}" -n sweep PARAM=window VALUES="5e-6 1e-5" > "$tmp/s1" 2>&1
if grep -q "^tiny: estimated 0 CPU min" "$tmp/s1" && grep -q "^tiny_window_1e-5: estimated" "$tmp/s1" &&
    grep -q "window.sh .*tiny_window_1e-5" "$tmp/s1" && ! grep -q -e "pass1.sh" -e "gran-prepare" "$tmp/s1"; then
    ok "make -n sweep PARAM=window: the cost, and windows only for the new setting"
else bad "make -n sweep PARAM=window plans: $(grep -e estimated -e pass1 -e gran-prepare "$tmp/s1" | head -4)"; fi
"${st[@]}" -j2 sweep PARAM=window VALUES="5e-6 1e-5" > "$tmp/s2" 2>&1 || { tail -5 "$tmp/s2" >&2; bad "make sweep failed"; }
nset=$(awk '!/^#/ && $2 == "rho_v" { n++ } END { print n + 0 }' "$sw/summary.txt" 2>/dev/null || echo 0)
base_rows=$(awk '!/^#/ && NF == 4' "$tmp/fig/summary.txt" | md5sum)
sweep_rows=$(awk '!/^#/ && $1 == "5e-6" { $1 = ""; sub(/^ /, ""); print }' "$sw/summary.txt" | md5sum)
[ -s "$sw/sweep.png" ] && [ -s "$sw/sweep.pdf" ] && [ "$nset" = 2 ] && [ "$base_rows" = "$sweep_rows" ] &&
    ok "make sweep: figure, table of 2 settings, the base's setting is the base's summary" ||
    bad "make sweep: $nset settings, figure $(ls "$sw" 2>&1 | paste -sd' ')"
"${st[@]}" -j2 sweep PARAM=window VALUES="5e-6 1e-5" > "$tmp/s3" 2>&1
! grep -q -e "window.sh" -e "pass1.sh" -e "pipelines/study.sh" "$tmp/s3" && ok "a second make sweep does nothing" ||
    bad "a second make sweep ran: $(grep -e window.sh -e pass1.sh -e pipelines/study.sh "$tmp/s3" | head -2)"
"${st[@]}" -j2 sweep PARAM=window VALUES="5e-6 1e-5 2e-5" > "$tmp/s4" 2>&1 || bad "make sweep with a third value failed"
other=$(grep "window.sh" "$tmp/s4" | grep -vc "tiny_window_2e-5" || true)
[ "$other" = 0 ] && grep -q "window.sh" "$tmp/s4" && ok "a new value runs only that value" || bad "a new value re-ran $other other windows"
# make fss: a size of its own (200 grains, 5 samples: the base's 600 grains, at least
# the bootstrap's 5), the base's size the base itself; each size's cell edge in D_max.
"${st[@]}" -j2 fss FSS_SIZES="300 200" > "$tmp/s5" 2>&1 || { tail -5 "$tmp/s5" >&2; bad "make fss failed"; }
np=$(grep -c "pass1.sh .*tiny_n_200/samples/s0[1-5].gran" "$tmp/s5" || true)
cell300=$(awk '$1 == "300" && $2 == "cell_over_Dmax" { print $3 }' "$tmp/figroot/fss/summary.txt")
want300=$(awk -v d="$(cat "$tmp/out/dmax.txt")" '$1 == "cell" { c += sqrt($2 * $3); k++ } END { printf "%.6g", c / k / d }' "$tmp/out"/samples/*.info)
[ "$np" = 5 ] && ! grep -q "pass1.sh .*tiny/samples" "$tmp/s5" && [ "$cell300" = "$want300" ] && [ -s "$tmp/figroot/fss/fss.png" ] &&
    ok "make fss: 5 new runs of 200 grains only, cell edges in D_max, figure" ||
    bad "make fss: $np runs of 200 grains, cell $cell300 (expected $want300)"
# make systematics: the settings already run cost nothing; the fit choices refit the
# baseline's means; one row per variant and their shifts from the baseline.
"${st[@]}" -j2 systematics SYS_VARIANTS="window_1e-5" > "$tmp/s6" 2>&1 || { tail -5 "$tmp/s6" >&2; bad "make systematics failed"; }
rows=$(awk '/^#/ || NF == 0 { next } { print $1 }' "$tmp/systematics.txt" | paste -sd' ')
same_ecv=$(awk '!/^#/ && NF { print $2 }' "$tmp/systematics.txt" | sort -u | wc -l)
[ "$rows" = "baseline window_1e-5 fit_lmin2 fit_norm-mesh fit_line window_1e-5 fit_lmin2 fit_norm-mesh fit_line" ] &&
    ! grep -q -e "window.sh" -e "pass1.sh" "$tmp/s6" && [ -s "$tmp/figroot/systematics/systematics.png" ] &&
    ok "make systematics: one row per variant, the shifts, the figure, no DEM run" ||
    bad "make systematics: rows '$rows'"

if [ "$fails" -gt 0 ]; then echo "pipeline: $fails failed" >&2; exit 1; fi
echo "pipeline: all passed"
