#!/usr/bin/env python3
"""Write tests/data/bad/: one file per kind of bad input, and bad/expected.txt listing for
each file the line its error must name (0: none) and a part of the message.
Run with /usr/bin/python3 tests/data/make_bad_corpus.py; the outputs are committed."""
import os
import re

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "bad")
CUBE_V = "v -1 -1 -1\nv 1 -1 -1\nv -1 1 -1\nv 1 1 -1\nv -1 -1 1\nv 1 -1 1\nv -1 1 1\nv 1 1 1\n"
CUBE_F = "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n"
CUBE_OFF_V = "".join(l[2:] + "\n" for l in CUBE_V.splitlines())
QUAD_V = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
QUAD_OFF = "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n"

files, expected = {}, []


def add(name, data, line, what):
    files[name] = data if isinstance(data, bytes) else data.encode()
    expected.append(f"{name} {line} {what}")


def last_line(text):
    return text.count("\n") + (0 if text.endswith("\n") else 1)


add("empty.obj", "", 0, "empty file")
add("empty.off", "", 0, "empty file")
add("only_comments.obj", "# nothing here\n\n# really\n", 3, "no faces")
t = "# cut in the middle of a vertex line\n" + CUBE_V[:64]
add("truncated.obj", t, last_line(t), "vertex needs 3 coordinates")
t = "OFF\n8 6 12\n" + CUBE_OFF_V + "4 0 2 3 1\n4 4 5 7 6\n4 0 1"
add("truncated.off", t, last_line(t), "face declares 4 vertices but lists 2")
t = "OFF\n# header promises 6 faces\n8 6 12\n" + CUBE_OFF_V + "4 0 2 3 1\n4 4 5 7 6\n"
add("missing_faces.off", t, last_line(t), "file ends after 2 of 6 faces")
add("garbage.obj", bytes([0x7F, 0x45, 0x4C, 0x46, 2, 1, 1, 0, 0, 0, 0xFF, 0xFE, 0x0A, 0x13, 0]), 1, "binary data")
add("garbage.off", b"OFF\n2 1 0\n\x00\x01\x02\x03\xfa\xfb" * 1 + bytes(range(256)), 3, "binary data")
add("index_zero.obj", QUAD_V + "f 1 2 3\nf 0 2 4\n", 6, "face vertex index 0")
add("index_out_of_range.obj", QUAD_V + "f 1 2 3\nf 2 4 9\n", 6, "face vertex index 9 is out of range")
add("negative_out_of_range.obj", QUAD_V + "f -1 -2 -3\nf -1 -2 -5\n", 6, "refers before the first vertex")
add("index_out_of_range.off", QUAD_OFF + "3 1 3 4\n", 8, "face vertex index 4 is out of range")
add("face_two_vertices.obj", QUAD_V + "f 1 2 3\nf 2 4\n", 6, "face needs at least 3 vertices")
add("face_two_vertices.off", QUAD_OFF + "2 1 3\n", 8, "face needs at least 3 vertices")
add("face_count_mismatch.off", QUAD_OFF + "4 1 3 2\n", 8, "face declares 4 vertices but lists 3")
add("nan_coordinate.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", 2, "is not finite")
add("inf_coordinate.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 -inf 0\n3 0 1 2\n", 5, "is not finite")
add("not_a_number.obj", "v 0 0 0\nv 1 0 0\nv 0 1.0.0 0\nf 1 2 3\n", 3, "is not a number")
add("header_too_large.off", "OFF\n# asks for far more than memory (or this file) holds\n2000000000 2000000000 0\n0 0 0\n", 3,
    "more than the file")
add("header_too_many.off", "OFF\n10 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", 2, "more than the file")
# PLY: header, ASCII and binary body errors.
PLY_HEAD = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n")
add("empty.ply", "", 0, "empty file")
add("not_ply.ply", "plx\nformat ascii 1.0\n", 1, "not a PLY file")
add("no_end_header.ply", PLY_HEAD[:-len("end_header\n")], 8, "the file ends inside the PLY header")
add("bad_property_type.ply", PLY_HEAD.replace("property float y", "property complex y"), 5,
    "unknown property type 'complex'")
add("ply_index_out_of_range.ply", PLY_HEAD + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", 13,
    "face vertex index 3 is out of range")
