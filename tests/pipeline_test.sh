#!/usr/bin/env bash
# The figure pipelines end to end at SCALE=tiny (two 300-grain samples), in a
# temporary folder: every figure and the summary are produced, the numbers match
# the golden files numerically, a second run does nothing, fig4 alone plans no work
# it does not need, and deleting one window recomputes only what depends on it.
# The awk helpers are checked first against synthetic inputs with known answers.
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
awk -v de=1e-4 -v smooth=5e-4 -v mean="$tmp/mean.txt" -f "$P/ensemble_curve.awk" "$tmp"/c?.txt > "$tmp/peaks.txt"
ecv=$(awk '$1 == "eps_cv" { print $2 }' "$tmp/peaks.txt") epk=$(awk '$1 == "eps_peak" { print $2 }' "$tmp/peaks.txt")
if near "$ecv" 0.005 1e-4 && near "$epk" 0.008 1e-4; then ok "ensemble_curve: maxima at 0.005 and 0.008"; else bad "ensemble_curve: eps_cv $ecv eps_peak $epk"; fi
rows=$(awk '!/^#/' "$tmp/mean.txt" | wc -l)
[ "$rows" = 301 ] && ok "ensemble_curve: 301 mean rows" || bad "ensemble_curve: $rows mean rows, expected 301"
# A curve that has not reached its peak is refused (exit 1, a message).
awk 'NR <= 60' "$tmp/c1.txt" > "$tmp/short.txt"
if awk -v de=1e-4 -v smooth=5e-4 -v mean="$tmp/m2.txt" -f "$P/ensemble_curve.awk" "$tmp/short.txt" > /dev/null 2> "$tmp/err"; then
    bad "ensemble_curve: accepted a curve without a peak"
else grep -q "run the curves further" "$tmp/err" && ok "ensemble_curve: refuses a curve before its peak" || bad "ensemble_curve: wrong message"; fi
# Stages placed relative to the maxima; an unchanged value leaves its file untouched.
bash "$P/stages.sh" "$tmp/st" "$tmp/peaks.txt" "0.5" "0.25 0" 1e-3
if near "$(cat "$tmp/st/d0.5")" 0.0025 1e-4 && near "$(cat "$tmp/st/s0.25")" 0.006 1e-4 && near "$(cat "$tmp/st/p0")" 0.0065 1e-4; then
    ok "stages: eps_cv (1 - D), eps_peak (1 - D), eps_peak + (k - 1.5) W"
else bad "stages: d0.5 $(cat "$tmp/st/d0.5") s0.25 $(cat "$tmp/st/s0.25") p0 $(cat "$tmp/st/p0")"; fi
touch -d '2000-01-01' "$tmp/st/d0.5"
bash "$P/stages.sh" "$tmp/st" "$tmp/peaks.txt" "0.5" "0.25 0" 1e-3
[ "$(stat -c %Y "$tmp/st/d0.5")" = "$(date -d 2000-01-01 +%s)" ] && ok "stages: unchanged values keep their time stamp" || bad "stages: rewrote an unchanged stage"
# A band along x - y = const (p = 1, q = -1) of Gaussian profile, sigma = 0.03 of
# the spacing, on a 64 x 64 map of a 40 x 30 cell: FWHM = 2.3548 sigma x spacing.
awk 'BEGIN { lx = 40; ly = 30; n = 64; print "# cellsize " lx / n " " ly / n; print "# cx cy L div absdiv shear"
    for (j = 0; j < n; j++) for (i = 0; i < n; i++) { x = (i + .5) * lx / n; y = (j + .5) * ly / n
        s = x / lx - y / ly; s -= int(s); if (s < 0) s += 1; d = s - 0.6
        print x, y, 1, 0, 0, 0.01 + exp(-d * d / (2 * 0.03 ^ 2)) } }' > "$tmp/map.txt"
