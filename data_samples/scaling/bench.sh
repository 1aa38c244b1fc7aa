#!/usr/bin/env bash
# Times gran-mean, gran-collapse (fixed ec, fitted ec, bootstrap) and gran-crossover on the
# synthetic ensemble of this folder: median wall time of 5 runs each (make bench-scaling).
set -euo pipefail
shopt -s inherit_errexit
here=$(cd "$(dirname "$0")" && pwd)
bin=$(cd "${BIN:-bin}" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
median() { # command...: median wall seconds of 5 runs
    local t=()
    for i in 1 2 3 4 5; do
        local s=$(date +%s.%N)
        "$@" > /dev/null
        t+=($(awk -v a="$s" -v b="$(date +%s.%N)" 'BEGIN { printf "%.4f", b - a }'))
    done
    printf '%s\n' "${t[@]}" | sort -g | sed -n 3p
}
for e in 0.005 0.01 0.015 0.02 0.025 0.032; do
    "$bin/gran-mean" --tag eps1=$e --per-sample ps-$e.txt "$here"/cg-$e-s*.txt > m-$e.txt
done
cat m-*.txt > long.txt
cat ps-*.txt > samples.txt
printf '%-58s %s\n' step seconds
printf '%-58s %s\n' "gran-mean (6 tables)" "$(median "$bin/gran-mean" --tag eps1=0.01 "$here"/cg-0.01-s*.txt)"
printf '%-58s %s\n' "gran-collapse --ec 0.03 (5 curves, grid 41x41)" "$(median "$bin/gran-collapse" long.txt --y shear --ec 0.03 --max-eps 0.03)"
printf '%-58s %s\n' "gran-collapse --fit-ec (grid 41x41x20)" "$(median "$bin/gran-collapse" long.txt --y shear --fit-ec --max-eps 0.03)"
printf '%-58s %s\n' "gran-collapse --fit-ec --threads 2" "$(median "$bin/gran-collapse" long.txt --y shear --fit-ec --max-eps 0.03 --threads 2)"
printf '%-58s %s\n' "gran-collapse --ec 0.03 --bootstrap 200" "$(median "$bin/gran-collapse" long.txt --y shear --ec 0.03 --max-eps 0.03 --bootstrap 200 --samples samples.txt)"
printf '%-58s %s\n' "gran-crossover (5 curves)" "$(median "$bin/gran-crossover" long.txt --y shear --max-eps 0.03)"
