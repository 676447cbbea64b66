#!/usr/bin/env python3
"""Writes the binary (and generated text) test files of this directory.

Run from anywhere: python3 make_generated_files.py. The output is deterministic, and the
files are checked in, so the tests do not need Python.
"""
import os
import random
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def write(name, data):
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def garbage(seed, size):
    rng = random.Random(seed)
    return bytes(rng.randrange(256) for _ in range(size))


# ---- garbage: random bytes, NUL bytes included ------------------------------------------
write("garbage.obj", b"\x00\x01\x02" + garbage(1, 300))
write("garbage.ply", garbage(2, 300))

# ---- PLY with properties and elements the reader must skip, in all three encodings ------
PLY_VERTICES = [  # red, x, texcoord list, y, z, nx
    (10, 0.0, [0.25, 0.5], 0.0, 0, 0.0),
    (20, 1.0, [], 0.1, 0, 0.0),
    (30, 1.0, [1.0], 1.0, 1, 0.0),
    (40, 0.0, [0.5, 0.5, 0.5], 1.0, -2, 1.0),
]
PLY_EDGES = [(0, 1, [1, -1]), (1, 2, [])]
PLY_FACES = [(7, [0, 1, 2], [300, -300]), (8, [0, 2, 3], [])]
PLY_HEADER = """ply
format {} 1.0
comment extras that the reader must skip
obj_info made by make_generated_files.py
element vertex 4
property uchar red
property float32 x
property list uchar float texcoord
property double y
property int16 z
property float nx
element edge 2
property int vertex1
property int vertex2
property list uint8 int8 flags
element face 2
property uchar flags
property list uint8 uint32 vertex_index
property list int short extra
element nothing 5
end_header
"""


def ply_ascii():
    out = PLY_HEADER.format("ascii")
    for red, x, tex, y, z, nx in PLY_VERTICES:
        out += " ".join(map(str, [red, x, len(tex), *tex, repr(y), z, nx])) + "\n"
    for a, b, flags in PLY_EDGES:
        out += " ".join(map(str, [a, b, len(flags), *flags])) + "\n"
    for flags, idx, extra in PLY_FACES:
        out += " ".join(map(str, [flags, len(idx), *idx, len(extra), *extra])) + "\n"
    return out.encode()


def ply_binary(order):
    name = "binary_little_endian" if order == "<" else "binary_big_endian"
    out = PLY_HEADER.format(name).encode()
    p = lambda fmt, *v: struct.pack(order + fmt, *v)
    for red, x, tex, y, z, nx in PLY_VERTICES:
        out += p("Bf", red, x) + p("B", len(tex)) + b"".join(p("f", t) for t in tex)
        out += p("dhf", y, z, nx)
    for a, b, flags in PLY_EDGES:
        out += p("iiB", a, b, len(flags)) + b"".join(p("b", f) for f in flags)
    for flags, idx, extra in PLY_FACES:
        out += p("BB", flags, len(idx)) + b"".join(p("I", i) for i in idx)
        out += p("i", len(extra)) + b"".join(p("h", e) for e in extra)
    return out


write("ply_extras_ascii.ply", ply_ascii())
write("ply_extras_le.ply", ply_binary("<"))
write("ply_extras_be.ply", ply_binary(">"))

# ---- truncated binary PLY: 4 faces announced, the file stops inside the third -----------
header = """ply
format binary_little_endian 1.0
element vertex 4
property float x
property float y
property float z
element face 4
property list uchar int vertex_indices
end_header
""".encode()
body = b"".join(struct.pack("<3f", *v) for v in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)])
for face in [(0, 2, 1), (0, 1, 3), (1, 2, 3), (0, 3, 2)]:
    body += struct.pack("<B3i", 3, *face)
write("truncated_binary.ply", header + body[: 48 + 2 * 13 + 5])

# ---- STL ------------------------------------------------------------------------------
CUBE_V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
CUBE_F = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4),
          (1, 2, 6), (1, 6, 5), (2, 3, 7), (2, 7, 6), (3, 0, 4), (3, 4, 7)]


def stl_binary(header, triangles, count=None):
    out = header.ljust(80, b"\0")[:80] + struct.pack("<I", len(triangles) if count is None else count)
    for tri in triangles:
        out += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *c) for c in tri) + b"\0\0"
    return out


def stl_ascii(triangles):
    out = "solid cube\n"
    for tri in triangles:
        out += "  facet normal 0 0 0\n    outer loop\n"
        out += "".join("      vertex {} {} {}\n".format(*c) for c in tri)
        out += "    endloop\n  endfacet\n"
    return out + "endsolid cube\n"


cube = [[CUBE_V[i] for i in f] for f in CUBE_F]
write("cube_ascii.stl", stl_ascii(cube))
# Many exporters start binary headers with "solid": the size rule must still win.
write("binary_solid_header.stl", stl_binary(b"solid but binary", cube))
write("truncated_binary.stl", stl_binary(b"cut short", cube[:12], count=12)[: 84 + 7 * 50 + 20])
