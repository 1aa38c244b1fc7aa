#!/usr/bin/env bash
# DEM engine benchmark: particle-steps per second of gran-biaxial (biaxial phase,
# the method's strain per step) at several N and thread counts, median of repeats,
# after subtracting the start-up time (a run of zero steps), twice: on the machine as
# found ("as-is", its load average recorded) and beside two busy processes that the
# script starts and stops itself ("busy2": two `yes > /dev/null`). cpu_s (user +
# system time, same subtraction) is the engine's own cost.
# The samples of 2 500 and 10 000 grains are prepared once with loose equilibrium
# tolerances (speed does not depend on how well the packing is equilibrated); the
# larger ones tile the 2 500-grain sample (bench/stability tile): 4 x 4 and 9 x 9.
#   bench/md.sh BIN_DIR STABILITY_BIN WORK_DIR OUT_FILE [REPEATS]
set -euo pipefail
# OpenMP's wait policy is left to the environment; the engine chooses between one thread
# and --threads from measured step times (lib/dem/threads.hpp), which is what keeps two
# threads from running slower than one beside busy processes.
bin=$1 stab=$2 work=$3 out=$4 reps=${5:-3}
mkdir -p "$work"
declare -A steps=([2500]=16000 [10000]=4000 [40000]=1000 [202500]=200)
declare -A tile=([40000]=4 [202500]=9)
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
busy=()
stop_busy() { for p in "${busy[@]}"; do kill "$p" 2>/dev/null || true; done; busy=(); }
trap 'stop_busy; rm -f "$tmp" "$tfile"' EXIT
{
    echo "# gran-biaxial, --strain-per-step 8.5e-9, Gear, mu 1, OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-default}; wall_s is the median of $reps runs minus start-up"
    echo "# load average at the start: $(cut -d' ' -f1-3 /proc/loadavg); $(nproc) cores"
    echo "# N threads beside steps wall_s particle_steps_per_s cpu_s cpu_particle_steps_per_s"
} > "$tmp"
sample_for() {
    local n=$1 sample="$work/bench-$1.gran"
    if [ ! -f "$sample" ]; then
        if [ -n "${tile[$n]:-}" ]; then
            sample_for 2500 >/dev/null
            echo "bench-md: tiling $n grains" >&2
            "$stab" "$work/bench-2500.gran" tile "${tile[$n]}" "$sample" >&2
        else
            echo "bench-md: preparing $n grains" >&2
            "$bin/gran-prepare" -n "$n" --seed 1 -q --tol-stress 1e-2 --tol-ke 1e-6 --tol-force 1e-2 -o "$sample"
        fi
    fi
    echo "$sample"
}
measure() { # beside-label
    for n in ${NS:-2500 10000 40000 202500}; do
        sample=$(sample_for "$n")
        s=${steps[$n]}
        until=$(awk -v s="$s" 'BEGIN { printf "%.12g", (s - 0.5) * 8.5e-9 }')
        # The repeats alternate one and two threads, so that a change of the machine's
        # load during the measurement falls on both (beside busy processes a run's share
        # of the cores varies by 30 % from one run to the next).
        declare -A base=() runs=()
        for r in $(seq "$reps"); do
            for t in 1 2; do
                args=(--curve /dev/null --strain-per-step 8.5e-9 --threads "$t" -q)
                base[$t]+="$(timed "$bin/gran-biaxial" "$sample" --until 0 "${args[@]}")"$'\n'
                runs[$t]+="$(timed "$bin/gran-biaxial" "$sample" --until "$until" "${args[@]}")"$'\n'
            done
        done
        for t in 1 2; do
            bw=$(awk 'NF { print $1 }' <<<"${base[$t]}" | median) bc_=$(awk 'NF { print $2 }' <<<"${base[$t]}" | median)
            wall=$(awk -v b="$bw" 'NF { print $1 - b }' <<<"${runs[$t]}" | median)
            cpu=$(awk -v b="$bc_" 'NF { print $2 - b }' <<<"${runs[$t]}" | median)
            rate=$(awk -v n="$n" -v s="$s" -v w="$wall" 'BEGIN { printf "%.4g", n * s / w }')
            crate=$(awk -v n="$n" -v s="$s" -v w="$cpu" 'BEGIN { printf "%.4g", n * s / w }')
            printf "%s %s %s %s %.4g %s %.4g %s\n" "$n" "$t" "$1" "$s" "$wall" "$rate" "$cpu" "$crate" | tee -a "$tmp" >&2
        done
    done
}
measure as-is
for k in 1 2; do yes > /dev/null & busy+=($!); done
measure busy2
stop_busy
echo "# load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$tmp"
mv "$tmp" "$out"
rm -f "$tfile"
trap - EXIT
