#!/usr/bin/env bash
# Preparation benchmark (issue 11): gran-prepare --method fire against --method md on
# the same seeds. Per sample: CPU s (user + system, /usr/bin/time: the machine is
# shared), iterations or steps, and the packing's structure from bench/packing_stats;
# per method and N the mean and standard deviation, and the difference of the means
# in units of its standard error. Then the biaxial curves loaded from either kind of
# sample (eps_cv, eps_peak, tau_peak, mean and standard error over the samples).
#   bench/prepare.sh BIN_DIR BENCH_BIN_DIR WORK_DIR OUT_FILE
# Environment: SEEDS_SMALL (1..10), SEEDS_LARGE (1001..1003), N_SMALL (2500),
# N_LARGE (10000), BIG ("45000 1": one FIRE timing at that N and seed; empty: none),
# BIAX_SEEDS (1..6, a subset of SEEDS_SMALL), JOBS (2: runs side by side).
set -euo pipefail
bin=$1 bbin=$2 work=$3 out=$4
seeds_small=${SEEDS_SMALL:-$(seq -s ' ' 1 10)}
seeds_large=${SEEDS_LARGE:-1001 1002 1003}
n_small=${N_SMALL:-2500} n_large=${N_LARGE:-10000}
big=${BIG-45000 1}
biax_seeds=${BIAX_SEEDS:-1 2 3 4 5 6}
jobs=${JOBS:-2}
biax_args="--until 0.012 --inertial 5e-5 --integrator verlet --curve-every 5e-5"
mkdir -p "$work"
export bin work

# One preparation: WORK/METHOD-N-SEED.{gran,err,time}; skipped when already there.
prep_one() {
    local method=$1 n=$2 seed=$3 base="$work/$1-$2-$3"
    [ -f "$base.gran" ] && [ -f "$base.time" ] && return 0
    /usr/bin/time -o "$base.time.tmp" -f "%U %S %e" "$bin/gran-prepare" -n "$n" --seed "$seed" \
        --method "$method" -o "$base.gran" 2> "$base.err"
    mv "$base.time.tmp" "$base.time"
}
biax_one() {
    local method=$1 n=$2 seed=$3 base="$work/$1-$2-$3"
    [ -f "$base.curve" ] && return 0
    /usr/bin/time -o "$base.btime.tmp" -f "%U %S %e" "$bin/gran-biaxial" "$base.gran" $BIAX_ARGS \
        --curve "$base.curve.tmp" -q
    mv "$base.btime.tmp" "$base.btime"
    mv "$base.curve.tmp" "$base.curve"
}
export -f prep_one biax_one
export BIAX_ARGS="$biax_args"

{
    for m in fire md; do
        for s in $seeds_small; do echo "$m $n_small $s"; done
        for s in $seeds_large; do echo "$m $n_large $s"; done
    done
    if [ -n "$big" ]; then echo "fire $big"; fi
} | xargs -P "$jobs" -L 1 bash -c 'echo "bench-prepare: $0 $1 $2" >&2; prep_one "$0" "$1" "$2"'
for m in fire md; do for s in $biax_seeds; do echo "$m $n_small $s"; done; done |
    xargs -P "$jobs" -L 1 bash -c 'echo "bench-prepare: biaxial $0 $1 $2" >&2; biax_one "$0" "$1" "$2"'

tmp=$(mktemp)
trap 'rm -f "$tmp" "$tmp.rows"' EXIT
# Per-sample rows.
{
    for m in fire md; do
        for n in $n_small $n_large; do
            if [ "$n" = "$n_small" ]; then seeds=$seeds_small; else seeds=$seeds_large; fi
            for s in $seeds; do
                base="$work/$m-$n-$s"
                cpu=$(awk '{ print $1 + $2 }' "$base.time")
                its=$(grep -o '\(iterations\|steps\) [0-9]*' "$base.err" | awk '{ print $2 }')
                stats=$("$bbin/packing_stats" "$base.gran" | tail -1 | cut -d' ' -f3-)
                echo "$m $n $s $cpu $its $stats"
            done
        done
    done
    if [ -n "$big" ]; then
        set -- $big
        base="$work/fire-$1-$2"
        cpu=$(awk '{ print $1 + $2 }' "$base.time")
        its=$(grep -o 'iterations [0-9]*' "$base.err" | awk '{ print $2 }')
        stats=$("$bbin/packing_stats" "$base.gran" | tail -1 | cut -d' ' -f3-)
        echo "fire $1 $2 $cpu $its $stats"
    fi
} > "$tmp.rows"

