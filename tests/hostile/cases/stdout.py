"""Data on stdout into /dev/full: the failed write is reported (exit 1, one
line), and the run's file outputs are not committed (the previous ones
survive)."""

from hostile import Case

FULL = r"stdout: cannot write: No space left on device"
GRAMMAR = "axiom: F\niterations: 4\nangle: 25\nF -> F[+F]F[-F]F\n"
OLD = b"previous output\n"


def into_full(name, args, **kw):
    return Case(name, args, exit=1, message=FULL, stdout="/dev/full", **kw)


CASES = [
    into_full("emit_string", ["lsystem", "g.lsys", "--emit", "string", "-q"], files={"g.lsys": GRAMMAR}),
    into_full("emit_interpreted", ["lsystem", "g.lsys", "--emit", "interpreted", "-q"], files={"g.lsys": GRAMMAR}),
    # The string fails before the mesh is written; the old mesh stays.
    into_full("emit_with_mesh", ["lsystem", "g.lsys", "--emit", "string", "--json=r.json", "--mesh", "p.ply", "-q"],
              files={"g.lsys": GRAMMAR}, previous={"p.ply": OLD, "r.json": OLD}),
    into_full("noise_sample", ["noise", "sample"], stdin=b"0.5 0.5\n1.5 2.5\n" * 1000),
    into_full("json_to_stdout", ["terrain", "--size", "17", "-q", "--json"]),
    # The image is written, then the JSON on stdout fails: the image is not committed.
    into_full("json_after_image", ["noise", "--size", "16", "-q", "-o", "n.png", "--json"],
              previous={"n.png": OLD}),
    into_full("lint_warnings", ["lsystem", "check", "w.lsys"],
              files={"w.lsys": "axiom: F\niterations: 1\nangle: 90\nX -> F\n"}),
]
