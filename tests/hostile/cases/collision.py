"""Outputs that are the same file as another output or as an input, compared
by identity (device + inode, or the canonical folder + name of a file not yet
there), not as strings: refused before any work (exit 2, one line), nothing
written, the inputs unchanged."""

import struct
import zlib

from hostile import Case


def png(width: int = 8, height: int = 8) -> bytes:
    """An 8-bit grey PNG (a valid height map)."""
    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    rows = b"".join(b"\0" + bytes((x * 30 + y * 7) % 256 for x in range(width)) for y in range(height))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


GRAMMAR = "axiom: F\niterations: 2\nangle: 90\nF -> F+F\n"
SCENE = "[object.h]\ntype = \"heightmap\"\nfile = \"h.png\"\n"
IFS = "map 0.5 0 0 0.5 0 0\nmap 0.5 0 0 0.5 0.5 0\n"
TWO = r"given for two outputs"
INPUT = r"would overwrite the input"


def refused(name, args, message, files=None, links=None):
    return Case(name, args, exit=2, message=message, files=files or {}, links=links or {})


CASES = [
    refused("dot_slash", ["terrain", "--size", "17", "-q", "-o", "h.png", "--normal", "./h.png"], TWO),
    refused("dot_dot", ["terrain", "--size", "17", "-q", "-o", "sub/../h.png", "--bump", "h.png"], TWO,
            files={"sub/keep": ""}),
    refused("symlinked_folder", ["terrain", "--size", "17", "-q", "-o", "alias/h.png", "--slope", "real/h.png"],
            TWO, files={"real/keep": ""}, links={"alias": "real"}),
    refused("existing_through_symlink", ["terrain", "--size", "17", "-q", "-o", "h.png", "--normal", "l.png"],
            TWO, files={"h.png": png()}, links={"l.png": "h.png"}),
    refused("json_over_mesh", ["terrain", "--size", "17", "-q", "--mesh", "t.glb", "--json=t.glb"], TWO),
    refused("json_over_mtl", ["terrain", "--size", "17", "-q", "--mesh", "t.obj", "--json=t.mtl"], TWO),
    refused("json_over_sidecar", ["terrain", "--size", "17", "-q", "-o", "h.r16", "--json=h.r16.json"], TWO),
    refused("json_over_aov", ["render", "s.toml", "-q", "-o", "r.png", "--aov", "depth", "--json=r.depth.exr"],
            TWO, files={"s.toml": SCENE, "h.png": png()}),
    refused("json_over_grammar", ["lsystem", "g.lsys", "-q", "--json=./g.lsys"], INPUT, files={"g.lsys": GRAMMAR}),
    refused("svg_over_grammar", ["lsystem", "g.svg", "-q", "--svg", "g.svg"], INPUT, files={"g.svg": GRAMMAR}),
    refused("preview_over_input", ["preview", "h.png", "-q", "-o", "h.png"], INPUT, files={"h.png": png()}),
    refused("preview_over_input_via_link", ["preview", "l.png", "-q", "-o", "./h.png"], INPUT,
            files={"h.png": png()}, links={"l.png": "h.png"}),
    refused("save_scene_over_scene", ["render", "s.toml", "-q", "-o", "r.png", "--save-scene", "./s.toml"], INPUT,
            files={"s.toml": SCENE, "h.png": png()}),
    refused("render_over_scene_input", ["render", "s.toml", "-q", "-o", "h.png"], INPUT,
            files={"s.toml": SCENE, "h.png": png()}),
    refused("json_over_ifs", ["fractal", "ifs", "--file", "f.ifs", "-q", "-o", "f.png", "--json=f.ifs"], INPUT,
            files={"f.ifs": IFS}),
]