add("ply_short_vertex.ply", PLY_HEAD + "0 0 0\n1 0\n0 1 0\n3 0 1 2\n", 11, "fewer values than the header's properties")
add("ply_nan_coordinate.ply", PLY_HEAD + "0 0 0\n1 0 0\nnan 1 0\n3 0 1 2\n", 12, "vertex coordinate")
add("ply_binary_truncated.ply", PLY_HEAD.replace("ascii", "binary_little_endian") + "\0" * 20, 0,
    "the file ends inside")
add("ply_too_many.ply", PLY_HEAD.replace("vertex 3", "vertex 2000000000").replace("ascii", "binary_little_endian"),
    9, "more elements than the file")
add("repeated_vertex.obj", QUAD_V + "f 1 2 3\nf 2 4 3 2\n", 6, "face repeats vertex 1 (0-based)")
add("repeated_vertex.off", QUAD_OFF + "4 1 3 3 2\n", 8, "face repeats vertex 3 (0-based)")
add("nonmanifold_edge.obj", QUAD_V + "v 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n", 8,
    "non-manifold edge 0-1 (0-based vertices) is used by 3 faces")
add("nonmanifold_vertex.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\nv 0 -1 0\nf 1 2 3\nf 1 4 5\n", 7,
    "non-manifold vertex 0 (0-based)")
add("inconsistent_orientation.obj", QUAD_V + "f 1 2 3\nf 2 3 4\n", 6,
    "edge 1-2 (0-based vertices) is used twice in the same direction")
add("crease_not_an_edge.obj", CUBE_V + CUBE_F + "t crease 2/1/0 0 1 2.0\nt crease 2/1/0 0 7 1.0\n", 16,
    "crease edge 0-7 (0-based vertices) is not an edge")
add("crease_index_out_of_range.obj", CUBE_V + CUBE_F + "t crease 2/1/0 0 8 1.0\n", 15,
    "crease vertex 8 (0-based) is out of range")
add("crease_missing_sharpness.obj", CUBE_V + CUBE_F + "t crease 2/1/0 0 1\n", 15, "declares 3 arguments")
add("hole_out_of_range.obj", CUBE_V + "t hole 1/0/0 6\n" + CUBE_F, 9, "hole face 6 (0-based) is out of range")
add("bad_interpolateboundary.obj", CUBE_V + CUBE_F + "t interpolateboundary 1/0/0 3\n", 15, "interpolateboundary")
# Texture coordinates, normals and PLY properties (issue 25).
QUAD_VT = QUAD_V + "vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nvn 0 0 1\n"
add("vt_mixed_corners.obj", QUAD_VT + "f 1/1 2/2 3/3\nf 2/2 4 3/3\n", 11, "face mixes corners with and without texture")
add("vn_mixed_corners.obj", QUAD_VT + "f 1/1/1 2/2/1 3/3/1\nf 2/2/1 4/4 3/3/1\n", 11, "face mixes corners with and without normals")
add("vt_index_out_of_range.obj", QUAD_VT + "f 1/1 2/2 3/3\nf 2/2 4/7 3/3\n", 11,
    "texture coordinate index 7 is out of range")
add("vt_negative_out_of_range.obj", QUAD_VT + "f 1/-1 2/-2 3/-5\n", 10, "refers before the first texture coordinate")
add("vn_index_out_of_range.obj", QUAD_VT + "f 1//1 2//1 3//2\n", 10, "normal index 2 is out of range")
add("vt_nan.obj", QUAD_V + "vt 0 nan\nf 1/1 2/1 3/1\n", 5, "is not finite")
add("vn_inf.obj", QUAD_V + "vn 0 inf 1\nf 1//1 2//1 3//1\n", 5, "is not finite")
add("vn_two_values.obj", QUAD_V + "vn 0 1\nf 1//1 2//1 3//1\n", 5, "normal needs 3 values")
add("vt_empty_index.obj", QUAD_VT + "f 1/ 2/2 3/3\n", 10, "empty texture coordinate index")
add("bad_fvar_interpolation.obj", QUAD_VT + "f 1/1 2/2 3/3\nt facevaryinginterpolateboundary 1/0/0 7\n", 11,
    "facevaryinginterpolateboundary")
PLY_TEX = PLY_HEAD.replace("vertex_indices\n", "vertex_indices\nproperty list uchar float texcoord\n")
add("ply_texcoord_count.ply", PLY_TEX + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2 4 0 0 1 0\n", 14,
    "face texcoord list has 4 values for 3 corners")
