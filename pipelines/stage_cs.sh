#!/usr/bin/env bash
# The stage eps_cs: the critical strain fitted by the shear collapse (gran-collapse's
# "ec" row), printed as the makefile pipelines/figures.mk includes ($(P_O)/stages-cs.mk).
# usage: stage_cs.sh COLLAPSE > stages-cs.mk
set -euo pipefail
collapse=$1
v=$(awk '$1 == "ec" { printf "%.6g\n", $2; found = 1 } END { exit !found }' "$collapse") ||
    { echo "stage_cs.sh: $collapse: no 'ec' row" >&2; exit 1; }
echo "# The stage eps_cs of $collapse (pipelines/stage_cs.sh); made by make, re-read by it."
echo "P_STAGE_cs := $v"
