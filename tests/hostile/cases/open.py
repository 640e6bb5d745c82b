"""Inputs that are not regular files, for every verb that reads one, and files
an input names: a FIFO (opening it must not block), a symlink to /dev/zero
(never read), a directory, and an OBJ whose mtllib points at /dev/zero or at
a FIFO (OpenMesh must not follow it). Each is refused with exit 2 and
`NAME: not a regular file (a …)`, except the mtllib cases, which render."""

from hostile import Case
from _inputs import GRAMMAR, IFS, FLAME, OBJ, MESH_SCENE, scene, png

# verb name -> (arguments with {in} for the input, input file name)
VERBS = {
    "lsystem": (["lsystem", "{in}", "--quiet"], "g.lsys"),
    "lsystem_check": (["lsystem", "check", "{in}"], "g.lsys"),
    "render": (["render", "{in}", "-o", "r.png", "--quiet"], "s.toml"),
    "preview_obj": (["preview", "{in}", "-o", "p.png", "--quiet"], "m.obj"),
    "preview_glb": (["preview", "{in}", "-o", "p.png", "--quiet"], "m.glb"),
    "preview_png": (["preview", "{in}", "-o", "p.png", "--quiet"], "h.png"),
    "preview_exr": (["preview", "{in}", "-o", "p.png", "--quiet"], "h.exr"),
    "preview_r16": (["preview", "{in}", "-o", "p.png", "--quiet"], "h.r16"),
    "preview_lsys": (["preview", "{in}", "-o", "p.png", "--quiet"], "g.lsys"),
    "fractal_ifs": (["fractal", "ifs", "--file", "{in}", "-o", "f.png", "--points", "1000", "--quiet"], "f.ifs"),
    "fractal_flame": (["fractal", "flame", "--file", "{in}", "-o", "f.png", "--points", "1000", "--quiet"],
                      "f.ifs"),
    "info_obj": (["info", "{in}"], "m.obj"),
    "info_glb": (["info", "{in}"], "m.glb"),
    "info_png": (["info", "{in}"], "h.png"),
    "info_exr": (["info", "{in}"], "h.exr"),
    "info_r16": (["info", "{in}"], "h.r16"),
    "info_lsys": (["info", "{in}"], "g.lsys"),
    "info_toml": (["info", "{in}"], "s.toml"),
    "info_ifs": (["info", "{in}"], "f.ifs"),
}


def args(verb: str) -> list:
    template, name = VERBS[verb]
    return [a.replace("{in}", name) for a in template]


CASES = []
for verb, (_, name) in VERBS.items():
    quoted = name.replace(".", r"\.")
    CASES.append(Case(f"fifo_{verb}", args(verb), fifos=[name], timeout=10,
                      message=rf"{quoted}: not a regular file \(a FIFO\)"))
    CASES.append(Case(f"dev_zero_{verb}", args(verb), links={name: "/dev/zero"}, timeout=10,
                      memory_cap=256 << 20, message=rf"{quoted}: not a regular file \(a character device\)"))
    CASES.append(Case(f"directory_{verb}", args(verb), files={f"{name}/x": "x"}, timeout=10,
                      message=rf"{quoted}: not a regular file \(a directory\)"))

# Files an input names.
CASES += [
    # A RAW height map's sidecar is read with it.
    Case("raw_sidecar_fifo", args("preview_r16"), files={"h.r16": b"\0\0" * 4}, fifos=["h.r16.json"],
         timeout=10, message=r"h\.r16\.json: not a regular file \(a FIFO\)"),
    # Scenes: every file a rendered object or its material names.
    Case("scene_mesh_fifo", args("render"), files={"s.toml": MESH_SCENE}, fifos=["m.obj"], timeout=10,
         message=r"s\.toml:\d+:\d+: error: file 'm\.obj': not a regular file \(a FIFO\)"),
    Case("scene_grammar_dir", args("render"),
         files={"s.toml": scene('[object.p]\ntype = "lsystem"\nfile = "g.lsys"\n'), "g.lsys/x": "x"},
         timeout=10, message=r"s\.toml:\d+:\d+: error: file 'g\.lsys': not a regular file \(a directory\)"),
    Case("scene_heightmap_dev_zero", args("render"),
         files={"s.toml": scene('[object.h]\ntype = "heightmap"\nfile = "h.png"\n')},
         links={"h.png": "/dev/zero"}, timeout=10, memory_cap=256 << 20,
         message=r"s\.toml:\d+:\d+: error: file 'h\.png': not a regular file \(a character device\)"),
    Case("scene_texture_dev_zero", args("render"),
         files={"s.toml": scene('[material.w]\ntexture = "t.png"\n\n[object.m]\ntype = "mesh"\nfile = "m.obj"\n'
                                'material = "w"\n'), "m.obj": OBJ},
         links={"t.png": "/dev/zero"}, timeout=10, memory_cap=256 << 20,
         message=r"s\.toml:\d+:\d+: error: file 't\.png': not a regular file \(a character device\)"),
    Case("scene_environment_fifo", args("render"),
         files={"s.toml": MESH_SCENE + '\n[environment]\ntype = "image"\nfile = "sky.png"\n', "m.obj": OBJ},
         fifos=["sky.png"], timeout=10, message=r"file 'sky\.png': not a regular file \(a FIFO\)"),
    # OBJ material libraries are never opened (OBJ materials are not read).
    Case("mtllib_dev_zero", args("preview_obj"), exit=0, timeout=20, memory_cap=512 << 20,
         files={"m.obj": "mtllib ../../../../../../../../dev/zero\nusemtl x\n" + OBJ}, expect_files=["p.png"]),
    Case("mtllib_fifo", args("preview_obj"), exit=0, timeout=20,
         files={"m.obj": "mtllib lib.mtl\nusemtl x\n" + OBJ}, fifos=["lib.mtl"], expect_files=["p.png"]),
    Case("mtllib_scene_dev_zero", args("render"), exit=0, timeout=20, memory_cap=512 << 20,
         files={"s.toml": MESH_SCENE, "m.obj": "mtllib /dev/zero\n" + OBJ}, expect_files=["r.png"]),
]
