#!/usr/bin/env bash
# Interop: ASE's LAMMPS text-dump reader (python3-ase) must read the project's dumps
# as they are written: the number of grains, every position and the cell, exactly.
# Skipped, with a note, when ASE is not installed (scripts/deps.sh --test installs it).
#
#   tests/interop_ase.sh BIN_DIR
set -euo pipefail
bin=$(cd "$1" && pwd)
repo=$(cd "$(dirname "$0")/.." && pwd)
# Debian's python3-ase belongs to Debian's interpreter (a python3 earlier on PATH, say
# pyenv's, does not see it).
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3
if ! "$py" -c 'import ase.io' 2>/dev/null; then
    echo "interop: skipped (python3-ase not installed)"
    exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# A dump from a binary with velocities (a DEM snapshot mid-run: it opens with ITEM: TIME
# and ends with ITEM: REFERENCE BOX, which ASE must pass over) and one from a hand-made
# dump with a non-zero box origin and image counters.
"$bin/gran-convert" "$repo/data_samples/strain/biax_a.gran" -o "$tmp/biax.dump"
"$bin/gran-convert" "$repo/data_samples/strain/a.dump" -o "$tmp/a.dump"
"$py" - "$tmp/biax.dump" "$tmp/a.dump" <<'EOF'
import sys
import ase.io

def columns(path):
    """N, the box bounds and the rows by id, parsed from the dump's own text."""
    lines = open(path).read().split("\n")
    at = {line: k for k, line in reversed(list(enumerate(lines))) if line.startswith("ITEM:")}
    item = lambda name: next(k for line, k in at.items() if line.startswith(name))
    n = int(lines[item("ITEM: NUMBER OF ATOMS") + 1])
    b = item("ITEM: BOX BOUNDS")
    bounds = [tuple(float(v) for v in lines[b + 1 + k].split()) for k in range(2)]
    a = item("ITEM: ATOMS")
    names = lines[a].split()[2:]
    rows = {}
    for line in lines[a + 1:a + 1 + n]:
        w = dict(zip(names, line.split()))
        rows[int(w["id"])] = w
    return n, bounds, rows

for path in sys.argv[1:]:
    n, bounds, rows = columns(path)
    atoms = ase.io.read(path, format="lammps-dump-text")
    assert len(atoms) == n, (path, len(atoms), n)
    cell = atoms.get_cell()
    for d in range(2):
        assert cell[d][d] == bounds[d][1] - bounds[d][0], (path, d, cell[d][d], bounds[d])
    # ASE sorts the atoms by id and keeps the written coordinates.
    for atom_id, pos in zip(sorted(rows), atoms.get_positions()):
        w = rows[atom_id]
        assert pos[0] == float(w["x"]) and pos[1] == float(w["y"]) and pos[2] == 0.0, (path, atom_id, pos, w)
    print(f"interop: ASE read {path.rsplit('/', 1)[-1]}: {n} grains, cell {cell[0][0]} x {cell[1][1]}, positions exact")
EOF