add("ply_texcoord_nan.ply", PLY_TEX + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2 6 0 0 1 nan 0 1\n", 14, "texcoord value is not finite")
add("ply_texcoord_int.ply", PLY_TEX.replace("uchar float texcoord", "uchar int texcoord") +
    "0 0 0\n1 0 0\n0 1 0\n3 0 1 2 6 0 0 1 0 0 1\n", 7, "texcoord values are not floating point")
add("ply_property_twice.ply", PLY_HEAD.replace("property float z\n", "property float z\nproperty uchar red\nproperty uchar red\n") +
    "0 0 0 1 1\n1 0 0 1 1\n0 1 0 1 1\n3 0 1 2\n", 3, "vertex property 'red' is declared twice")
add("ply_property_short.ply", PLY_HEAD.replace("property float z\n", "property float z\nproperty float u\nproperty float v\n") +
    "0 0 0 0 0\n1 0 0 1\n0 1 0 0 1\n3 0 1 2\n", 13, "fewer values than the header's properties")
add("ply_property_not_number.ply", PLY_HEAD.replace("property float z\n", "property float z\nproperty uchar red\n") +
    "0 0 0 255\n1 0 0 red\n0 1 0 0\n3 0 1 2\n", 12, "is not a number")
# Numbers a user can trust (docs/ROBUSTNESS.md): no surface, or one whose measures overflow.
add("coincident_points.obj", "v 2 2 2\nv 2 2 2\nv 2 2 2\nv 2 2 2\nf 1 2 3 4\n", 0, "at one point")
add("huge_coordinate.obj", QUAD_V.replace("v 1 1 0", "v 1 1e300 0") + "f 1 2 4 3\n", 4, "larger than 1e100")
add("huge_coordinate.off", "OFF\n3 1 0\n0 0 0\n-2e120 0 0\n0 1 0\n3 0 1 2\n", 4, "larger than 1e100")
add("tiny_extent.obj", "v 0 0 0\nv 1e-120 0 0\nv 0 1e-120 0\nf 1 2 3\n", 0, "less than 1e-100")
add("wrong_extension.stl", "solid x\nendsolid x\n", 0, "unknown mesh format '.stl'")

# Inputs other than meshes, by the option that reads them (other/expected.txt: FILE OPTION PART).
OTHER = os.path.join(HERE, "other")
others, other_expected = {}, []


def add_other(name, data, option, what):
    others[name] = data if isinstance(data, bytes) else data.encode()
    other_expected.append(f"{name} {option} {what}")


add_other("samples_header.csv", "x,y,z\n0,0.5,0.5\n", "--at", "samples_header.csv:1: expected the header")
add_other("samples_face_range.csv", "face,u,v\n0,0.5,0.5\n6,0.5,0.5\n", "--at", "samples_face_range.csv:3: face 6 out of range")
add_other("samples_nan.csv", "face,u,v\n0,nan,0.5\n", "--at", "samples_nan.csv:2: (u, v) must be finite")
add_other("samples_domain.csv", "face,u,v\n1,0.5,1.5\n", "--at", "samples_domain.csv:2: (u, v) = (0.5, 1.5) is outside")
add_other("samples_binary.csv", b"face,u,v\n0,0.5\x00,0.5\n", "--at", "samples_binary.csv:2: binary data")
add_other("samples_empty.csv", "", "--at", "samples_empty.csv: empty")
add_other("env_text.hdr", "this is not an image\n", "--env", "env_text.hdr' is missing or not a Radiance .hdr image")
add_other("env_truncated.hdr", b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 64 +X 128\n" + b"\x02" * 40, "--env",
          "cannot read")
add_other("env_huge.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 30000 +X 30000\n", "--env",
          "30000 x 30000 texels, more than")
# optimize / smooth: files read by --fix-file (against models/cube.obj, 8 vertices).
add_other("fix_bad_line.txt", "0, 1\n# corners\n2 x7\n", "--fix-file", "fix_bad_line.txt:3:")
add_other("fix_out_of_range.txt", "0\n99\n", "--fix-file", "fix_out_of_range.txt:2:")
add_other("fix_empty.txt", "# no index\n\n", "--fix-file", "no vertex index in the file")

# PRT: transfer files read by `render --transfer` and lights files read by --lights-file. The
# format version is the one render/prt/transfer_file.h declares.
_header = open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "render", "prt",
                            "transfer_file.h")).read()
