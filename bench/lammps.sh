#!/usr/bin/env bash
# gran-biaxial against LAMMPS on the same 2D scene, in one run (issue 12): the same
# loaded packing written by gran-prepare, disks of diameters uniform in [1, 3], Hookean
# normal spring k_n = 1000 with viscous damping, tangential spring with history k_t = k_n,
# mu = 1, the same time step and neighbour skin. gran-biaxial runs its full biaxial step
# (strain-controlled y, cell mass on x, Gear); LAMMPS runs its fastest setting for the
# scene: a fixed periodic cell (no barostat), pair gran/hooke/history, fix nve/sphere disc.
# One thread / process and two (the Debian build has no OPENMP package: two MPI ranks,
# yielding when idle, as is best on a shared machine).
# Rates are particle-steps per second: gran from the wall time minus a zero-step run,
# LAMMPS from its "Loop time" (set-up excluded); medians of REPEATS.
#   bench/lammps.sh BIN_DIR WORK_DIR OUT_FILE [REPEATS]
# Environment: N (grains, 10000), STEPS (4000).
set -euo pipefail
bin=$1 work=$2 out=$3 reps=${4:-3}
n=${N:-10000} steps=${STEPS:-4000}
command -v lmp >/dev/null || { echo "bench-lammps: no lmp: run 'make deps-bench' (Debian's lammps package)" >&2; exit 1; }
mkdir -p "$work"
sample="$work/bench-$n.gran"
if [ ! -f "$sample" ]; then
    echo "bench-lammps: preparing $n grains" >&2
    "$bin/gran-prepare" -n "$n" --seed 1 -q --tol-stress 1e-2 --tol-ke 1e-6 --tol-force 1e-2 -o "$sample"
