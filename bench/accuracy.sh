#!/usr/bin/env bash
# Run time against error (issue 7): every setting loads the same small ensemble to
# UNTIL axial strain; errors are measured against a reference at the smallest time
# step (the method's 8.5e-9 axial strain per step) and the smallest inertial number.
#
#   bench/accuracy.sh BIN_DIR OUT_TABLE [WORK_DIR]
#   environment: N (grains, 1000), NS (samples, 3), UNTIL (0.01), QUICK=1 (fewer settings)
set -euo pipefail
bin=$1 out=$2 work=${3:-build/bench/accuracy}
N=${N:-1000} NS=${NS:-3} UNTIL=${UNTIL:-0.01}
STAGE=${STAGE:-0.003} CGW=${CGW:-5e-5}
curve_error=${CURVE_ERROR:-build/release/curve_error}
mkdir -p "$work"
TIMEFORMAT='%R %U'

for s in $(seq 1 "$NS"); do
    [ -f "$work/sample-$N-$s.gran" ] || "$bin/gran-prepare" -n "$N" --seed "$s" -o "$work/sample-$N-$s.gran" -q
done

# run_setting TAG INTEGRATOR DT INERTIAL CELL_MASS DAMPING: DT is a factor or "method".
# Prints "wall_s cpu_s steps" summed over the samples, or "unstable MESSAGE".
run_setting() {
    local tag=$1 integ=$2 dt=$3 inertial=$4 mass=$5 damping=$6
    local dir="$work/$tag" wall=0 cpu=0 steps=0
    mkdir -p "$dir"
    local opts=(--integrator "$integ" --inertial "$inertial" --until "$UNTIL" --curve-every 2e-5 -q)
    if [ "$dt" = method ]; then opts+=(--strain-per-step 8.5e-9); else opts+=(--dt-factor "$dt"); fi
    [ "$mass" = default ] || opts+=(--cell-mass "$mass")
    [ "$damping" = default ] || opts+=(--damping "$damping")
    for s in $(seq 1 "$NS"); do
        if [ ! -f "$dir/cg-$s.txt" ]; then
            local t
            if ! t=$( { time "$bin/gran-biaxial" "$work/sample-$N-$s.gran" "${opts[@]}" \
                        --curve "$dir/curve-$s.txt" --snap-at "$STAGE" --window "$CGW" \
                        --snap-dir "$dir/snap-$s" 2>"$dir/err-$s.txt" ; } 2>&1 ); then
                echo "unstable $(head -1 "$dir/err-$s.txt")"
                return 0
            fi
            echo "$t" > "$dir/time-$s.txt"
            "$bin/gran-diff" "$dir/snap-$s/${STAGE}_a.gran" "$dir/snap-$s/${STAGE}_b.gran" \
                | "$bin/gran-grad" | "$bin/gran-cg" --fields div -o "$dir/cg-$s.txt"
        fi
        read -r w c < "$dir/time-$s.txt"
        wall=$(awk -v a="$wall" -v b="$w" 'BEGIN{print a+b}')
        cpu=$(awk -v a="$cpu" -v b="$c" 'BEGIN{print a+b}')
        steps=$(awk -v a="$steps" '!/^#/{last=$1} END{print a+last}' "$dir/curve-$s.txt")
    done
    echo "$wall $cpu $steps"
}

# cg_error REF_DIR TEST_DIR: RMS over levels of log(div_test/div_ref), mean over samples.
cg_error() {
    for s in $(seq 1 "$NS"); do
        paste <(grep -v '^#' "$1/cg-$s.txt") <(grep -v '^#' "$2/cg-$s.txt")
    done | awk '{n=NF/2; d=log($n*1/$(2*n)); s+=d*d; k++} END{printf "%.6g\n", sqrt(s/k)}'
}
# cg_spread DIR: RMS over levels of the sample-to-sample std of log(div).
cg_spread() {
    for s in $(seq 1 "$NS"); do grep -v '^#' "$1/cg-$s.txt" | awk -v s="$s" '{print NR, log($NF)}'; done |
        awk '{n[$1]++; m[$1]+=$2; q[$1]+=$2*$2} END{for (l in n) {v=(q[l]-m[l]*m[l]/n[l])/(n[l]-1); t+=v; k++} printf "%.6g\n", sqrt(t/k)}'
}
curves() { local d=$1 list=""; for s in $(seq 1 "$NS"); do list+="${list:+,}$d/curve-$s.txt"; done; echo "$list"; }

settings=()
add() { settings+=("$*"); }
ref="gear method 5e-5 default default"
if [ "${QUICK:-0}" = 1 ]; then
    for dt in 0.05 0.1 0.2 0.4; do add gear $dt 5e-5 default default; add verlet $dt 5e-5 default default; done
    for I in 2e-4 1e-3; do add gear 0.1 $I default default; done
else
    for dt in method 0.025 0.05 0.1 0.2 0.3 0.4 0.5 0.7; do
        [ "$dt" = method ] || add gear $dt 5e-5 default default
        add verlet $dt 5e-5 default default
    done
    for I in 1e-4 2e-4 5e-4 1e-3; do add gear 0.1 $I default default; done
    for M in 10 1000; do add gear 0.1 5e-5 $M default; done
    for Z in 0.1 0.3; do add gear 0.1 5e-5 default $Z; done
fi

tag_of() { echo "$*" | tr ' ' '_'; }
read -r _ _ _ <<<"$(run_setting "$(tag_of $ref)" $ref)"
refdir="$work/$(tag_of $ref)"
{
    echo "# run time against error: N $N, $NS samples, loaded to eps1 = $UNTIL; errors against the reference"
    echo "# ($ref: method's strain per step 8.5e-9, I = 5e-5), mean over the samples."
    echo "# err_tau_rms, err_epsv_rms: RMS differences over the curve; err_eps_cv: |shift| of the contraction peak;"
    echo "# err_tau_peak: relative change of the peak deviator; err_cg: RMS of log(div/div_ref) over the levels of"
    echo "# the multi-scale divergence at eps1 = $STAGE (window $CGW). wall_s, cpu_s: summed over the samples."
    read -r st sv sc sp <<<"$("$curve_error" --spread "$(curves "$refdir")" | grep -v '^#')"
    echo "# sample-to-sample spread (std over samples, reference setting): tau $st epsv $sv eps_cv $sc tau_peak $sp cg $(cg_spread "$refdir")"
    echo "# integrator dt_factor inertial cell_mass damping wall_s cpu_s steps err_tau_rms err_epsv_rms err_eps_cv err_tau_peak err_cg"
    for s in "$ref" "${settings[@]}"; do
        r=$(run_setting "$(tag_of $s)" $s)
        if [ "${r%% *}" = unstable ]; then echo "# unstable: $s: ${r#unstable }"; continue; fi
        e=$("$curve_error" "$(curves "$refdir")" "$(curves "$work/$(tag_of $s)")" | grep -v '^#')
        echo "$s $r $e $(cg_error "$refdir" "$work/$(tag_of $s)")"
    done
} > "$out.tmp"
mv "$out.tmp" "$out"
cat "$out"
