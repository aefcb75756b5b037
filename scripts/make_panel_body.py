#!/usr/bin/env python3
"""Writes models/panel_body.obj: a closed, car-body-like quad cage (a rounded box, 1,296 quads)
with production-style semi-sharp panel lines (sharpness 6 on door, belt and bonnet lines, as on
OpenSubdiv's car), one fractional crease (2.5), one crease that ends inside a face fan (a dart)
and one semi-sharp vertex (3). Authored here, for integration, fairing and colour-range tests
and benchmarks on production-like tags. Usage: make_panel_body.py [OUT]"""
import math
import sys

NX, NY, NZ = 24, 12, 10  # faces along x, y, z
SX, SY, SZ = 4.0, 1.8, 1.4  # half sizes


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "models/panel_body.obj"
    index = {}
    verts = []

    def vid(i, j, k):
        key = (i, j, k)
        if key not in index:
            # grid point on the box surface, pushed toward a superellipsoid (rounded body)
            x, y, z = 2 * i / NX - 1, 2 * j / NY - 1, 2 * k / NZ - 1
            n = (abs(x) ** 4 + abs(y) ** 4 + abs(z) ** 4) ** 0.25
            x, y, z = x / n, y / n, z / n
            # a lower, longer bonnet: the front (x > 0.3) drops
            dz = -0.25 * max(0.0, x - 0.3) * (1 + z)
            index[key] = len(verts)
            verts.append((SX * x, SY * y, SZ * (z + dz)))
        return index[key] + 1

    faces = []
    # six sides, outward orientation
    for j in range(NY):
        for k in range(NZ):
            faces.append((vid(0, j, k), vid(0, j, k + 1), vid(0, j + 1, k + 1), vid(0, j + 1, k)))
            faces.append((vid(NX, j, k), vid(NX, j + 1, k), vid(NX, j + 1, k + 1), vid(NX, j, k + 1)))
    for i in range(NX):
        for k in range(NZ):
            faces.append((vid(i, 0, k), vid(i + 1, 0, k), vid(i + 1, 0, k + 1), vid(i, 0, k + 1)))
            faces.append((vid(i, NY, k), vid(i, NY, k + 1), vid(i + 1, NY, k + 1), vid(i + 1, NY, k)))
    for i in range(NX):
        for j in range(NY):
            faces.append((vid(i, j, 0), vid(i, j + 1, 0), vid(i + 1, j + 1, 0), vid(i + 1, j, 0)))
            faces.append((vid(i, j, NZ), vid(i + 1, j, NZ), vid(i + 1, j + 1, NZ), vid(i, j + 1, NZ)))
    edges = set()
    for f in faces:
        for a, b in zip(f, f[1:] + f[:1]):
            edges.add((min(a, b), max(a, b)))
    creases = {}

    def tag_loop(pred, sharpness):
        # every mesh edge whose two ends satisfy pred (a grid line loop on the surface)
        for a, b in edges:
            if pred(a) and pred(b):
                creases[(a, b)] = sharpness

    inv = {v - 1: key for key, v in ((k, i + 1) for k, i in index.items())}
    key_of = lambda v: inv[v - 1]
    for door in (6, 12, 18):  # door and pillar lines: loops at constant i
        tag_loop(lambda v, d=door: key_of(v)[0] == d and 0 < key_of(v)[2] <= NZ, 6.0)
    tag_loop(lambda v: key_of(v)[2] == 6 and 0 < key_of(v)[0] < NX, 6.0)  # belt line
    tag_loop(lambda v: key_of(v)[1] == 3 and key_of(v)[0] >= 18 and key_of(v)[2] == NZ, 2.5)  # bonnet, fractional
    # a crease ending inside the roof: three edges from the rear (a dart at its inner end)
    for i in range(0, 3):
        a, b = vid(i, 6, NZ), vid(i + 1, 6, NZ)
        creases[(min(a, b), max(a, b))] = 4.0
    corner = vid(NX, 0, 6)
    with open(out, "w") as f:
        f.write("# panel_body: authored by scripts/make_panel_body.py (subdiv project); a car-body-like cage\n")
        f.write("# with sharpness-6 panel lines, a fractional crease, a dart and a semi-sharp vertex.\n")
        for x, y, z in verts:
            f.write(f"v {x:.6f} {y:.6f} {z:.6f}\n")
        for q in faces:
            f.write("f " + " ".join(str(v) for v in q) + "\n")
        for (a, b), s in sorted(creases.items()):
            f.write(f"t crease 2/1/0 {a - 1} {b - 1} {s}\n")
        f.write(f"t corner 1/1/0 {corner - 1} 3.0\n")
    print(f"wrote {out}: {len(verts)} vertices, {len(faces)} faces, {len(creases)} crease edges")


if __name__ == "__main__":
    main()
