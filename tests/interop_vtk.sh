#!/usr/bin/env bash
# Interop: VTK (python3-vtk9) opens what gran-vtk writes. A --series of two windows
# from the DEM sample: the .pvd parsed with VTK's XML parser (vtkXMLDataParser, what
# ParaView's collection reader uses), each .vtu read with vtkXMLUnstructuredGridReader,
# ASCII and binary: cell counts, field data (eps1, width, time against the pvd's time
# steps and gran-convert --info), and the point displacements, checked independently:
# the gradient of the linear interpolant of the three vertex displacements must be the
# cell's dudx dudy dvdx dvdy. Skipped, with a note, when python3-vtk9 is missing.
#
#   tests/interop_vtk.sh BIN_DIR
set -euo pipefail
bin=$(cd "$1" && pwd)
repo=$(cd "$(dirname "$0")/.." && pwd)
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3   # Debian's interpreter, which sees python3-vtk9
if ! "$py" -c 'import vtkmodules.vtkIOXML' 2>/dev/null; then
    echo "interop: VTK skipped (python3-vtk9 not installed; scripts/deps.sh --test installs it)"
    exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
s="$repo/data_samples/strain"
"$bin/gran-vtk" --series "$tmp/ascii.pvd" "$s/biax_a.gran" "$s/biax_b.gran" "$s/biax_a.gran"
"$bin/gran-vtk" --binary --series "$tmp/bin.pvd" "$s/biax_a.gran" "$s/biax_b.gran" "$s/biax_a.gran"
info() { "$bin/gran-convert" --info "$1" | awk -v k="$2" '$1 == k { print $2, $3 }'; }
read -r ly0 <<<"$(info "$s/biax_a.gran" cell | cut -d' ' -f2)"
read -r ref0 <<<"$(info "$s/biax_a.gran" reference_cell | cut -d' ' -f2)"
read -r ly1 <<<"$(info "$s/biax_b.gran" cell | cut -d' ' -f2)"
read -r ref1 <<<"$(info "$s/biax_b.gran" reference_cell | cut -d' ' -f2)"
time0=$(info "$s/biax_a.gran" time)
n=$(info "$s/biax_a.gran" n)
"$py" - "$tmp" "$ly0" "$ref0" "$ly1" "$ref1" "$time0" "$n" <<'PY'
import sys, os
from vtkmodules.vtkIOXMLParser import vtkXMLDataParser
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
from vtkmodules.util.numpy_support import vtk_to_numpy
tmp = sys.argv[1]
ly0, ref0, ly1, ref1, time0 = map(float, sys.argv[2:7])
n = int(sys.argv[7])
eps = [1 - ly0 / ref0, 1 - ly1 / ref1]
for kind in ("ascii", "bin"):
    p = vtkXMLDataParser()
    p.SetFileName(os.path.join(tmp, kind + ".pvd"))
    assert p.Parse() == 1, kind
    root = p.GetRootElement()
    assert root.GetName() == "VTKFile" and root.GetAttribute("type") == "Collection"
    coll = root.GetNestedElement(0)
    sets = [coll.GetNestedElement(k) for k in range(coll.GetNumberOfNestedElements())]
    assert len(sets) == 2, len(sets)
    for k, ds in enumerate(sets):
        step = float(ds.GetAttribute("timestep"))
        r = vtkXMLUnstructuredGridReader()
        r.SetFileName(os.path.join(tmp, ds.GetAttribute("file")))
        r.Update()
        g = r.GetOutput()
        assert g.GetNumberOfCells() == 2 * n, (kind, g.GetNumberOfCells())
        fd = g.GetFieldData()
        e1 = fd.GetArray("eps1").GetValue(0)
        width = fd.GetArray("width").GetValue(0)
        assert e1 == step, (kind, e1, step)
        assert abs(e1 - eps[k]) <= 1e-12 and abs((e1 + width) - eps[1 - k]) <= 1e-12, (kind, k, e1, width, eps)
        if k == 0:
            assert fd.GetArray("time").GetValue(0) == time0
        pts = vtk_to_numpy(g.GetPoints().GetData())
        disp = vtk_to_numpy(g.GetPointData().GetArray("displacement"))
        assert disp.shape == (6 * n, 3) and g.GetPointData().GetVectors().GetName() == "displacement"
        cd = g.GetCellData()
        G = {c: vtk_to_numpy(cd.GetArray(c)) for c in ("dudx", "dudy", "dvdx", "dvdy")}
        scale = max(abs(G[c]).max() for c in G)
        worst = 0.0
        for t in range(g.GetNumberOfCells()):
            (x0, y0, _), (x1, y1, _), (x2, y2, _) = pts[3 * t:3 * t + 3]
            two_a = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
            gx = [(y1 - y2) / two_a, (y2 - y0) / two_a, (y0 - y1) / two_a]
            gy = [(x2 - x1) / two_a, (x0 - x2) / two_a, (x1 - x0) / two_a]
            u = disp[3 * t:3 * t + 3]
            mine = {"dudx": sum(u[v][0] * gx[v] for v in range(3)), "dudy": sum(u[v][0] * gy[v] for v in range(3)),
                    "dvdx": sum(u[v][1] * gx[v] for v in range(3)), "dvdy": sum(u[v][1] * gy[v] for v in range(3))}
            worst = max(worst, max(abs(mine[c] - G[c][t]) for c in G))
        assert worst <= 1e-9 * scale, (kind, k, worst, scale)
    print(f"interop: VTK read {kind}.pvd: 2 windows of {2 * n} triangles, eps1 {eps[0]:.6g} and {eps[1]:.6g}, "
          f"vertex displacements reproduce the gradients (worst {worst:.1e} of {scale:.1e})")
PY
