#!/usr/bin/env bash
# Times `gran-diff A B | gran-grad | gran-cg` on synthetic binary pairs of
# N = 10 000, 45 000 and 180 000 grains (median wall time of repeated runs), each
# tool alone, and the in-process stage breakdown. Writes the report on stdout.
#
#   bench/analysis.sh BIN_DIR BENCH_BIN_DIR WORK_DIR [N...]
set -euo pipefail
bin=$(cd "$1" && pwd)
bench=$(cd "$2" && pwd)
work=$3
shift 3
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(10000 45000 180000)
mkdir -p "$work"
export PATH="$bin:$PATH"

now_ns() { date +%s%N; }
# median_ms REPEATS COMMAND...: median wall time of the command, in milliseconds.
median_ms() {
    local r=$1
    shift
    local times=()
    for ((k = 0; k < r; ++k)); do
        local t0 t1
        t0=$(now_ns)
        "$@" >/dev/null
        t1=$(now_ns)
        times+=($(((t1 - t0) / 1000)))
    done
    printf '%s\n' "${times[@]}" | sort -n | awk '{a[NR] = $1} END {printf "%.1f", a[int((NR + 1) / 2)] / 1000}'
}
pipe() { gran-diff "$1" "$2" | gran-grad | gran-cg; }

echo "# strain analysis benchmark: gran-diff A B | gran-grad | gran-cg, binary inputs"
echo "# machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
echo "# wall times in ms, median of repeated runs (the machine is shared: expect noise)"
echo "# N pipe diff grad cg pipe_us_per_grain repeats"
for n in "${sizes[@]}"; do
    a=$work/a$n.gran b=$work/b$n.gran
    [ -f "$a" ] && [ -f "$b" ] || "$bench/analysis_gen" -n "$n" --seed 1 "$a" "$b"
    r=15
    [ "$n" -gt 20000 ] && r=9
    [ "$n" -gt 100000 ] && r=5
    gran-diff "$a" "$b" -o "$work/d$n.txt"
    gran-grad "$work/d$n.txt" -o "$work/t$n.txt"
    p=$(median_ms $r pipe "$a" "$b")
    d=$(median_ms $r gran-diff "$a" "$b")
    g=$(median_ms $r gran-grad "$work/d$n.txt")
    c=$(median_ms $r gran-cg "$work/t$n.txt")
    echo "$n $p $d $g $c $(awk -v p="$p" -v n="$n" 'BEGIN {printf "%.3f", 1000 * p / n}') $r"
done
echo
echo "# where the time goes (one process, no pipes; median of 5 runs)"
for n in "${sizes[@]}"; do
    echo "## N = $n"
    "$bench/analysis_stages" --repeats 5 "$work/a$n.gran" "$work/b$n.gran"
done
