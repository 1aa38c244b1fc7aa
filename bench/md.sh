#!/usr/bin/env bash
# DEM engine benchmark: particle-steps per second of gran-biaxial (biaxial phase,
# the method's strain per step) at several N and thread counts, median of repeats,
# after subtracting the start-up time (a run of zero steps).
#   bench/md.sh BIN_DIR WORK_DIR OUT_FILE [REPEATS]
set -euo pipefail
bin=$1 work=$2 out=$3 reps=${4:-3}
mkdir -p "$work"
declare -A steps=([2500]=16000 [10000]=4000 [45000]=1000)
now() { date +%s.%N; }
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
{
    echo "# gran-biaxial, --strain-per-step 8.5e-9, Gear, mu 1; wall_s is the median of $reps runs minus start-up"
    echo "# N threads steps wall_s particle_steps_per_s"
} > "$tmp"
for n in 2500 10000 45000; do
    sample="$work/bench-$n.gran"
    if [ ! -f "$sample" ]; then
        echo "bench-md: preparing $n grains" >&2
        "$bin/gran-prepare" -n "$n" --seed 1 --threads 2 -q -o "$sample"
    fi
    s=${steps[$n]}
    until=$(awk -v s="$s" 'BEGIN { printf "%.12g", (s - 0.5) * 8.5e-9 }')
    for t in 1 2; do
        base=$(for r in $(seq "$reps"); do
            a=$(now); "$bin/gran-biaxial" "$sample" --until 0 --curve /dev/null --strain-per-step 8.5e-9 --threads "$t" -q
            b=$(now); echo "$b - $a" | bc -l; done | median)
        wall=$(for r in $(seq "$reps"); do
            a=$(now); "$bin/gran-biaxial" "$sample" --until "$until" --curve /dev/null --strain-per-step 8.5e-9 --threads "$t" -q
            b=$(now); echo "$b - $a - $base" | bc -l; done | median)
        rate=$(awk -v n="$n" -v s="$s" -v w="$wall" 'BEGIN { printf "%.4g", n * s / w }')
        printf "%s %s %s %.4g %s\n" "$n" "$t" "$s" "$wall" "$rate" | tee -a "$tmp" >&2
    done
done
mv "$tmp" "$out"
trap - EXIT
