"""Helpers shared by the case files (not a class itself)."""

import struct
import json


def grammar(body: str, axiom: str = "F", iterations: int = 1) -> str:
    return f"axiom: {axiom}\niterations: {iterations}\nangle: 90\n{body}\n"


def nested(depth: int, open_: str = "(", close: str = ")", core: str = "1") -> str:
    return open_ * depth + core + close * depth


def glb(gltf: dict, binary: bytes) -> bytes:
    """A GLB container around a glTF JSON document and one binary chunk."""
    js = json.dumps(gltf).encode()
    js += b" " * (-len(js) % 4)
    binary += b"\0" * (-len(binary) % 4)
    chunks = struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(binary), b"BIN\0") + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


def triangle_glb(count: int = 3, offset: int = 0, index_count: int = 3, index: int = 0) -> bytes:
    positions = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    indices = struct.pack("<3I", 0, 1, index or 2)
    doc = {
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": 48}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                        {"buffer": 0, "byteOffset": 36, "byteLength": 12}],
        "accessors": [{"bufferView": 0, "byteOffset": offset, "componentType": 5126, "count": count, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 0]},
                      {"bufferView": 1, "componentType": 5125, "count": index_count, "type": "SCALAR"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "nodes": [{"mesh": 0}],
        "scenes": [{"nodes": [0]}],
        "scene": 0,
    }
    return glb(doc, positions + indices)
