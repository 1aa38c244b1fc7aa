#!/usr/bin/env bash
# strain-map.sh: render a strain field as an image with gnuplot, either per triangle
# (a `gran-grad --vertices` table) or per coarse-graining cell (a `gran-cg --map` table).
set -euo pipefail
prog=strain-map.sh
usage() {
    cat <<'USAGE'
Usage: strain-map.sh [OPTION]... INPUT FIELD OUT
Render FIELD of INPUT as a filled map of the periodic cell with a colour bar.
INPUT is a triangle table written by `gran-grad --vertices` (columns i j k cx cy area
dudx dudy dvdx dvdy x1 y1 x2 y2 x3 y3) or a per-cell map written by `gran-cg --map`
(columns cx cy L div absdiv shear, '# cellsize Wx Wy'); - reads standard input.
Triangles crossing the boundary are drawn with their periodic images, clipped to the cell.
FIELD for triangles: shear, div, absdiv, rot, dudx, dudy, dvdx, dvdy; for cells: any
column (shear, div, absdiv, L). shear = sqrt((dudx - dvdy)^2 + (dudy + dvdx)^2), the true
shear invariant; div = dudx + dvdy; rot = dvdx - dudy.
OUT: .png (pngcairo), .svg or .pdf, written atomically.

Options:
  --range LO:HI      colour range (default: 0 to the 99th percentile of FIELD; signed
                     fields (div, rot, du..) symmetric about 0 at the 99th percentile of |FIELD|)
  --title TEXT       title above the map (default: FIELD)
  --size W,H         image size (pixels for png; default 1000,1000 scaled to the cell's shape)
  --help             show this help and exit

Examples:
  gran-grad --vertices a.gran b.gran | strain-map.sh - shear shear.png
  gran-grad a.gran b.gran | gran-cg --map-level 5 --map cells.txt -o scales.txt
  strain-map.sh cells.txt div div_cells.png
USAGE
}
fail_usage() { echo "$prog: $1" >&2; echo "Try '$prog --help' for more information." >&2; exit 2; }
fail() { echo "$prog: $1" >&2; exit 1; }

range="" title="" size=""
args=()
while [ $# -gt 0 ]; do
    case $1 in
        --help) usage; exit 0 ;;
        --range) [ $# -ge 2 ] || fail_usage "--range needs LO:HI"; range=$2; shift 2 ;;
        --title) [ $# -ge 2 ] || fail_usage "--title needs TEXT"; title=$2; shift 2 ;;
        --size) [ $# -ge 2 ] || fail_usage "--size needs W,H"; size=$2; shift 2 ;;
        --) shift; args+=("$@"); break ;;
        -?*) fail_usage "unknown option '$1'" ;;
        *) args+=("$1"); shift ;;
    esac
done
[ ${#args[@]} = 3 ] || fail_usage "expected INPUT FIELD OUT"
input=${args[0]} field=${args[1]} out=${args[2]}
case $out in
    *.png) term="pngcairo" ;;
    *.svg) term="svg" ;;
    *.pdf) term="pdfcairo" ;;
    *) fail_usage "OUT must end in .png, .svg or .pdf" ;;
