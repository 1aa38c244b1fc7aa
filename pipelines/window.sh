#!/usr/bin/env bash
# Pass 2, one strain window of one sample: resume the sample's pass-1 run from the
# latest kept checkpoint at or below the stage's eps1 (exact resume), take the pair
# (eps1, eps1 + W), and write the triangle table of its displacement gradients.
# The snapshots are temporary; only the triangle table is kept.
# usage: window.sh BIN SAMPLE CKPT_DIR STAGE_FILE W OUT.tri THREADS GRAD_OPTIONS [DEM OPTION]...
#   (GRAD_OPTIONS: one word of gran-grad options, e.g. '--rattlers keep'; the DEM
#   options are those of pass 1; they apply when the window starts from the sample
#   itself, the stage lying before the first checkpoint)
set -euo pipefail
# shellcheck source=pipelines/ckpt_lookup.sh
. "$(dirname "$0")/ckpt_lookup.sh"   # ckpt_start
bin=$1 sample=$2 ckdir=$3 e=$(cat "$4") w=$5 out=$6 threads=$7 grad_options=$8
shift 8
mkdir -p "$(dirname "$out")"
tmp=$(mktemp -d "$(dirname "$out")/.window.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
ckpt_start "$ckdir" "$e" "$sample" "$@"   # sets start, dem_options
# Run a little past eps1 + W: snapshot a is the first step with eps1 >= e, b the
# first with eps1 >= eps1(a) + W.
until=$(awk -v e="$e" -v w="$w" 'BEGIN { printf "%.9g", e + 1.02 * w + 2e-5 }')
"$bin/gran-biaxial" "${start[@]}" --until "$until" --curve "$tmp/curve.txt" --curve-every 1 \
    --snap-at "$e" --window "$w" --snap-dir "$tmp/snap" --threads "$threads" "${dem_options[@]}" -q
pair=$(awk '/^#/ { if ($2 == "file") for (i = 2; i <= NF; i++) c[$i] = i - 1; next }
    NF { r[$c["role"]] = $c["file"] } END { if (!("a" in r) || !("b" in r)) exit 1; print r["a"], r["b"] }' \
    "$tmp/snap/index.txt") || { echo "window.sh: $tmp/snap/index.txt: no snapshot pair" >&2; exit 1; }
set -- $pair
# shellcheck disable=SC2086 # GRAD_OPTIONS is a list of words
"$bin/gran-diff" "$tmp/snap/$1" "$tmp/snap/$2" | "$bin/gran-grad" - $grad_options -q -o "$tmp/tri"
mv "$tmp/tri" "$out"
