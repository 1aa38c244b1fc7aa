#!/usr/bin/env bash
# DEM engine benchmark: particle-steps per second of gran-biaxial (biaxial phase,
# the method's strain per step) at several N and thread counts, median of repeats,
# after subtracting the start-up time (a run of zero steps). cpu_s (user + system
# time, same subtraction) is added because the machine is shared: on one thread it
# is the figure that does not depend on the other users' load; cpu_particle_steps_per_s
# is per CPU-second (with 2 threads it equals the wall rate when the scaling is perfect
# on an idle machine).
# The samples are prepared once with loose equilibrium tolerances (speed does not
# depend on how well the packing is equilibrated).
#   bench/md.sh BIN_DIR WORK_DIR OUT_FILE [REPEATS]
set -euo pipefail
# OpenMP's wait policy is left to the environment. On an idle machine the default
# (spin, then sleep) is right: OMP_WAIT_POLICY=passive halved the 2-thread rate at
# N = 10 000 (22.9 M against 42.7 M particle-steps/s). On a shared, oversubscribed
# machine set OMP_WAIT_POLICY=passive: spinning threads then made a 2-thread run
# fifteen times slower (41 s against 2.8 s).
bin=$1 work=$2 out=$3 reps=${4:-3}
mkdir -p "$work"
declare -A steps=([2500]=16000 [10000]=4000 [45000]=1000)
now() { date +%s.%N; }
# run CMD...: prints "wall cpu" seconds
timed() {
    local a b c
    a=$(now)
    /usr/bin/time -o "$tfile" -f "%U %S" "$@" >/dev/null
    c=$(tail -1 "$tfile" | awk '{ print $1 + $2 }')
    b=$(now)
    echo "$(echo "$b - $a" | bc -l) $c"
}
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
tmp=$(mktemp)
tfile=$(mktemp)
trap 'rm -f "$tmp" "$tfile"' EXIT
{
    echo "# gran-biaxial, --strain-per-step 8.5e-9, Gear, mu 1, OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-default}; wall_s is the median of $reps runs minus start-up"
    echo "# N threads steps wall_s particle_steps_per_s cpu_s cpu_particle_steps_per_s"
} > "$tmp"
for n in ${NS:-2500 10000 45000}; do
    sample="$work/bench-$n.gran"
    if [ ! -f "$sample" ]; then
        echo "bench-md: preparing $n grains" >&2
        "$bin/gran-prepare" -n "$n" --seed 1 -q --tol-stress 1e-2 --tol-ke 1e-6 --tol-force 1e-2 -o "$sample"
    fi
    s=${steps[$n]}
    until=$(awk -v s="$s" 'BEGIN { printf "%.12g", (s - 0.5) * 8.5e-9 }')
    for t in 1 2; do
        args=(--curve /dev/null --strain-per-step 8.5e-9 --threads "$t" -q)
        base=$(for r in $(seq "$reps"); do timed "$bin/gran-biaxial" "$sample" --until 0 "${args[@]}"; done)
        runs=$(for r in $(seq "$reps"); do timed "$bin/gran-biaxial" "$sample" --until "$until" "${args[@]}"; done)
        bw=$(awk '{ print $1 }' <<<"$base" | median) bc_=$(awk '{ print $2 }' <<<"$base" | median)
        wall=$(awk -v b="$bw" '{ print $1 - b }' <<<"$runs" | median)
        cpu=$(awk -v b="$bc_" '{ print $2 - b }' <<<"$runs" | median)
        rate=$(awk -v n="$n" -v s="$s" -v w="$wall" 'BEGIN { printf "%.4g", n * s / w }')
        crate=$(awk -v n="$n" -v s="$s" -v w="$cpu" 'BEGIN { printf "%.4g", n * s / w }')
        printf "%s %s %s %.4g %s %.4g %s\n" "$n" "$t" "$s" "$wall" "$rate" "$cpu" "$crate" | tee -a "$tmp" >&2
    done
done
mv "$tmp" "$out"
rm -f "$tfile"
trap - EXIT
