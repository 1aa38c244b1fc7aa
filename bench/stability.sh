#!/usr/bin/env bash
# Numerical stability stress tests (issue 7), written as one report:
# time-step sweep to blow-up (both integrators), energy drift and observed order,
# momentum and containment over a long run, extreme inputs, N from 50 to 200 000,
# degenerate point sets for the triangulation, the collapse fit on bad data.
#   bench/stability.sh BIN_DIR BENCH_BIN_DIR OUT [WORK_DIR]   (QUICK=1: a reduced set)
set -uo pipefail
bin=$1 bb=$2 out=$3 work=${4:-build/bench/stability}
mkdir -p "$work"
quick=${QUICK:-0}
exec > >(tee "$out.tmp")

sample="$work/sample-1000.gran"
[ -f "$sample" ] || "$bin/gran-prepare" -n 1000 --seed 1 -o "$sample" -q

echo "## 1. time step swept up to blow-up: biaxial to eps1 = 2e-4 (N 1000); the tool must stop with a clear error"
echo "# integrator dt_factor exit message"
for integ in gear verlet; do
    for f in 0.2 0.4 0.6 0.8 1.0 1.2 1.5 2.0 3.0; do
        msg=$("$bin/gran-biaxial" "$sample" --until 2e-4 --curve "$work/sweep.txt" --integrator $integ \
              --dt-factor $f --inertial 1e-3 -q 2>&1 >/dev/null); rc=$?
        nan=$(grep -ci 'nan\|inf' "$work/sweep.txt" 2>/dev/null || true)
        echo "$integ $f $rc ${msg:-ok}${nan:+ (nan/inf rows in the curve: $nan)}"
        rm -f "$work/sweep.txt"
        [ $rc = 0 ] || break
    done
done

echo; echo "## 2. energy drift without friction and damping (fixed cell)"
"$bb/stability" "$sample" energy

echo; echo "## 3. long run: momentum, grains in the cell, reduced coordinates"
if [ "$quick" = 1 ]; then echo "# skipped in the quick run"; else "$bb/stability" "$sample" momentum; fi

echo; echo "## 4. extreme inputs"
if [ "$quick" = 1 ]; then echo "# skipped in the quick run"; else "$bb/stability" "$sample" extreme; fi

echo; echo "## 5. N from 50 to 200 000: biaxial to eps1 = 3e-4 at I = 1e-3 (the largest N by tiling a prepared sample 14 x 14)"
echo "# N steps wall_s exit"
small="$work/sample-50.gran"
[ -f "$small" ] || "$bin/gran-prepare" -n 50 --seed 2 -o "$small" -q
sizes="50:$small 1000:$sample"
if [ "$quick" != 1 ]; then
    [ -f "$work/sample-200k.gran" ] || "$bb/stability" "$sample" tile 14 "$work/sample-200k.gran"
    sizes+=" 196000:$work/sample-200k.gran"
fi
for entry in $sizes; do
    n=${entry%%:*} f=${entry#*:}
    TIMEFORMAT=%R
    t=$( { time "$bin/gran-biaxial" "$f" --until 3e-4 --inertial 1e-3 --curve "$work/n.txt" -q 2>"$work/n.err"; } 2>&1 ); rc=$?
    steps=$(awk '!/^#/{s=$1} END{print s+0}' "$work/n.txt" 2>/dev/null)
    echo "$n $steps $t $rc $(head -1 "$work/n.err")"
done

echo; echo "## 6. triangulation of degenerate point sets (expect 2N triangles, area = cell area, or a clear error)"
echo "# set N triangles area cell_area exit message"
lattice() { # lattice KIND NX NY: a LAMMPS dump of a square or hexagonal lattice (co-circular points)
    awk -v kind=$1 -v nx=$2 -v ny=$3 -v eps="${4:-0}" 'BEGIN{
        dx=1; dy=(kind=="hex")?sqrt(3)/2:1; n=nx*ny; if (kind=="dup") n=nx*ny+1;
        print "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n" n "\nITEM: BOX BOUNDS pp pp pp";
        printf "0 %.17g\n0 %.17g\n-0.5 0.5\nITEM: ATOMS id type x y radius\n", nx*dx, ny*dy;
        id=0; for (j=0;j<ny;j++) for (i=0;i<nx;i++) { x=i*dx+((kind=="hex"&&j%2)?0.5:0); y=j*dy;
            if (kind=="row") y=(j==0)?0:j*dy; printf "%d 1 %.17g %.17g 0.4\n", ++id, x, y }
        if (kind=="dup") printf "%d 1 %.17g %.17g 0.4\n", ++id, 1+eps, 1 }'
}
for set in "square 20 20" "hex 20 20" "dup 10 10 1e-12" "dup 10 10 0"; do
    lattice $set > "$work/lat.dump"
    n=$(awk 'NR==4' "$work/lat.dump")
    msg=$("$bin/gran-diff" "$work/lat.dump" "$work/lat.dump" 2>&1 >"$work/lat.disp" | head -1)
    if [ -s "$work/lat.disp" ] && "$bin/gran-grad" "$work/lat.disp" -o "$work/lat.tri" 2>"$work/lat.err"; then
        awk -v set="${set// /_}" -v n="$n" '/^# cell/{ca=$3*$4} !/^#/{a+=$6; k++} END{printf "%s %d %d %.15g %.15g 0 ok\n", set, n, k, a, ca}' "$work/lat.tri"
    else
        echo "${set// /_} $n - - - 1 $(head -1 "$work/lat.err" 2>/dev/null) $msg"
    fi
    rm -f "$work/lat.disp" "$work/lat.tri"
done

echo; echo "## 7. the collapse fit on flat, noisy and non-overlapping data (expect a clear error or wide errors)"
echo "# data exit first_line_of_output_or_message"
mk_long() { # mk_long KIND: a long table eps1 L div div_err
    awk -v kind=$1 'BEGIN{srand(3); print "# eps1 L div div_err";
        for (e=1;e<=5;e++) { eps=0.002*e; for (k=0;k<7;k++) { L=2^k; y=1;
            if (kind=="noisy") y=exp(0.5*(rand()-0.5)) * L^-0.3;
            if (kind=="apart") { L=2^(k+8*e); y=L^-0.5 }
            printf "%g %g %.10g %.10g\n", eps, L, y, 0.01*y } } }'
}
for kind in flat noisy apart; do
    mk_long $kind > "$work/long.txt"
    res=$("$bin/gran-collapse" "$work/long.txt" --y div --ec 0.012 2>&1); rc=$?
    echo "$kind $rc $(echo "$res" | grep -v '^#' | tr '\n' ';' | cut -c1-160)"
done
exec >&-
wait
mv "$out.tmp" "$out"
