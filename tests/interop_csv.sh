#!/usr/bin/env bash
# Interop: --format csv tables load by name in Python's csv module (and so in pandas,
# numpy.genfromtxt(names=True), gnuplot's 'using "col"'): one header row, commas, no
# comment lines, and every value equal to the text table's. Over a serial writer
# (gran-cg), a threaded one (gran-diff, gran-grad) and the per-grain table.
#
#   tests/interop_csv.sh BIN_DIR
set -euo pipefail
bin=$(cd "$1" && pwd)
repo=$(cd "$(dirname "$0")/.." && pwd)
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
s="$repo/data_samples/strain"
"$bin/gran-diff" "$s/biax_a.gran" "$s/biax_b.gran" -o "$tmp/diff.txt" --threads 2
"$bin/gran-diff" "$s/biax_a.gran" "$s/biax_b.gran" -o "$tmp/diff.csv" --threads 2 --format csv
"$bin/gran-grad" "$s/biax_a.gran" "$s/biax_b.gran" --threads 2 > "$tmp/tri.txt"
"$bin/gran-grad" "$s/biax_a.gran" "$s/biax_b.gran" --threads 2 --format csv > "$tmp/tri.csv"
"$bin/gran-cg" "$tmp/tri.txt" > "$tmp/cg.txt"
"$bin/gran-cg" "$tmp/tri.txt" --format csv > "$tmp/cg.csv"
"$bin/gran-d2min" --cutoff 3 "$s/biax_a.gran" "$s/biax_b.gran" > "$tmp/d2.txt"
"$bin/gran-d2min" --cutoff 3 "$s/biax_a.gran" "$s/biax_b.gran" --format csv > "$tmp/d2.csv"
"$py" - "$tmp" <<'PY'
import csv, os, sys
tmp = sys.argv[1]
expected_names = {"diff": ["id", "x", "y", "u", "v", "r"],
                  "tri": ["i", "j", "k", "cx", "cy", "area", "dudx", "dudy", "dvdx", "dvdy"],
                  "cg": ["level", "W", "L", "ncells", "div", "shear"],
                  "d2": ["id", "x", "y", "d2min", "dudx", "dudy", "dvdx", "dvdy", "div", "shear", "n"]}
for name, names in expected_names.items():
    text = open(os.path.join(tmp, name + ".txt")).read().split("\n")
    header = [l for l in text if l.startswith("#")][-1].split()[1:]
    rows = [l.split() for l in text if l and not l.startswith("#")]
    raw = open(os.path.join(tmp, name + ".csv")).read()
    assert "#" not in raw and " " not in raw, name
    with open(os.path.join(tmp, name + ".csv"), newline="") as f:
        table = list(csv.DictReader(f))
    assert header == names, (name, header)
    assert list(table[0].keys()) == names, (name, list(table[0].keys()))
    assert len(table) == len(rows) > 0, (name, len(table), len(rows))
    for r, row in zip(rows, table):
        for k, col in enumerate(names):
            assert float(row[col]) == float(r[k]), (name, col, row[col], r[k])
    print(f"interop: csv {name}: {len(table)} rows by name ({','.join(names)}), values equal to the text table")
PY
