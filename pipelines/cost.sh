#!/usr/bin/env bash
# The estimated CPU time of what a study still needs (make pipe-cost), from the C++
# cost model (lib/dem/plan: gran-prepare --plan, gran-biaxial --plan) and nothing else:
# the jobs to do are read from standard input, one "KIND GRAINS todo TOTAL" line per
# kind and sample size (KIND prep, run: pass 1 to EPS, window: a window re-running the
# strain WSTRAIN from its checkpoint, window:S one re-running the strain S; todo of the
# TOTAL jobs still to do).
# usage: cost.sh NAME BIN "PREP_OPTIONS" "DEM_OPTIONS" D_MAX EPS WSTRAIN [RATE] < JOBS
#   D_MAX, RATE: empty for the tools' defaults. Prints one line:
#   NAME: estimated M CPU min (preparation a, pass 1 b, windows c; ...)
set -euo pipefail
name=$1 bin=$2 prep=$3 dem=$4 dmax=$5 eps=$6 wstrain=$7 rate=${8:-}
cpu() { awk '$1 == "cpu_s" { print $2; f = 1 } END { exit !f }'; }
# shellcheck disable=SC2086 # option lists
plan_run() { "$bin/gran-biaxial" --plan --plan-grains "$1" ${dmax:+--plan-d-max "$dmax"} ${rate:+--plan-rate "$rate"} \
    --until "$2" $dem | cpu; }
p=0 r=0 w=0 counts=""
while read -r kind n todo total; do
    [ -n "$kind" ] || continue
    case $kind in
    # shellcheck disable=SC2086
    prep) s=$("$bin/gran-prepare" -n "$n" $prep --plan | cpu); p=$(awk -v a="$p" -v s="$s" -v k="$todo" 'BEGIN { print a + k * s }') ;;
    run) s=$(plan_run "$n" "$eps"); r=$(awk -v a="$r" -v s="$s" -v k="$todo" 'BEGIN { print a + k * s }') ;;
    window) s=$(plan_run "$n" "$wstrain"); w=$(awk -v a="$w" -v s="$s" -v k="$todo" 'BEGIN { print a + k * s }') ;;
    window:*) s=$(plan_run "$n" "${kind#window:}"); w=$(awk -v a="$w" -v s="$s" -v k="$todo" 'BEGIN { print a + k * s }')
        kind="window:${kind#window:}" ;;
    *) echo "cost.sh: unknown kind '$kind'" >&2; exit 2 ;;
    esac
    case $kind in window:*) label="windows re-running ${kind#window:} of strain" ;; *) label=${kind}s ;; esac
    counts="$counts${counts:+, }$todo of $total $label ($n grains)"
done
awk -v name="$name" -v p="$p" -v r="$r" -v w="$w" -v c="$counts" 'BEGIN {
    printf "%s: estimated %.0f CPU min (preparation %.0f, pass 1 %.0f, windows %.0f; to do: %s)\n",
        name, (p + r + w) / 60, p / 60, r / 60, w / 60, c }'