PRT_VERSION = int(re.search(r"kTransferFileVersion = (\d+);", _header).group(1))
add_other("prt_text.bin", "this is not a transfer\n", "--transfer", "not a PRT transfer file")
add_other("prt_version.bin", b"SUBDIVPRT" + (99).to_bytes(4, "little") + bytes(16), "--transfer",
          "format version 99, this build reads version %d" % PRT_VERSION)
add_other("prt_truncated.bin", b"SUBDIVPRT" + PRT_VERSION.to_bytes(4, "little") + bytes(40), "--transfer",
          "corrupted or truncated PRT transfer file")
add_other("lights_bad_line.txt", "# two lights\n0 1 0\n1 0 zero\n", "--lights-file", "lights_bad_line.txt:3:")
add_other("lights_zero.txt", "0 0 0\n", "--lights-file", "lights_zero.txt:1: the direction is zero")
add_other("lights_empty.txt", "# none\n", "--lights-file", "no lights in the file")

# optimize / smooth / prt arguments that must be refused (other/arguments.txt:
# COMMAND|MODEL|ARGS|MESSAGE-PART, MODEL a file of models/, the command run as
# `subdiv COMMAND MODEL ARGS -q -o OUT`).
arguments = [
    "optimize|cube.obj|--energy willmore=abc|--energy willmore=abc: weight of 'willmore' is not a finite number",
    "optimize|cube.obj|--energy nosuch=1|unknown energy 'nosuch'",
    "optimize|cube.obj|--energy area=-1|weight of 'area' is negative",
    "optimize|cube.obj|--energy willmore|'willmore' is not NAME=WEIGHT",
    "optimize|cube.obj|--energy area=0,willmore=0|no energy term has a positive weight",
    "optimize|cube.obj|--energy willmore=inf|weight of 'willmore' is not a finite number",
    "optimize|cube.obj|--keep sideways|--keep: sideways not in {none,volume,area}",
    "optimize|plane_grid.obj|--keep volume|volume",
    "optimize|cube.obj|--fix all|every vertex is fixed: nothing to optimise",
    "smooth|cube.obj|--strength 0|--strength",
    "smooth|cube.obj|--fix 0-99|out of range",
    "prt|cube.obj|--basis sh:1|--basis",
    "prt|cube.obj|--basis spline:3|expected sh:ORDER",
    "prt|cube.obj|--basis haar:500 --haar-size 4|has only 96 terms",
    "prt|cube.obj|--transport soft|--transport",
    "prt|cube.obj|--prt-samples 8|--prt-samples",
    "prt|cube.obj|--albedo 1.5|--albedo",
]

os.makedirs(OTHER, exist_ok=True)
for folder in (HERE, OTHER):
    for old in os.listdir(folder):
        if os.path.isfile(os.path.join(folder, old)):
            os.remove(os.path.join(folder, old))
for name, data in others.items():
    with open(os.path.join(OTHER, name), "wb") as f:
        f.write(data)
with open(os.path.join(OTHER, "expected.txt"), "w") as f:
    f.write("# FILE OPTION MESSAGE-PART: every command taking OPTION must refuse FILE with one line containing\n")
    f.write("# MESSAGE-PART, exit 1 and no output. Written by tests/data/make_bad_corpus.py.\n")
    f.write("".join(e + "\n" for e in other_expected))
with open(os.path.join(OTHER, "arguments.txt"), "w") as f:
    f.write("# COMMAND|MODEL|ARGS|MESSAGE-PART: `subdiv COMMAND models/MODEL ARGS -o OUT` must fail with one line\n")
    f.write("# containing MESSAGE-PART, exit 1 and no output. Written by tests/data/make_bad_corpus.py.\n")
    f.write("".join(e + "\n" for e in arguments))
for name, data in files.items():
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)
with open(os.path.join(HERE, "expected.txt"), "w") as f:
    f.write("# FILE LINE MESSAGE-PART: reading FILE must fail with 'PATH:LINE: ...' ('PATH: ...' for LINE 0)\n")
    f.write("# containing MESSAGE-PART. Written by tests/data/make_bad_corpus.py.\n")
    f.write("".join(e + "\n" for e in expected))
