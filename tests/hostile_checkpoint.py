#!/usr/bin/env python3
"""Edit one field of a gran-biaxial checkpoint and re-seal its FNV-1a checksum, so the
file stays well-formed and only the value is hostile (the bad-input corpus, issue 16).

    tests/hostile_checkpoint.py IN OUT FIELD[ENTRY]=VALUE ...

FIELD is a name of lib/dem/checkpoint.cpp's layout (k_n, dt, skin, damping and gamma_n
in version 2, cx.mode, cy.de, step, ax, inv_m, ...); ENTRY picks one element of an
array field (default 0). VALUE is a Python literal (inf, -1, 1e-300, 9223372036854775807).
"""
import struct
import sys

PARAMS = [("k_n", "d"), ("kt_ratio", "d"), ("zeta", "d"), ("mu", "d"), ("dt", "d"), ("skin", "d"),
          ("max_overlap", "d"), ("max_ke", "d"), ("integrator", "I"), ("sort", "B")]
PARAMS_V2 = [("damping", "I"), ("gamma_n", "d")]  # version 2 onwards
AXIS = [("mode", "I"), ("L", "d"), ("L1", "d"), ("L2", "d"), ("L3", "d"), ("L_ref", "d"), ("e0", "d"),
        ("step0", "q"), ("de", "d"), ("target", "d"), ("mass", "d"), ("gain", "d")]
GRAIN_DOUBLES = ["a", "inv_m", "inv_I", "sx", "sy", "vx", "vy", "w", "ax", "ay", "aw", "jx", "jy", "jw", "bsx", "bsy"]
OBS = [("obs.sxx", "d"), ("obs.syy", "d"), ("obs.sxy", "d"), ("obs.sxx_c", "d"), ("obs.syy_c", "d"),
       ("obs.sxy_c", "d"), ("obs.ke", "d"), ("obs.elastic", "d"), ("obs.contacts", "q"), ("obs.sliding", "q"),
       ("obs.sum_fn", "d"), ("obs.sum_unbalanced", "d")]


def fnv1a64(data):
    h = 0xcbf29ce484222325
    pad = data + b"\0" * (-len(data) % 8)
    for (w,) in struct.iter_unpack("<Q", pad):
        h = ((h ^ w) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return h


def layout(data):
    """Map field name -> (offset, struct code, count) for the scalars and arrays."""
    fields, pos = {}, 24

    def scalar(name, code):
        nonlocal pos
        fields[name] = (pos, code, 1)
        pos += struct.calcsize("<" + code)

    def array(name, code, expected=None):
        nonlocal pos
        (n,) = struct.unpack_from("<Q", data, pos)
        pos += 8
        fields[name] = (pos, code, n)
        pos += n * struct.calcsize("<" + code)
        return n

    (version,) = struct.unpack_from("<I", data, 8)
    for name, code in PARAMS + (PARAMS_V2 if version >= 2 else []):
        scalar(name, code)
    scalar("xlo", "d")
    scalar("ylo", "d")
    for axis in ("cx", "cy"):
        for name, code in AXIS:
            scalar(axis + "." + name, code)
    for name in ("reference.xlo", "reference.xhi", "reference.ylo", "reference.yhi"):
        scalar(name, "d")
    scalar("step", "q")
    scalar("time", "d")
    scalar("n", "Q")
    scalar("np", "Q")
    array("id", "q")
    for name in ("type", "imx", "imy"):
        array(name, "i")
    for name in GRAIN_DOUBLES:
        array(name, "d")
    scalar("build_Lx", "d")
    scalar("build_Ly", "d")
    array("pi", "i")
    array("pj", "i")
    array("pft", "d")
    for name, code in OBS:
        scalar(name, code)
    scalar("rebuilds", "q")
    for name in ("inertial", "sigma3", "strain_rate"):
        scalar(name, "d")
    scalar("nrows", "Q")
    array("rows", "d")
    return fields


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    data = bytearray(open(sys.argv[1], "rb").read())
    body = data[:-8]
    fields = layout(bytes(body))
    for edit in sys.argv[3:]:
        lhs, value = edit.split("=", 1)
        name, entry = (lhs[:-1].split("[") + ["0"])[:2] if lhs.endswith("]") else (lhs, "0")
        off, code, count = fields[name]
        k = int(entry)
        if k >= count:
            sys.exit(f"{name} has {count} entries")
        v = float(value) if code == "d" else int(value)
        struct.pack_into("<" + code, body, off + k * struct.calcsize("<" + code), v)
    open(sys.argv[2], "wb").write(bytes(body) + struct.pack("<Q", fnv1a64(bytes(body))))


if __name__ == "__main__":
    main()
