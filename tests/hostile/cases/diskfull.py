"""A full disk (a 1 MiB tmpfs the runner mounts; skipped where mounting is not
allowed): every writer reports the failed write (exit 1, one line naming the
file), leaves no partial file and no temporary, and the previous version of
the output survives unchanged."""

from hostile import Case

FULL = r"cannot write: No space left on device"
OLD = b"previous output\n"


def filler(others: int = 0) -> dict:
    """A file that fills the 1 MiB tmpfs beside `others` one-page files: the next byte written fails."""
    return {"filler.bin": b"\0" * ((1 << 20) - 4096 * others)}


GRAMMAR = "axiom: F\niterations: 6\nangle: 25\nF -> F[+F]F[-F]F\n"


def full(name, args, message=FULL, previous=None, files=None):
    return Case(name, args, exit=1, message=message, tmpfs="1M", previous=previous or {}, files=files or {})


CASES = [
    full(f"mesh_{ext}", ["terrain", "--size", "257", "-q", "--mesh", f"t.{ext}"],
         message=rf"t\.{ext}: {FULL}", previous={f"t.{ext}": OLD})
    for ext in ("obj", "ply", "stl", "off", "glb")
] + [
    full("plant_obj_with_materials", ["lsystem", "g.lsys", "-q", "--mesh", "p.obj"], message=rf"p\.obj: {FULL}",
         files={"g.lsys": GRAMMAR}, previous={"p.obj": OLD, "p.mtl": OLD}),
    full("height_png", ["terrain", "--size", "1025", "-q", "--height", "h.png"], message=rf"h\.png: {FULL}",
         previous={"h.png": OLD}),
    full("height_exr", ["terrain", "--size", "1025", "-q", "--height", "h.exr"],
         message=r"h\.exr: cannot write: .*(write|space)", previous={"h.exr": OLD}),
    full("height_tiff", ["terrain", "--size", "1025", "-q", "--height", "h.tif"],
         message=r"h\.tif: cannot write: .*(rite|space)", previous={"h.tif": OLD}),
    # The sidecar fits, the samples do not: neither is written.
    full("height_raw_and_sidecar", ["terrain", "--size", "1025", "-q", "--height", "h.r16"],
         message=rf"h\.r16: {FULL}", previous={"h.r16": OLD, "h.r16.json": OLD}),
    full("svg", ["fractal", "koch", "--level", "8", "-q", "--svg", "k.svg"], message=rf"k\.svg: {FULL}",
         previous={"k.svg": OLD}),
    full("json_file", ["terrain", "--size", "3", "-q", "--json=r.json"], message=rf"r\.json: {FULL}",
         files=filler()),
    full("saved_scene", ["render", "s.toml", "-q", "--size", "8x8", "-o", "r.png", "--save-scene", "saved.toml"],
         message=rf"saved\.toml: {FULL}", files={"s.toml": "[object.ball]\ntype = \"sphere\"\n", **filler(1)}),
]
