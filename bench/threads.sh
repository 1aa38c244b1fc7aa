#!/usr/bin/env bash
# One thread against --threads 2 for two builds side by side (issue 28): gran-biaxial at the
# method's strain per step on SAMPLE, the runs interleaved (build, then threads, REPEATS
# times) so that a change of the machine's load falls on all four; medians of the wall
# time (start-up included), and what the thread governor chose in the new build's runs.
#   bench/threads.sh REF_BIN_DIR NEW_BIN_DIR SAMPLE STEPS REPEATS
set -euo pipefail
ref=$1 new=$2 sample=$3 steps=$4 reps=$5
until=$(awk -v s="$steps" 'BEGIN { printf "%.12g", (s - 0.5) * 8.5e-9 }')
f=$(mktemp)
trap 'rm -f "$f"' EXIT
echo "# gran-biaxial $(basename "$sample"), $steps steps at --strain-per-step 8.5e-9, Gear; medians of $reps interleaved runs (wall, start-up included)"
echo "# machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; load average at the start: $(cut -d' ' -f1-3 /proc/loadavg)"
for r in $(seq "$reps"); do
    for b in ref new; do
        for t in 1 2; do
            bin=$ref
            [ "$b" = new ] && bin=$new
            a=$(date +%s.%N)
            msg=$("$bin/gran-biaxial" "$sample" --curve /dev/null --strain-per-step 8.5e-9 --threads "$t" \
                --until "$until" 2>&1 | sed -n 's/^gran-biaxial: \(.*steps on.*\)/\1/p')
            e=$(date +%s.%N)
            echo "$b $t $(echo "$e - $a" | bc -l) ${msg:-}" >> "$f"
        done
    done
done
echo "# build threads median_wall_s runs"
for b in ref new; do
    for t in 1 2; do
        med=$(awk -v b=$b -v t=$t '$1 == b && $2 == t { print $3 }' "$f" | sort -g |
            awk '{ v[NR] = $1 } END { printf "%.3f", v[int((NR + 1) / 2)] }')
        echo "$b $t $med $(awk -v b=$b -v t=$t '$1 == b && $2 == t { printf "%.2f ", $3 }' "$f")"
    done
done
awk '$1 == "new" && $2 == 2 { $1 = $2 = $3 = ""; sub(/^ +/, ""); print "# new, 2 threads: " $0 }' "$f"
echo "# load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
