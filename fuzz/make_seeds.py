#!/usr/bin/env python3
"""Writes the hand-made seeds of fuzz/seeds/ (the mesh seeds come from models/ and tests/data/,
see scripts/fuzz.sh): tiny Radiance .hdr maps (flat and run-length encoded), sample CSVs and
command lines (one argument per line)."""
import os
import struct

here = os.path.dirname(os.path.abspath(__file__))


def write(rel, data):
    path = os.path.join(here, "seeds", rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def rgbe(r, g, b):
    import math
    m = max(r, g, b)
    if m < 1e-32:
        return bytes(4)
    e = math.frexp(m)[1]
    s = 256.0 / 2.0 ** e
    return bytes([int(r * s), int(g * s), int(b * s), e + 128])


def hdr(width, height, rle):
    head = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n" % (height, width)
    body = b""
    for j in range(height):
        px = [rgbe(0.1 + i / width, 0.5 * j / height + 0.01, 2.0 if i == j else 0.3) for i in range(width)]
        if not rle:
            body += b"".join(px)
            continue
        body += bytes([2, 2, width >> 8, width & 255])
        for c in range(4):  # one run of literals per channel (count <= 128)
            chan = bytes(p[c] for p in px)
            for k in range(0, width, 128):
                chunk = chan[k:k + 128]
                body += bytes([len(chunk)]) + chunk
    return head + body


write("hdr/flat_4x2.hdr", hdr(4, 2, False))
write("hdr/rle_16x8.hdr", hdr(16, 8, True))
write("hdr/rle_run_32x4.hdr", b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 32\n" +
      (bytes([2, 2, 0, 32]) + b"".join(bytes([128 + 32, v]) for v in (10, 20, 30, 129))) * 4)

# Texture coordinates with a seam, normals, the face-varying tag; PLY vertex properties and
# per-corner texcoord lists (issue 25).
write("obj/seam_vt_vn.obj",
      "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\n"
      "vt 0 0\nvt 0.5 0\nvt 0.5 1\nvt 0 1\nvt 0.75 0\nvt 1 0\nvt 1 1 0.5\nvt 0.75 1\nvn 0 0 1\nvn 0 0.6 0.8\n"
      "f 1/1/1 2/2/1 5/3/2 4/4/2\nf 2/-4/1 3/-3/1 6/-2/2 5/-1/2\nt facevaryinginterpolateboundary 1/0/0 3\n")
write("obj/normals_only.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//-1\n")
write("ply_read/props_texcoord.ply",
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float nx\nproperty float u\n"
      "property double quality\nproperty short s\nelement face 2\nproperty list uchar int vertex_indices\n"
      "property list uchar float texcoord\nend_header\n"
      "0 0 0 255 0 0 0 0 0.125 -3\n1 0 0 0 255 0 0 1 0.25 7\n1 1 0 0 0 255 0 1 0.5 -100\n0 1 0 10 20 30 0 0 1e-300 9\n"
      "3 0 1 2 6 0 0 0.5 0 0.5 0.5\n3 0 2 3 6 0 0 0.6 0.5 0 0.75\n")
write("samples/quads.csv", "face,u,v\n0,0.5,0.5\n1,0,0\n2,1,1\n3,0.25,0.75\n")
write("samples/ngons.csv", "face, u, v\n5,0.25,0.25\n5,1.25,0.75\n6,0.5,0.4\n6,2.25,0.25\n")
write("samples/bad_rows.csv", "face,u,v\n4,0.5,0.5\n9,0,0\n0,1.5,0\n0,nan,0\n1,2\n")

cli = {
    "info": ["info", "models/cube.obj", "--json"],
    "refine": ["refine", "in.obj", "-l", "3", "-o", "out.obj", "--limit"],
    "eval": ["eval", "in.obj", "--grid", "4", "-o", "out.csv"],
    "eval_at": ["eval", "in.obj", "--at", "s.csv", "-o", "out.csv", "--allow-unconverged"],
    "tessellate": ["tessellate", "in.obj", "--tolerance", "1e-3", "--max-level", "6", "-o", "out.ply", "--json"],
    "tess_grid": ["tessellate", "in.obj", "--grid", "8", "--quads", "-o", "out.ply", "--max-memory", "1G"],
    "integrate": ["integrate", "in.obj", "--tol", "1e-6", "--json"],
    "curvature": ["curvature", "in.obj", "--field", "mean", "-o", "c.ply", "--range", "-1,1"],
    "render": ["render", "in.obj", "-o", "r.png", "--size", "64x48", "--level", "2", "--exposure", "0.5",
               "--shadows", "pcss", "--camera", "0,0,5,0,0,0"],
    "sheet": ["sheet", "in.obj", "-o", "s.png"],
    "convert": ["convert", "in.off", "-o", "out.ply", "--binary"],
    "version": ["--version"],
    "help": ["refine", "--help"],
}
for name, args in cli.items():
    write("cli/%s.txt" % name, "\n".join(args))
