"""Inputs that used to crash: deep expression nesting, GLB accessors that lie."""

from hostile import Case
from _util import grammar, nested, triangle_glb

DEEP = 100_000

CASES = [
    Case("deep_parentheses", ["lsystem", "g.lsys", "--quiet"],
         files={"g.lsys": grammar("", axiom="F" + nested(DEEP))}, message=r"g\.lsys:\d+:\d+: error: .*nest"),
    Case("deep_unary_minus", ["lsystem", "g.lsys", "--quiet"],
         files={"g.lsys": grammar("", axiom="F(" + "-" * DEEP + "1)")}, message=r"g\.lsys:\d+:\d+: error: .*nest"),
    Case("deep_power", ["lsystem", "g.lsys", "--quiet"],
         files={"g.lsys": grammar("", axiom="F(" + "2^" * DEEP + "1)")}, message=r"g\.lsys:\d+:\d+: error: .*nest"),
    Case("deep_calls", ["lsystem", "g.lsys", "--quiet"],
         files={"g.lsys": grammar("", axiom="F" + nested(DEEP, "(sin(", "))", "1")[1:-1])},
         message=r"g\.lsys:\d+:\d+: error: .*nest"),
    Case("deep_scene_lsystem", ["render", "s.toml", "-o", "r.png", "--quiet"],
         files={"g.lsys": grammar("", axiom="F" + nested(DEEP)),
                "s.toml": "[object.p]\ntype = \"lsystem\"\nfile = \"g.lsys\"\n"},
         message=r"g\.lsys:\d+:\d+: error: .*nest"),
    Case("glb_huge_count", ["preview", "m.glb", "-o", "p.png", "--quiet"],
         files={"m.glb": triangle_glb(count=4_000_000_000)}, message=r"m\.glb"),
    Case("glb_huge_offset", ["preview", "m.glb", "-o", "p.png", "--quiet"],
         files={"m.glb": triangle_glb(offset=1 << 62)}, message=r"m\.glb"),
    Case("glb_index_out_of_range", ["preview", "m.glb", "-o", "p.png", "--quiet"],
         files={"m.glb": triangle_glb(index=7)}, message=r"m\.glb.*index"),
]
