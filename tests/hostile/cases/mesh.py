"""Invalid meshes (OBJ, STL, OFF, PLY): empty, truncated, indices out of
range, coordinates that are not finite, counts that the file cannot hold, a
text file named .obj. Each is exit 2 with one line naming the file (and
line:col where the format has lines), never an empty or partial picture.
The valid file of each format renders (exit 0), so the checks are not simply
refusing everything."""

import random
import struct

from hostile import Case
from _inputs import MESH_SCENE, OBJ, OFF, STL_ASCII, TRIANGLE, ply_binary, stl_binary

PASSWD = "".join(f"user{i}:x:{1000 + i}:{1000 + i}:User {i}:/home/user{i}:/bin/sh\n" for i in range(40))
NAN = float("nan")


def preview(name: str, content, message: str = "", exit: int = 2, **kw) -> Case:
    stem = name.split(".")[0]
    return Case(f"{stem}", ["preview", f"m.{name.split('.')[1]}", "-o", "p.png", "--quiet"],
                files={f"m.{name.split('.')[1]}": content}, exit=exit, message=message, timeout=15,
                memory_cap=512 << 20, expect_files=["p.png"] if exit == 0 else [], **kw)


def garbage() -> bytes:
    rng = random.Random(13)
    return bytes(rng.randrange(256) for _ in range(4096))


