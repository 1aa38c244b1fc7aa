#!/usr/bin/env bash
# Pass 2, K successive strain windows of one sample from ONE resume (issue 26): resume
# the sample's pass-1 run from the latest kept checkpoint at or below the stage's eps1
# (as pipelines/window.sh), take the pairs (e + k W, e + (k + 1) W) for k = 0 .. K-1
# (gran-biaxial --snap-at with K targets: each a the first step at or past its target,
# each b the first step at a + W, so successive windows overlap by at most one step),
# and write the K triangle tables OUT-k1.tri ... OUT-kK.tri. Window 1 is the window of
# window.sh at the same stage (same resume, same target). The snapshots are temporary.
# usage: windows.sh BIN SAMPLE CKPT_DIR STAGE_FILE W K OUT THREADS GRAD_OPTIONS [DEM OPTION]...
set -euo pipefail
# shellcheck source=pipelines/ckpt_lookup.sh
. "$(dirname "$0")/ckpt_lookup.sh"   # ckpt_start
bin=$1 sample=$2 ckdir=$3 e=$(cat "$4") w=$5 k=$6 out=$7 threads=$8 grad_options=$9
shift 9
case $k in ''|*[!0-9]*|0) echo "windows.sh: K must be a positive integer (got '$k')" >&2; exit 2 ;; esac
mkdir -p "$(dirname "$out")"
tmp=$(mktemp -d "$(dirname "$out")/.windows.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
ckpt_start "$ckdir" "$e" "$sample" "$@"   # sets start, dem_options
# The targets: the first is the stage's eps1 as written (so window 1 is window.sh's).
targets=$(awk -v e="$e" -v w="$w" -v k="$k" 'BEGIN { printf "%s", e; for (i = 1; i < k; i++) printf ",%.9g", e + i * w }')
until=$(awk -v e="$e" -v w="$w" -v k="$k" 'BEGIN { printf "%.9g", e + (k + 0.02) * w + 2e-5 }')
"$bin/gran-biaxial" "${start[@]}" --until "$until" --curve "$tmp/curve.txt" --curve-every 1 \
    --snap-at "$targets" --window "$w" --snap-dir "$tmp/snap" --threads "$threads" "${dem_options[@]}" -q
# The pairs in target order: "a b" per line.
awk '/^#/ { if ($2 == "file") for (i = 2; i <= NF; i++) c[$i] = i - 1; next }
    NF { t = $c["target"]; if (!(t in seen)) { seen[t] = 1; order[++n] = t } f[t, $c["role"]] = $c["file"] }
    END { for (i = 1; i <= n; i++) { if (!((order[i], "a") in f) || !((order[i], "b") in f)) exit 1; print f[order[i], "a"], f[order[i], "b"] } }' \
    "$tmp/snap/index.txt" > "$tmp/pairs" || { echo "windows.sh: $tmp/snap/index.txt: a target without its pair" >&2; exit 1; }
[ "$(wc -l < "$tmp/pairs")" = "$k" ] || { echo "windows.sh: $(wc -l < "$tmp/pairs") pairs for $k targets" >&2; exit 1; }
i=0
while read -r a b; do
    i=$((i + 1))
    # shellcheck disable=SC2086 # GRAD_OPTIONS is a list of words
    "$bin/gran-diff" "$tmp/snap/$a" "$tmp/snap/$b" | "$bin/gran-grad" - $grad_options -q -o "$tmp/k$i.tri"
done < "$tmp/pairs"
for i in $(seq 1 "$k"); do mv "$tmp/k$i.tri" "$out-k$i.tri"; done
