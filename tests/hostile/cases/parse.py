"""Small files that used to take quadratic time or memory to parse: each must
finish in seconds, either with its result or with one clear refusal."""

from hostile import Case

MiB = 1 << 20


def terms(n: int) -> str:
    return "axiom: F(" + "+".join(["1"] * n) + ")\niterations: 1\n"


def module_names(n: int) -> str:
    names = " ".join(f"A{i}" for i in range(n))
    return f"module: {names}\naxiom: A0\niterations: 2\nA0 -> A1 A2\n"


def chain(n: int, iterations: int) -> str:
    # n declared symbols in a chain, derived for many steps: the exact growth
    # prediction must not cost symbols² per step.
    names = " ".join(f"B{i}" for i in range(n))
    rules = "\n".join(f"B{i} -> B{(i + 1) % n}" for i in range(n))
    return f"module: {names}\naxiom: B0\niterations: {iterations}\n{rules}\n"


def long_line(n: int) -> bytes:
    return b"axiom: F\niterations: 1\nF -> " + b"F" * n + b"\n"


def spheres(n: int) -> str:
    return "".join(f'[object.o{i}]\ntype = "sphere"\ncenter = [{i}, 0, 0]\n\n' for i in range(n))


def flame_vars(n: int) -> str:
    return "ifs: many vars\nmap 0.5 0 0 0.5 0 0 1\n" + "var linear 0.00001\n" * n


CASES = [
    Case("million_term_constant", ["lsystem", "g.lsys", "--quiet"], exit=0, files={"g.lsys": lambda: terms(10**6)},
         timeout=10),
    Case("hundred_thousand_module_names", ["lsystem", "g.lsys", "--quiet"], exit=0,
         files={"g.lsys": lambda: module_names(10**5)}, timeout=10),
    Case("long_chain_many_steps", ["lsystem", "g.lsys", "--quiet"], exit=0,
         files={"g.lsys": lambda: chain(2000, 20000)}, timeout=20),
    Case("module_name_too_long", ["lsystem", "g.lsys", "--quiet"],
         files={"g.lsys": "module: " + "x" * 100 + "\naxiom: F\n"}, message=r"g\.lsys:1:9: error: module name longer than 64"),
    Case("fifty_megabyte_line", ["lsystem", "g.lsys", "--quiet"], files={"g.lsys": lambda: long_line(50 * MiB)},
         message=r"g\.lsys: grammar file of 50\.0 MiB is larger than", timeout=10),
    Case("hundred_thousand_scene_objects", ["render", "s.toml", "-o", "r.png", "--size", "32", "--quiet"], exit=0,
         files={"s.toml": lambda: spheres(10**5)}, expect_files=["r.png"], timeout=30),
    Case("hundred_thousand_flame_vars", ["fractal", "flame", "--file", "f.ifs", "-o", "f.png", "--size", "64",
                                         "--quiet"], exit=0,
         files={"f.ifs": lambda: flame_vars(10**5)}, expect_files=["f.png"], timeout=10),
    # proc info's SVG scan (a linear scan, not an XML parser).
    Case("info_svg_empty", ["info", "d.svg"], files={"d.svg": ""}, message=r"d\.svg: no <svg> element"),
    Case("info_svg_unclosed", ["info", "d.svg"], files={"d.svg": "<svg width=\"1\""},
         message=r"d\.svg: the <svg> tag is not closed"),
    Case("info_svg_million_shapes", ["info", "d.svg"], exit=0, timeout=20,
         files={"d.svg": "<svg width=\"1\">" + "<line/>" * 1000000 + "<metadata><proc a=\"" + "x" * 100000}),
]
