#!/usr/bin/env bash
# Interop: Debian's LAMMPS reads what gran-convert writes. read_data takes the
# --to lammps-data file (atom_style sphere, 2D) and read_dump the text dump (fields
# x y ix iy; read_dump cannot read radii); LAMMPS writes them back with %.17g and
# every id, type, position, diameter, image counter and velocity must be exact.
# Skipped, with a note, when lmp is not installed (scripts/deps.sh --bench installs it).
#
#   tests/interop_lammps.sh BIN_DIR
set -euo pipefail
bin=$(cd "$1" && pwd)
repo=$(cd "$(dirname "$0")/.." && pwd)
if ! command -v lmp >/dev/null; then
    echo "interop: LAMMPS skipped (lmp not installed; bash scripts/deps.sh --bench installs Debian's lammps)"
    exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
# A DEM snapshot mid-run: velocities, image counters, a time and a reference box.
sample="$repo/data_samples/strain/biax_a.gran"
"$bin/gran-convert" "$sample" -o a.data
"$bin/gran-convert" "$sample" -o a.dump
grep -q '^ITEM: TIME$' a.dump || { echo "interop: the sample dump has no ITEM: TIME (time 0?)" >&2; exit 1; }
grep -q '^ITEM: REFERENCE BOX$' a.dump || { echo "interop: the sample dump has no reference box" >&2; exit 1; }
step=$(awk '/^ITEM: TIMESTEP/ { getline; print; exit }' a.dump)
cat > in.read <<IN
units lj
dimension 2
boundary p p p
atom_style sphere
atom_modify map array
read_data a.data
set group all density/disc 1.0
variable m1 equal mass[1]
print "MASS \$(v_m1:%.17g)"
write_dump all custom from_data.dump id type x y radius ix iy vx vy omegaz modify sort id format float %.17g
read_dump a.dump $step x y ix iy replace yes box yes
write_dump all custom from_dump.dump id type x y radius ix iy modify sort id format float %.17g
IN
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
lmp -in in.read -log none -screen lmp.out >/dev/null 2>&1 || { echo "interop: lmp failed:" >&2; tail -5 lmp.out >&2; exit 1; }
# The mass LAMMPS gives grain 1 after density/disc: rho pi r^2 with rho = 1 (DESIGN).
r1=$(awk '/^ITEM: ATOMS/ { for (k = 3; k <= NF; ++k) col[$k] = k - 2; on = 1; next } on && $col["id"] == 1 { print $col["radius"]; exit }' a.dump)
awk -v r=$r1 '/^MASS/ { pi = 3.141592653589793; m = pi * r * r; seen = 1
    if (($2 - m) > 1e-14 * m || (m - $2) > 1e-14 * m) { print "interop: mass " $2 ", expected " m > "/dev/stderr"; exit 1 } }
    END { if (!seen) { print "interop: no MASS line from lmp" > "/dev/stderr"; exit 1 } }' lmp.out
# Compare LAMMPS's rows with ours by id, as numbers (strtod reads both spellings exactly).
compare() { # ours theirs columns...
    local ours=$1 theirs=$2; shift 2
    awk -v cols="$*" '
        function index_columns(   k) { delete col; for (k = 3; k <= NF; ++k) col[$k] = k - 2 }
        FNR == 1 { file++; on = 0 }
        /^ITEM: ATOMS/ { index_columns(); on = 1; next }
        /^ITEM:/ { on = 0; next }
        on && file == 1 { for (c in want) v[$col["id"], c] = $col[c]; n1++ ; next }
        on && file == 2 { n2++; for (c in want) { a = v[$col["id"], c]; b = $col[c]
                          if (c == "radius") a = a + 0; if (a + 0 != b + 0 || a == "") { print "interop: grain " $col["id"] " " c ": ours " a ", LAMMPS " b > "/dev/stderr"; bad = 1; exit 1 } } }
        BEGIN { split(cols, w, " "); for (k in w) want[w[k]] = 1 }
        END { if (!bad && (n1 != n2 || n1 == 0)) { print "interop: " n1 " grains ours, " n2 " LAMMPS" > "/dev/stderr"; exit 1 } }' "$ours" "$theirs"
}
compare a.dump from_data.dump type x y radius ix iy vx vy omegaz
compare a.dump from_dump.dump type x y ix iy
n=$(awk '/^ITEM: NUMBER OF ATOMS/ { getline; print; exit }' a.dump)
echo "interop: LAMMPS read_data read $n grains exactly (ids, types, x y, diameters, ix iy, velocities; mass pi r^2); read_dump read x y ix iy exactly"
# An unknown extension is refused rather than guessed.
if "$bin/gran-convert" "$sample" -o a.txt 2>/dev/null; then echo "interop: -o a.txt was accepted" >&2; exit 1; fi
