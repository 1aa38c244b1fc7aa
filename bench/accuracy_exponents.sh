#!/usr/bin/env bash
# Run time against error on what the figures report (issue 11, section 2): the
# study's analysis (SCALE=acc-INTEGRATOR-C of pipelines/figures.mk: 16 samples of
# 2 500 grains at the paper's physics, the same samples for every setting) run at
# the current default and at faster candidates; each summary key is compared with
# the reference setting's, in units of the reference's statistical error.
#
#   bench/accuracy_exponents.sh OUT_TABLE REFERENCE SETTING...
#   (a setting is INTEGRATOR-C, for example gear-0.1; make -j$JOBS per setting)
set -euo pipefail
out=$1 ref=$2
shift 2
settings=("$ref" "$@")
jobs=${JOBS:-2}
# The shared samples first, so that no setting's CPU time includes them.
make -s -j"$jobs" SCALE=acc-"$ref" acc-samples
for s in "${settings[@]}"; do
    f=out/acc-$s/cpu.txt
    mkdir -p "out/acc-$s"
    if [ ! -f "$f" ] || [ ! -f "out/acc-$s/figures/summary.txt" ]; then
        # CPU of every process the make runs (user + system), and its wall time.
        /usr/bin/time -f '%e %U %S' -o "$f.tmp" make -s -j"$jobs" SCALE=acc-"$s" out/acc-"$s"/figures/summary.txt
        mv "$f.tmp" "$f"
    fi
done
# The measurements first (the maxima, the slope exponents at eps_cv), then the collapses'
# optima: a rejected collapse's optimum or a bound is printed with its kind, and gets no
# shift (the difference of two optima of qualities that do not describe the data, or of two
# limits, is not an error in units of an error).
keys="eps_cv eps_peak rho_v_critical fluct_rho_v_critical rho_v nu_v rho_s nu_s eps_cs"
{
    echo "# Exponent accuracy: the study's analysis on 16 samples of 2 500 grains (I = 5e-5, mu = 1),"
    echo "# one row per setting; value(err) of each summary key, and its shift from the reference"
    echo "# ($ref) in units of the reference's error (n/a: a rejected fit's optimum, a bound or no"
    echo "# value in either setting; the kind then replaces the error). Produced by: make bench-accuracy-exponents"
    echo "# setting cpu_s wall_s $(for k in $keys; do printf '%s %s_err %s_shift ' "$k" "$k" "$k"; done)max_shift"
    for s in "${settings[@]}"; do
        read -r wall user sys < "out/acc-$s/cpu.txt"
        awk -v s="$s" -v wall="$wall" -v cpu="$(awk -v u="$user" -v y="$sys" 'BEGIN { print u + y }')" -v keys="$keys" '
            FNR == 1 { f++ }
            /^#/ || NF < 3 { next }
            function measured(val, err, kind) {
                return val ~ /^[-+0-9.eE]+$/ && err ~ /^[-+0-9.eE]+$/ && err + 0 > 0 &&
                       kind !~ /^(rejected|lower-bound|upper-bound|none)$/
            }
            f == 1 { rv[$1] = $2; re[$1] = $3; rk[$1] = $4 }
            f == 2 { v[$1] = $2; e[$1] = $3; kd[$1] = $4 }
            END {
                n = split(keys, k, " "); line = s " " cpu " " wall; mx = 0
                for (i = 1; i <= n; i++) {
                    q = k[i]
                    val = (q in v) ? v[q] : "none"
                    if (measured(rv[q], re[q], rk[q]) && measured(v[q], e[q], kd[q])) {
                        sh = (v[q] - rv[q]) / re[q]
                        if ((sh < 0 ? -sh : sh) > mx) mx = (sh < 0 ? -sh : sh)
                        line = line sprintf(" %.5g %.3g %+.2f", val, e[q], sh)
                    } else {
                        line = line sprintf(" %s %s n/a", (val ~ /^[-+0-9.eE]+$/ ? sprintf("%.5g", val) : val),
                                            ((q in kd) && kd[q] != "" ? kd[q] : "none"))
                    }
                }
                print line sprintf(" %.2f", mx)
            }' "out/acc-$ref/figures/summary.txt" "out/acc-$s/figures/summary.txt"
    done
    # The ensemble-mean maxima move by whole curve bins (P_CURVE_EVERY) and the shift
    # of any key between two settings includes the chaotic divergence of the
    # trajectories. The bias itself is measured on the samples paired: each sample's
    # own eps_cv and eps_peak (its smoothed curve, as for the ensemble), the mean
    # difference from the reference over the samples and its standard error.
    echo "#"
    echo "# paired per-sample shifts from $ref (mean over samples +- standard error):"
    echo "# setting d_eps_cv d_eps_cv_err d_eps_peak d_eps_peak_err"
    for s in "${settings[@]}"; do
        for c in out/acc-"$ref"/run/s*/curve.txt; do
            d=${c#out/acc-"$ref"/}
            for t in "$ref" "$s"; do
                "${BIN:-bin}/gran-curve" --bin 5e-5 --smooth 1e-3 "out/acc-$t/$d" |
                    awk '$1 == "eps_cv" { cv = $2 } $1 == "eps_peak" { pk = $2 } END { printf "%s %s ", cv, pk }'
            done
            echo
        done | awk -v s="$s" '{ a = $3 - $1; b = $4 - $2; sa += a; qa += a * a; sb += b; qb += b * b; n++ }
            END { ma = sa / n; mb = sb / n
                  printf "%s %.3g %.3g %.3g %.3g\n", s, ma, sqrt((qa / n - ma * ma) / (n - 1)), mb, sqrt((qb / n - mb * mb) / (n - 1)) }'
    done
} > "$out.tmp"
mv "$out.tmp" "$out"
grep -v "^# [A-Z(]" "$out" | column -t | sed 's/^/  /' >&2 || true
