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

# run_ms REPEATS COMMAND...: "median_wall_ms median_cpu_ms" of the command (CPU = user +
# system time of all its processes, which contention on a shared machine inflates less).
run_ms() {
    local r=$1
    shift
    local k TIMEFORMAT='%3R %3U %3S'
    : >"$work/time.txt"
    for ((k = 0; k < r; ++k)); do
        { time "$@" >/dev/null 2>&1; } 2>>"$work/time.txt"
    done
    awk '{ w[NR] = 1000 * $1; c[NR] = 1000 * ($2 + $3) }
        function median(a, n,    i, j, t) {
            for (i = 2; i <= n; i++) { t = a[i]; for (j = i - 1; j >= 1 && a[j] > t; j--) a[j + 1] = a[j]; a[j + 1] = t }
            return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
        }
        END { printf "%.1f %.1f\n", median(w, NR), median(c, NR) }' "$work/time.txt"
}
pipe() { gran-diff --threads "$3" "$1" "$2" | gran-grad --threads "$3" | gran-cg --threads "$3"; }
pair() { gran-grad "$1" "$2" | gran-cg; }

echo "# strain analysis benchmark: gran-diff A B | gran-grad | gran-cg, binary inputs (bench/analysis_gen)"
echo "# machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'); load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# scheduling priority (niceness) of this run: $(nice)"
echo "# median of repeated runs, milliseconds (wall clock, and CPU time = user + system of all processes)."
echo "# pipe: default threads (one per core); pipe1: --threads 1; grad_pair: gran-grad A B | gran-cg."
echo "# diff, grad, cg: each tool alone on files (default threads)."
echo "# N pipe_wall pipe_cpu pipe1_wall pipe1_cpu grad_pair_wall diff_wall grad_wall cg_wall us_per_grain repeats"
for n in "${sizes[@]}"; do
    a=$work/a$n.gran b=$work/b$n.gran
    [ -f "$a" ] && [ -f "$b" ] || "$bench/analysis_gen" -n "$n" --seed 1 "$a" "$b"
    r=21
    [ "$n" -gt 20000 ] && r=9
    [ "$n" -gt 100000 ] && r=5
    gran-diff "$a" "$b" -o "$work/d$n.txt"
    gran-grad "$work/d$n.txt" -o "$work/t$n.txt"
    read -r pw pc < <(run_ms $r pipe "$a" "$b" 0)
    read -r p1w p1c < <(run_ms $r pipe "$a" "$b" 1)
    read -r gpw _ < <(run_ms $r pair "$a" "$b")
    read -r dw _ < <(run_ms $r gran-diff "$a" "$b")
    read -r gw _ < <(run_ms $r gran-grad "$work/d$n.txt")
    read -r cw _ < <(run_ms $r gran-cg "$work/t$n.txt")
    echo "$n $pw $pc $p1w $p1c $gpw $dw $gw $cw $(awk -v p="$pw" -v n="$n" 'BEGIN {printf "%.2f", 1000 * p / n}') $r"
done
echo
echo "# where the time goes: each stage in one process, one thread (median of 7 runs, ms)"
for n in "${sizes[@]}"; do
    echo "## N = $n"
    "$bench/analysis_stages" --repeats 7 "$work/a$n.gran" "$work/b$n.gran"
done
