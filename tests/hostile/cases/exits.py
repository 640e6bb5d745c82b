"""The README's exit codes over every verb: a missing input is bad input
(exit 2, `NAME: file not found`) for every verb and sub-verb that reads a
file; a runtime failure (an output folder that does not exist, a limit
reached while running) is exit 1 for every verb."""

from hostile import Case
from _inputs import GRAMMAR, OBJ, MESH_SCENE
from open import VERBS, args

CASES = []
for verb, (_, name) in VERBS.items():
    quoted = name.replace(".", r"\.")
    CASES.append(Case(f"missing_{verb}", args(verb), message=rf"^proc [a-z]+( [a-z]+)?: error: {quoted}: file not found$"))

# Files a scene names: missing is exit 2 too, at the scene's key.
CASES += [
    Case("missing_scene_mesh", ["render", "s.toml", "-o", "r.png", "--quiet"], files={"s.toml": MESH_SCENE},
         message=r"s\.toml:\d+:\d+: error: file 'm\.obj' not found"),
    Case("missing_scene_environment", ["render", "s.toml", "-o", "r.png", "--quiet"],
         files={"s.toml": MESH_SCENE + '\n[environment]\ntype = "image"\nfile = "sky.png"\n', "m.obj": OBJ},
         message=r"s\.toml:\d+:\d+: error: file 'sky\.png' not found"),
]

# Runtime failures: exit 1, for every verb.
NO_DIR = "no/such/dir"
CASES += [
    Case("runtime_terrain", ["terrain", "--size", "33", "-o", f"{NO_DIR}/h.png", "--quiet"], exit=1,
         message=r"does not exist"),
    Case("runtime_noise", ["noise", "--size", "32", "-o", f"{NO_DIR}/n.png", "--quiet"], exit=1,
         message=r"does not exist"),
    Case("runtime_lsystem", ["lsystem", "g.lsys", "--mesh", f"{NO_DIR}/m.obj", "--quiet"], exit=1,
         files={"g.lsys": GRAMMAR}, message=r"does not exist"),
    Case("runtime_lsystem_limit", ["lsystem", "g.lsys", "-n", "30", "--max-modules", "1000", "--quiet"], exit=1,
         files={"g.lsys": GRAMMAR}, message=r"modules"),
    Case("runtime_render", ["render", "s.toml", "-o", f"{NO_DIR}/r.png", "--quiet"], exit=1,
         files={"s.toml": MESH_SCENE, "m.obj": OBJ}, message=r"does not exist"),
    Case("runtime_preview", ["preview", "m.obj", "-o", f"{NO_DIR}/p.png", "--quiet"], exit=1,
         files={"m.obj": OBJ}, message=r"does not exist"),
    Case("runtime_fractal", ["fractal", "mandelbrot", "--size", "32x24", "-o", f"{NO_DIR}/f.png", "--quiet"],
         exit=1, message=r"does not exist"),
    Case("runtime_fractal_svg", ["fractal", "koch", "--svg", f"{NO_DIR}/k.svg", "--quiet"], exit=1,
         message=r"does not exist"),
]
