#!/usr/bin/env bash
# The stage eps_cs: the critical strain fitted by the shear collapse (gran-collapse's
# "ec" row), written to DIR/cs only when its value changes.
# usage: stage_cs.sh DIR COLLAPSE
set -euo pipefail
dir=$1 collapse=$2
mkdir -p "$dir"
v=$(awk '$1 == "ec" { printf "%.6g\n", $2; found = 1 } END { exit !found }' "$collapse") ||
    { echo "stage_cs.sh: $collapse: no 'ec' row" >&2; exit 1; }
[ -f "$dir/cs" ] && [ "$(cat "$dir/cs")" = "$v" ] && exit 0
# make has already read the old time stamp in this run (see stages.sh): say so.
[ -f "$dir/cs" ] && echo "stage_cs.sh: stage cs moved from $(cat "$dir/cs") to $v: run make again to recompute its windows (until make -q is quiet)" >&2
echo "$v" > "$dir/cs.tmp.$$" && mv "$dir/cs.tmp.$$" "$dir/cs"