fi
# The widest of lib/dem/layout.hpp's bodies that the build takes: the release build's
# -march=native, or MARCH when BIN_DIR was built otherwise (make OPTFLAGS="-O3
# -march=haswell -ffp-contract=off": the AVX2 path on an AVX-512 machine).
isa_path() {
    local m
    m=$(${CXX:-g++} "${MARCH:--march=native}" -dM -E -x c++ /dev/null 2>/dev/null)
    if grep -q '__AVX512F__' <<<"$m"; then echo AVX-512
    elif grep -q '__AVX__' <<<"$m"; then echo AVX
    else echo scalar; fi
}
sps=8.5e-9
# The time step gran-biaxial uses at the method's strain per step (from the curve's metadata).
dt=$("$bin/gran-biaxial" "$sample" --until 0 --curve - --strain-per-step $sps -q | awk '$2 == "dt" { print $3 }')
zeta=0.7 kn=1000
# LAMMPS's damping is m_eff gamma_n v_n with one gamma_n for all pairs; gran's is
# 2 zeta sqrt(m_ij k_n) v_n. gamma_n = 2 zeta sqrt(k_n / m_ij) at the reduced mass of two
# disks of the mean mass (the cost does not depend on the value).
gamma_n=$("$bin/gran-convert" "$sample" -o - --to text | awk -v z=$zeta -v k=$kn '
    /^ITEM: ATOMS/ { for (c = 3; c <= NF; ++c) if ($c == "radius") rc = c - 2; on = 1; next }
    /^ITEM:/ { on = 0; next }
    on { m += 3.141592653589793 * $rc * $rc; ++cnt }
    END { mij = m / cnt / 2; printf "%.10g", 2 * z * sqrt(k / mij) }')
# LAMMPS data file (atom_style sphere: id type diameter density x y z).
data="$work/lammps-$n.data"
"$bin/gran-convert" "$sample" -o - --to text | awk '
    /^ITEM: BOX BOUNDS/ { getline bx; getline by; next }
    /^ITEM: ATOMS/ { for (c = 3; c <= NF; ++c) col[$c] = c - 2; on = 1; next }
    /^ITEM:/ { on = 0; next }
    on { line[++k] = $col["id"] " 1 " 2 * $col["radius"] " 1 " $col["x"] " " $col["y"] " 0" }
    END {
        split(bx, x); split(by, y)
        print "gran-prepare packing"; print ""; print k " atoms"; print "1 atom types"
        print x[1], x[2], "xlo xhi"; print y[1], y[2], "ylo yhi"; print "-0.5 0.5 zlo zhi"
        print ""; print "Atoms # sphere"; print ""
        for (i = 1; i <= k; ++i) print line[i]
    }' > "$data"
input="$work/in.gran-lammps"
cat > "$input" <<EOF
# gran-biaxial's scene for LAMMPS (bench/lammps.sh)
units lj
dimension 2
boundary p p p
atom_style sphere
comm_modify vel yes
read_data $data
set group all density/disc 1.0
pair_style gran/hooke/history $kn $kn $gamma_n 0.0 1.0 0
pair_coeff * *
neighbor 0.1 bin
neigh_modify delay 0 every 1 check yes
fix 1 all nve/sphere disc
fix 2 all enforce2d
timestep $dt
thermo $steps
run $steps
EOF
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
now() { date +%s.%N; }
gran_wall() { # threads until
    local a b
    a=$(now)
    "$bin/gran-biaxial" "$sample" --until "$2" --curve /dev/null --strain-per-step $sps --threads "$1" 2>"$glog"
    b=$(now)
    # what the thread governor chose (the line gran-biaxial prints at the end with T > 1),
    # for the timed runs (not the zero-step start-up runs)
    [ "$2" = 0 ] || grep -h 'steps on' "$glog" | sed 's/^gran-biaxial: /# governor, run of --threads '"$1"': /' >> "$gov"
    echo "$b - $a" | bc -l
}
lammps_loop() { # procs
    local log="$work/lammps.log"
    if [ "$1" = 1 ]; then lmp -in "$input" -log none -screen "$log" -nocite
    else mpirun -np "$1" --bind-to none --mca mpi_yield_when_idle 1 lmp -in "$input" -log none -screen "$log" -nocite; fi
    awk '/^Loop time of/ { print $4 }' "$log"
}
until=$(awk -v s="$steps" -v p=$sps 'BEGIN { printf "%.12g", (s - 0.5) * p }')
load=$(cut -d' ' -f1-3 /proc/loadavg)
tmp=$(mktemp) glog=$(mktemp) gov=$(mktemp)
trap 'rm -f "$tmp" "$glog" "$gov"' EXIT
help=$(lmp -h)
version=$(sed -n 's/^Large-scale.*Simulator - //p' <<<"$help")
{
    echo "# gran-biaxial (full biaxial step, Gear) against LAMMPS (fixed periodic cell), same packing of $n grains,"
    echo "# dt $dt, k_n = k_t = $kn, mu 1, skin 0.1, $steps steps; medians of $reps; load average at the start: $load"
    echo "# LAMMPS: $version, Debian package lammps $(dpkg-query -W -f '${Version}' lammps 2>/dev/null || echo '?');"
    echo "#   $(grep '^Compiler:' <<<"$help"), $(grep '^MPI v' <<<"$help" | cut -d, -f1), no OPENMP/INTEL/KOKKOS package;"
    echo "#   pair gran/hooke/history (gamma_n $gamma_n), neighbor 0.1 bin, fix nve/sphere disc + enforce2d;"
    echo "#   two processes: mpirun -np 2 --bind-to none --mca mpi_yield_when_idle 1"
    echo "# gran: $("$bin/gran-biaxial" --version | head -1), built with the Makefile's release flags${MARCH:+ but $MARCH}"
    echo "# machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; the build's widest path: $(isa_path)"
    echo "# code threads steps seconds particle_steps_per_s"
} > "$tmp"
declare -A rate
for t in 1 2; do
    base=$(for r in $(seq "$reps"); do gran_wall "$t" 0; done | median)
    gw=$(for r in $(seq "$reps"); do gran_wall "$t" "$until"; done | awk -v b="$base" '{ print $1 - b }' | median)
    lw=$(for r in $(seq "$reps"); do lammps_loop "$t"; done | median)
    rate[gran$t]=$(awk -v n="$n" -v s="$steps" -v w="$gw" 'BEGIN { printf "%.4g", n * s / w }')
    rate[lammps$t]=$(awk -v n="$n" -v s="$steps" -v w="$lw" 'BEGIN { printf "%.4g", n * s / w }')
    printf "gran %s %s %.4g %s\n" "$t" "$steps" "$gw" "${rate[gran$t]}" | tee -a "$tmp" >&2
    printf "lammps %s %s %.4g %s\n" "$t" "$steps" "$lw" "${rate[lammps$t]}" | tee -a "$tmp" >&2
done
for t in 1 2; do
    awk -v t="$t" -v g="${rate[gran$t]}" -v l="${rate[lammps$t]}" \
        'BEGIN { printf "# ratio gran/lammps, %s thread%s: %.2f\n", t, (t > 1 ? "s" : ""), g / l }' | tee -a "$tmp" >&2
done
cat "$gov" >> "$tmp"
echo "# load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$tmp"
mv "$tmp" "$out"
trap - EXIT