cols="cpu_s iters phi z z_nr rattlers rattlers3 sxx syy max_unb max_unb_ratio"
{
    echo "# gran-prepare --method fire | md (defaults otherwise: sigma3 1, kappa 1000, --tol-stress 1e-3, --tol-force 1e-3; md also --tol-ke 1e-8)"
    echo "# produced by: make bench-prepare (bench/prepare.sh); CPU s = user + system of /usr/bin/time, $jobs jobs side by side on the shared machine"
    echo "# iters: FIRE iterations (fire) or time steps (md); phi packing fraction; z = 2 contacts / N; z_nr the same without rattlers;"
    echo "# rattlers: fraction of grains left with < 2 contacts after iterative removal (rattlers3: < 3); sxx syy contact stress;"
    echo "# max_unb: largest |net force| on a grain (sigma3 D_min), max_unb_ratio: the same over the mean contact normal force"
    echo "#"
    echo "# per sample"
    echo "# method n seed $cols"
    cat "$tmp.rows"
    echo "#"
    echo "# per method and N: mean and standard deviation over the seeds"
    echo "# method n nsamp stat $cols"
    awk -v cols="$cols" '
        { k = $1 " " $2; if (!(k in cnt)) order[++nk] = k; cnt[k]++
          for (c = 4; c <= NF; c++) { s[k, c] += $c; q[k, c] += $c * $c } nf = NF }
        END {
            for (o = 1; o <= nk; o++) {
                k = order[o]; m = ""; d = ""
                for (c = 4; c <= nf; c++) {
                    mu = s[k, c] / cnt[k]; var = cnt[k] > 1 ? (q[k, c] - cnt[k] * mu * mu) / (cnt[k] - 1) : 0
                    if (var < 0) var = 0
                    m = m sprintf(" %.6g", mu); d = d sprintf(" %.3g", sqrt(var))
                }
                print k, cnt[k], "mean" m; print k, cnt[k], "sd" d
            }
        }' "$tmp.rows"
    echo "#"
    echo "# fire - md: difference of the means, and that difference over its standard error sqrt(sd_f^2/n_f + sd_m^2/n_m)"
    echo "# n stat $cols"
    awk '
        { k = $1 " " $2; cnt[k]++; ns[$2] = 1
          for (c = 4; c <= NF; c++) { s[k, c] += $c; q[k, c] += $c * $c } nf = NF }
        END {
            for (n in ns) {
                f = "fire " n; m = "md " n
                if (!(f in cnt) || !(m in cnt) || cnt[f] < 2 || cnt[m] < 2) continue
                d = ""; z = ""
                for (c = 4; c <= nf; c++) {
                    mf = s[f, c] / cnt[f]; mm = s[m, c] / cnt[m]
                    vf = (q[f, c] - cnt[f] * mf * mf) / (cnt[f] - 1); vm = (q[m, c] - cnt[m] * mm * mm) / (cnt[m] - 1)
                    if (vf < 0) vf = 0
                    if (vm < 0) vm = 0
                    se = sqrt(vf / cnt[f] + vm / cnt[m])
                    d = d sprintf(" %.4g", mf - mm); z = z (se > 0 ? sprintf(" %.2f", (mf - mm) / se) : " -")
                }
                print n, "diff" d; print n, "diff/se" z
            }
        }' "$tmp.rows" | sort -n
    echo "#"
    echo "# biaxial test from either preparation: gran-biaxial SAMPLE $biax_args, N = $n_small, seeds $biax_seeds"
    echo "# per sample: eps_cv = eps1 at the maximum of epsv, eps_peak at the maximum of tau, tau_peak, after a running mean over +-1e-3 in eps1; cpu_s of the loading"
    echo "# method seed eps_cv eps_peak tau_peak cpu_s"
    for m in fire md; do
        for s in $biax_seeds; do
            base="$work/$m-$n_small-$s"
            awk -v m="$m" -v s="$s" -v w=1e-3 -v cpu="$(awk '{ print $1 + $2 }' "$base.btime")" '
                /^#/ { if ($2 == "step") for (i = 2; i <= NF; i++) col[$i] = i - 1; next }
                NF { n++; e[n] = $col["eps1"]; v[n] = $col["epsv"]; t[n] = $col["tau"] }
                END {
                    bv = bt = -1e300
                    for (i = 1; i <= n; i++) {
                        sv = st = 0; c = 0
                        for (j = 1; j <= n; j++) if (e[j] >= e[i] - w && e[j] <= e[i] + w) { sv += v[j]; st += t[j]; c++ }
                        if (sv / c > bv) { bv = sv / c; ecv = e[i] }
                        if (st / c > bt) { bt = st / c; ep = e[i] }
                    }
                    printf "%s %s %.5g %.5g %.5g %.2f\n", m, s, ecv, ep, bt, cpu
                }' "$base.curve"
        done
    done > "$tmp.biax"
    cat "$tmp.biax"
    echo "# per method: mean and standard error over the samples; then fire - md over the combined standard error"
    echo "# method stat eps_cv eps_peak tau_peak"
    awk '
        { k = $1; cnt[k]++; for (c = 3; c <= 5; c++) { s[k, c] += $c; q[k, c] += $c * $c } }
        END {
            for (k in cnt) for (c = 3; c <= 5; c++) {
                mu[k, c] = s[k, c] / cnt[k]; v = (q[k, c] - cnt[k] * mu[k, c] ^ 2) / (cnt[k] - 1)
                se[k, c] = sqrt((v > 0 ? v : 0) / cnt[k])
            }
            split("fire md", ms, " ")
            for (i = 1; i <= 2; i++) {
                k = ms[i]
                printf "%s mean %.5g %.5g %.5g\n%s stderr %.3g %.3g %.3g\n", k, mu[k, 3], mu[k, 4], mu[k, 5], k, se[k, 3], se[k, 4], se[k, 5]
            }
            d = ""; z = ""
            for (c = 3; c <= 5; c++) {
                e = sqrt(se["fire", c] ^ 2 + se["md", c] ^ 2)
                d = d sprintf(" %.4g", mu["fire", c] - mu["md", c]); z = z sprintf(" %.2f", e > 0 ? (mu["fire", c] - mu["md", c]) / e : 0)
            }
            print "fire-md diff" d; print "fire-md diff/se" z
        }' "$tmp.biax"
} > "$tmp"
rm -f "$tmp.biax"
mkdir -p "$(dirname "$out")"
mv "$tmp" "$out"
trap - EXIT
rm -f "$tmp.rows"
cat "$out"