CASES = [
    # Valid files of each format render.
    preview("obj_valid.obj", OBJ, exit=0),
    preview("stl_ascii_valid.stl", STL_ASCII, exit=0),
    preview("stl_binary_valid.stl", stl_binary([TRIANGLE]), exit=0),
    preview("off_valid.off", OFF, exit=0),
    preview("ply_valid.ply", ply_binary(), exit=0),
    # Empty files.
    preview("obj_empty.obj", "", r"m\.obj: no faces"),
    preview("stl_empty.stl", "", r"m\.stl: empty file"),
    preview("off_empty.off", "", r"m\.off: empty file"),
    preview("ply_empty.ply", "", r"m\.ply: empty file"),
    preview("glb_empty.glb", "", r"m\.glb"),
    # OBJ.
    preview("obj_truncated_vertex.obj", "v 0 0 0\nv 1 0 0\nv 0 1", r"m\.obj:3:\d+: error: a vertex needs 3 numbers"),
    preview("obj_truncated_face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2", r"m\.obj:4:1: error: a face needs at least 3"),
    preview("obj_index_out_of_range.obj", OBJ + "f 1 2 4\n", r"m\.obj:5:7: error: vertex index 4 is out of range"),
    preview("obj_index_zero.obj", OBJ + "f 0 1 2\n", r"m\.obj:5:3: error: '0' is not a vertex index"),
    preview("obj_negative_index.obj", OBJ + "f -1 -2 -4\n", r"m\.obj:5:9: error: vertex index -4 reaches before"),
    preview("obj_normal_index.obj", "vn 0 0 1\n" + OBJ + "f 1//1 2//1 3//2\n",
            r"m\.obj:\d+:\d+: error: normal index 2 is out of range"),
    preview("obj_nan_vertex.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", r"m\.obj:1:3: error: 'nan' is not a finite"),
    preview("obj_inf_vertex.obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n", r"m\.obj:2:3: error: '1e999' is not a finite"),
    preview("obj_float_overflow.obj", "v -1e300 0 0\nv 1e300 0 0\nv 0 1 0\nf 1 2 3\n",
            r"m\.obj:1:3: error: '-1e300' is beyond single precision"),
    preview("obj_garbage_index.obj", OBJ + "f 1 2 x\n", r"m\.obj:5:7: error: 'x' is not a vertex index"),
    preview("obj_passwd.obj", PASSWD, r"m\.obj: no faces"),
    preview("obj_binary_garbage.obj", garbage, r"m\.obj"),
    preview("obj_points_only.obj", "v 0 0 0\nv 1 0 0\n", r"m\.obj: no faces"),
    # STL.
    preview("stl_claims_max.stl", stl_binary([TRIANGLE], claimed=2**32 - 1),
            r"m\.stl: a binary STL of 4294967295 triangles .* is 84 \+ 50 × 4294967295 = 214748364834 bytes, "
            r"but the file has 134"),
    preview("stl_truncated_binary.stl", stl_binary([TRIANGLE] * 3)[:-20], r"m\.stl: a binary STL of 3 triangles"),
    preview("stl_too_short.stl", b"\0" * 50, r"m\.stl: 50 bytes is too short for a binary STL"),
    preview("stl_ascii_truncated.stl", STL_ASCII[:STL_ASCII.index("endloop")],
            r"m\.stl:\d+:1: error: an ASCII STL ends with 'endsolid'"),
    preview("stl_ascii_nan.stl", STL_ASCII.replace("vertex 1 0 0", "vertex nan 0 0"),
            r"m\.stl:5:8: error: 'nan' is not a finite number"),
    preview("stl_binary_nan.stl", stl_binary([((0, 0, 0), (NAN, 0, 0), (0, 1, 0))]),
            r"m\.stl: triangle 0 has a coordinate that is not a finite number"),
    preview("stl_zero_triangles.stl", stl_binary([]), r"m\.stl: a binary STL of 0 triangles"),
    preview("stl_ascii_no_facets.stl", "solid x\nendsolid x\n", r"m\.stl: no facets"),
    # OFF.
    preview("off_truncated.off", OFF[:OFF.rindex("3 0 1 2")] + "# " + "x" * 20 + "\n",
            r"m\.off:2:1: error: the file ends after 0 of the 1 faces"),
    preview("off_truncated_vertices.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n",
            r"m\.off:2:\d+: error: the header declares 3 vertices and 1 faces, more than"),
    preview("off_index_out_of_range.off", OFF.replace("3 0 1 2", "3 0 1 7"),
            r"m\.off:6:7: error: vertex index '7' is out of range \(0 … 2\)"),
    preview("off_repeated_vertex.off", OFF.replace("3 0 1 2", "3 0 1 1"), r"m\.off:6:1: error: a face names the same"),
    preview("off_claims_huge.off", "OFF\n2000000000 2000000000 0\n0 0 0\n",
            r"m\.off:2:1: error: the header declares 2000000000 vertices and 2000000000 faces, more than"),
    preview("off_nan.off", OFF.replace("1 0 0", "1 inf 0"), r"m\.off:4:3: error: 'inf' is not a finite number"),
    preview("off_binary.off", b"OFF BINARY\n" + struct.pack(">3i", 3, 1, 0), r"m\.off:1:5: error: binary OFF is not supp"),
    preview("off_not_off.off", "PLY\n3 1 0\n", r"m\.off:1:1: error: expected 'OFF'"),
    # PLY.
    preview("ply_truncated_binary.ply", ply_binary(cut=5), r"m\.ply: the header declares 3 vertices and 1 faces"),
    preview("ply_claims_huge.ply", ply_binary(vertices=10**9, faces=10**9),
            r"m\.ply: the header declares 1000000000 vertices and 1000000000 faces"),
    # OpenMesh reads the version as a number; a bad one sent it into an
    # endless loop looking for end_header (found by fuzz_mesh).
    preview("ply_bad_version.ply", ply_binary().replace(b"binary_little_endian 1.0", b"binary_little_endian \xda1.0"),
            r"m\.ply:2:1: error: expected 'format ascii\|binary_little_endian\|binary_big_endian 1\.0'"),
    preview("ply_element_count_past_32_bits.ply",
            ply_binary().replace(b"end_header", b"element junk 5000000000\nend_header"),
            r"m\.ply:\d+:14: error: an element count of 5000000000"),
    preview("ply_no_end_header.ply", b"ply\nformat ascii 1.0\nelement vertex 3\n", r"m\.ply: the PLY header has no"),
    preview("ply_ascii_nan.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n",
            r"m\.ply:11:1: error: 'nan' is not a finite number"),
    preview("ply_index_out_of_range.ply", ply_binary()[:-12] + struct.pack("<3i", 0, 1, 9),
            r"m\.ply: 0 of the 1 faces it declares could be read"),
    preview("ply_no_faces.ply", ply_binary(faces=0), r"m\.ply: no faces"),
    # Through a scene: the same errors.
    Case("scene_truncated_stl", ["render", "s.toml", "-o", "r.png", "--quiet"],
         files={"s.toml": MESH_SCENE.replace("m.obj", "m.stl"), "m.stl": stl_binary([TRIANGLE] * 2)[:-7]},
         message=r"m\.stl: a binary STL of 2 triangles", timeout=15),
    Case("scene_obj_bad_index", ["render", "s.toml", "-o", "r.png", "--quiet"],
         files={"s.toml": MESH_SCENE, "m.obj": OBJ + "f 1 2 99\n"},
         message=r"m\.obj:5:7: error: vertex index 99 is out of range", timeout=15),
]
