"""Inputs for the open, mesh, values and exits classes (not a class itself):
one small valid input per verb, PNGs built byte by byte, meshes."""

import struct
import zlib

GRAMMAR = "axiom: F\niterations: 1\nangle: 90\nF -> F+F\n"
IFS = ("map 0.5 0 0 0.5 0 0 0.333333333333\nmap 0.5 0 0 0.5 0.5 0 0.333333333333\n"
       "map 0.5 0 0 0.5 0.25 0.433 0.333333333334\n")
FLAME = "map 0.5 0 0 0.5 0 0 0.5\nvar linear 1\nmap 0.5 0 0 0.5 0.5 0 0.5\nvar swirl 1\n"
OBJ = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"


def scene(body: str) -> str:
    """A scene that renders small and fast, with `body` (objects, materials) added."""
    return "[render]\nsize = [32, 24]\nspp = 1\n\n" + body


MESH_SCENE = scene('[object.m]\ntype = "mesh"\nfile = "m.obj"\n')


def png(width: int, height: int, rows: bytes = None, colour: int = 2, depth: int = 8,
        idat: bytes = None) -> bytes:
    """A PNG (no interlace). `rows` = raw scanlines with their filter bytes;
    default all zero. `idat` replaces the compressed data outright."""
    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    channels = {0: 1, 2: 3, 4: 2, 6: 4}[colour]
    if idat is None:
        if rows is None:
            rows = b"\0" * ((width * channels * depth // 8 + 1) * height)
        idat = zlib.compress(rows, 9)
    ihdr = struct.pack(">IIBBBBB", width, height, depth, colour, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", idat) + chunk(b"IEND", b"")


def stl_binary(triangles: list, claimed: int = None) -> bytes:
    """Binary STL of triangles ((x, y, z) * 3 each); `claimed` overrides the count."""
    body = b""
    for tri in triangles:
        body += struct.pack("<3f", 0, 0, 1)
        for v in tri:
            body += struct.pack("<3f", *v)
        body += b"\0\0"
    count = len(triangles) if claimed is None else claimed
    return b"\0" * 80 + struct.pack("<I", count) + body


TRIANGLE = ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))

STL_ASCII = ("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
             "endloop\nendfacet\nendsolid t\n")

OFF = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"


def ply_binary(vertices: int = 3, faces: int = 1, cut: int = 0) -> bytes:
    header = ("ply\nformat binary_little_endian 1.0\n"
              f"element vertex {vertices}\nproperty float x\nproperty float y\nproperty float z\n"
              f"element face {faces}\nproperty list uchar int vertex_indices\nend_header\n").encode()
    body = b"".join(struct.pack("<3f", *TRIANGLE[i % 3]) for i in range(min(vertices, 3)))
    body += b"".join(struct.pack("<B3i", 3, 0, 1, 2) for _ in range(min(faces, 1)))
    data = header + body
    return data[:len(data) - cut] if cut else data