w=$(awk -v level=6 -f "$P/band.awk" "$tmp/map.txt")
want=$(awk 'BEGIN { print 2.3548 * 0.03 / sqrt(1 / 1600 + 1 / 900) }')
set -- $w
if [ "$4 $6" = "1 -1" ] && near "$2" "$want" 0.1; then ok "band: direction (1,-1), width $2 (expected $want)"; else bad "band: got '$w', expected width $want along (1,-1)"; fi
# Saturation: L* = 2, 4, 8, 9, 9.2 (errors 0.5): saturated from the fourth stage.
printf '# eps1 Lstar Lstar_err found\n0.001 2 0.5 1\n0.002 4 0.5 1\n0.003 8 0.5 1\n0.004 9 0.5 1\n0.005 9.2 0.5 1\n0.006 0 0 0\n' > "$tmp/cross.txt"
awk -f "$P/saturation.awk" "$tmp/cross.txt" > "$tmp/sat.txt"
if grep -qx "max_eps 0.0035" "$tmp/sat.txt" && grep -qx "saturated_from 0.004" "$tmp/sat.txt" &&
    near "$(awk '$1 == "Lsat" { print $2 }' "$tmp/sat.txt")" 9.1 1e-9; then
    ok "saturation: from the 4th stage, Lsat = 9.1"
else bad "saturation: $(tr '\n' ' ' < "$tmp/sat.txt")"; fi

# A single sample's mean table (one_mean.awk) is gran-mean's mean of two copies of
# it: the same values, zero errors (only n differs).
printf '# cell 10 10\n# level W L ncells div shear\n-1 0 1 200 0.5 0.7\n0 10 10 1 0.1 0.2\n1 5 5 4 0.2 0.3\n' > "$tmp/cg.txt"
awk -v tag=eps1=0.004 -f "$P/one_mean.awk" "$tmp/cg.txt" | awk '!/^#/ { $(NF - 1) = ""; print }' > "$tmp/one.txt"
"$bin/gran-mean" "$tmp/cg.txt" "$tmp/cg.txt" --tag eps1=0.004 | awk '!/^#/ { $(NF - 1) = ""; print }' > "$tmp/two.txt"
numdiff -q -a 1e-15 "$tmp/one.txt" "$tmp/two.txt" > /dev/null 2>&1 && ok "one_mean: gran-mean's table for a single sample" ||
    bad "one_mean differs from gran-mean: $(paste -d'|' "$tmp/one.txt" "$tmp/two.txt" | head -2)"

# --- the pipeline end to end -----------------------------------------------------
mk=(make --no-print-directory -C "$root" BIN="$bin" SCALE=tiny PIPE_OUT="$tmp/out" PIPE_FIG="$tmp/fig")
start=$(date +%s)
"${mk[@]}" -j2 figures > "$tmp/log" 2>&1 || { tail -20 "$tmp/log" >&2; bad "make figures failed"; exit 1; }
ok "make figures SCALE=tiny in $(($(date +%s) - start)) s"
missing=""
for f in fig1 fig2 fig3 fig4 fig5 fig6 fig7 fig-null; do
    for e in png pdf; do [ -s "$tmp/fig/$f.$e" ] || missing="$missing $f.$e"; done
done
[ -z "$missing" ] && ok "every figure in PNG and PDF" || bad "missing:$missing"
keys=$(awk '!/^#/ { print $1 }' "$tmp/fig/summary.txt" | paste -sd' ')
[ "$keys" = "eps_cv eps_peak rho_v nu_v rho_s nu_s eps_cs Lsat_over_Dmax band_width_over_Dmax" ] &&
    ok "summary keys" || bad "summary keys: $keys"
awk '!/^#/ && NF != 3 { exit 1 }' "$tmp/fig/summary.txt" && ok "summary rows are 'key value err'" || bad "summary rows"

# The numbers against the golden files (relative tolerance: fits are iterative).
compared="fig/summary.txt out/curves/peaks.txt out/curves/mean.txt out/div/collapse.txt out/shear/collapse.txt
    out/shear/crossover.txt out/mean/cg/d0.5-w5e-6.txt out/mean/cg/s0-w5e-6.txt out/mean/null/d0.5-w5e-6.txt
    out/mean/cg/cs-w2.4e-3.txt out/fig3/cg.txt out/band.txt"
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
[ "$nw" = 7 ] && [ "$other" = 0 ] && ! grep -q -e "fit-ec" -e "fig3" "$tmp/plan4" &&
    ok "make fig4 plans 7 windows (2 samples x 3 stages + the eps_cv map), nothing else" ||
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

if [ "$fails" -gt 0 ]; then echo "pipeline: $fails failed" >&2; exit 1; fi
echo "pipeline: all passed"