esac
if [ -n "$range" ] && ! [[ $range =~ ^[-+0-9.eE]+:[-+0-9.eE]+$ ]]; then fail_usage "--range must be LO:HI"; fi
if [ -n "$size" ] && ! [[ $size =~ ^[0-9]+,[0-9]+$ ]]; then fail_usage "--size must be W,H"; fi
command -v gnuplot >/dev/null || fail "gnuplot is not installed"
[ "$input" = - ] || [ -r "$input" ] || fail "$input: cannot open"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
[ "$input" = - ] && input=/dev/stdin
# Polygons (blank-line separated "x y value" vertices, periodic copies included) and a
# header file with the cell, the kind of input and the 99th percentile.
awk -v field="$field" -v poly="$tmp/poly" -v vals="$tmp/vals" -v meta="$tmp/meta" '
function die(m) { print m > "/dev/stderr"; bad = 1; exit 1 }
function emit(n, xs, ys, v,    k, sx, sy, minx, maxx, miny, maxy) {
    minx = maxx = xs[1]; miny = maxy = ys[1]
    for (k = 2; k <= n; k++) {
        if (xs[k] < minx) minx = xs[k]; if (xs[k] > maxx) maxx = xs[k]
        if (ys[k] < miny) miny = ys[k]; if (ys[k] > maxy) maxy = ys[k]
    }
    for (sx = -1; sx <= 1; sx++) for (sy = -1; sy <= 1; sy++) {
        if (sx == -1 && maxx <= xhi) continue; if (sx == 1 && minx >= xlo) continue
        if (sy == -1 && maxy <= yhi) continue; if (sy == 1 && miny >= ylo) continue
        for (k = 1; k <= n; k++) printf "%.17g %.17g %.17g\n", xs[k] + sx * lx, ys[k] + sy * ly, v > poly
        printf "\n" > poly
    }
    print v > vals
}
/^[ \t]*#/ {
    line = $0; sub(/^[ \t]*#[ \t]*/, "", line); nw = split(line, w, /[ \t]+/)
    if (!started) {
        if (w[1] == "cell") { lx = w[2]; ly = w[3] }
        else if (w[1] == "origin") { ox = w[2]; oy = w[3] }
        else if (w[1] == "cellsize") { wx = w[2]; wy = w[3] }
        header = line
    }
    next
}
NF == 0 { next }
!started {
    started = 1
    if (lx == "" || ox == "") die("missing metadata line # cell or # origin")
    xlo = ox; ylo = oy; xhi = ox + lx; yhi = oy + ly
    nc = split(header, h, /[ \t]+/)
    for (k = 1; k <= nc; k++) col[h[k]] = k
    if (("x1" in col) && ("y3" in col) && ("dudx" in col)) kind = "triangles"
    else if (("cx" in col) && wx != "") kind = "cells"
    else die("not a gran-grad --vertices table (x1 .. y3) nor a gran-cg --map table")
    if (kind == "triangles") {
        if (field !~ /^(shear|div|absdiv|rot|dudx|dudy|dvdx|dvdy)$/) die("unknown field \x27" field "\x27 for triangles")
        a = col["dudx"]; b = col["dudy"]; c = col["dvdx"]; d = col["dvdy"]
    } else if (!(field in col) || field == "cx" || field == "cy") die("no column \x27" field "\x27 in the cell map")
}
kind == "triangles" {
    if (field == "shear") v = sqrt(($a - $d) ^ 2 + ($b + $c) ^ 2)
    else if (field == "div") v = $a + $d
    else if (field == "absdiv") { v = $a + $d; if (v < 0) v = -v }
    else if (field == "rot") v = $c - $b
    else v = $(col[field])
    xs[1] = $(col["x1"]); ys[1] = $(col["y1"]); xs[2] = $(col["x2"]); ys[2] = $(col["y2"])
    xs[3] = $(col["x3"]); ys[3] = $(col["y3"]); xs[4] = xs[1]; ys[4] = ys[1]
    emit(4, xs, ys, v)
}
kind == "cells" {
    v = $(col[field]); x = $(col["cx"]); y = $(col["cy"])
    xs[1] = x - wx / 2; ys[1] = y - wy / 2; xs[2] = x + wx / 2; ys[2] = ys[1]
    xs[3] = xs[2]; ys[3] = y + wy / 2; xs[4] = xs[1]; ys[4] = ys[3]; xs[5] = xs[1]; ys[5] = ys[1]
    emit(5, xs, ys, v)
}
END {
    if (bad) exit 1
    if (!started) { print "no data rows" > "/dev/stderr"; exit 1 }
    printf "%.17g %.17g %.17g %.17g %s\n", xlo, xhi, ylo, yhi, kind > meta
}' "$input" 2>"$tmp/err" || fail "${args[0]}: $(head -1 "$tmp/err")"
read -r xlo xhi ylo yhi kind <"$tmp/meta"
signed=0
case $field in div|rot|dudx|dudy|dvdx|dvdy) signed=1 ;; esac
if [ -z "$range" ]; then
    # The 99th percentile (of |value| for a signed field): one outlier must not wash the map out.
    p=$(awk -v s=$signed '{ v = $1; if (s && v < 0) v = -v; print v }' "$tmp/vals" | sort -g |
        awk '{ a[NR] = $1 } END { k = int(0.99 * NR); if (k < 1) k = 1; print a[k] + 0 }')
    awk -v p="$p" 'BEGIN { exit !(p > 0) }' || p=1e-300
    if [ $signed = 1 ]; then range="-$p:$p"; else range="0:$p"; fi
fi
[ -n "$title" ] || title=$field
if [ -z "$size" ]; then
    size=$(awk -v a="$xlo" -v b="$xhi" -v c="$ylo" -v d="$yhi" 'BEGIN {
        r = (d - c) / (b - a); w = 1000; h = int(1000 * r + 0.5) + 60
        if (h > 1400) { h = 1400; w = int(1340 / r + 0.5) } printf "%d,%d", w + 200, h }')
fi
if [ $signed = 1 ]; then
    palette="set palette defined (0 '#2166ac', 0.25 '#67a9cf', 0.5 '#f7f7f7', 0.75 '#ef8a62', 1 '#b2182b')"
else
    palette="set palette defined (0 '#fcfdbf', 0.25 '#fc8961', 0.5 '#b73779', 0.75 '#51127c', 1 '#000004')"
fi
case $term in
    pngcairo) termline="set terminal pngcairo size $size font 'sans,12'" ;;
    svg) termline="set terminal svg size $size font 'sans,12'" ;;
    pdfcairo) termline="set terminal pdfcairo size ${size%,*}/100.0,${size#*,}/100.0 font 'sans,10'" ;;
esac
title_gp=${title//\'/\'\'}
cat >"$tmp/map.gp" <<GP
$termline
set output '$tmp/out'
set view map
set size ratio -1
unset key
set xrange [$xlo:$xhi]
set yrange [$ylo:$yhi]
set cbrange [${range%:*}:${range#*:}]
set xlabel 'x'
set ylabel 'y'
set cblabel '$field'
set title '$title_gp'
$palette
set pm3d noborder
splot '$tmp/poly' using 1:2:3 with polygons fillcolor palette z notitle
GP
gnuplot "$tmp/map.gp" 2>"$tmp/gperr" || fail "gnuplot failed: $(head -3 "$tmp/gperr")"
mv "$tmp/out" "$out"
