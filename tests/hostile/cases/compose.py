"""Scenes that compose: includes that loop, nest or fan out, scatters and
instances past what memory holds — each refused with one clear message
(or finished), never a hang."""

from hostile import Case

PLANE = '[object.p]\ntype = "plane"\n[object.b]\ntype = "sphere"\nradius = 0.1\n'


def fan(depth: int, width: int) -> dict:
    # f0 includes f1 `width` times, f1 includes f2 … : width^depth reads.
    files = {}
    for k in range(depth):
        files[f"f{k}.toml"] = "include = [" + ", ".join([f'"f{k + 1}.toml"'] * width) + "]\n"
    files[f"f{depth}.toml"] = PLANE
    return files


def nest(depth: int) -> dict:
    files = {f"n{k}.toml": f'include = ["n{k + 1}.toml"]\n' for k in range(depth)}
    files[f"n{depth}.toml"] = PLANE
    return files


def scatter(extra: str) -> str:
    return PLANE + '[object.s]\ntype = "scatter"\nsource = "b"\non = "p"\n' + extra


RENDER = ["render", "s.toml", "-o", "r.png", "--size", "16", "--quiet"]

CASES = [
    Case("include_cycle", ["render", "a.toml", "-o", "r.png", "--quiet"],
         files={"a.toml": 'include = ["b.toml"]\n', "b.toml": 'include = ["a.toml"]\n'},
         message=r"b\.toml:1:12: error: include cycle: a\.toml → b\.toml → a\.toml"),
    Case("include_self", ["render", "a.toml", "-o", "r.png", "--quiet"], files={"a.toml": 'include = ["a.toml"]\n'},
         message=r"a\.toml:1:12: error: include cycle"),
    Case("include_nested_past_16", ["render", "n0.toml", "-o", "r.png", "--quiet"], files=nest(20),
         message=r"includes nest deeper than 16 files"),
    Case("include_fan_out_exponential", ["render", "f0.toml", "-o", "r.png", "--quiet"], files=fan(12, 4),
         message=r"more than 1024 includes in all", timeout=20),
    Case("include_missing", ["render", "s.toml", "-o", "r.png", "--quiet"], files={"s.toml": 'include = ["gone.toml"]\n'},
         message=r"s\.toml:1:12: error: included file 'gone\.toml': file not found"),
    Case("include_fifo", ["render", "s.toml", "-o", "r.png", "--quiet"], files={"s.toml": 'include = ["p.toml"]\n'},
         fifos=["p.toml"], message=r"s\.toml:1:12: error: included file 'p\.toml': ", timeout=10),
    Case("include_directory", ["render", "s.toml", "-o", "r.png", "--quiet"],
         files={"s.toml": 'include = ["."]\n'}, message=r"s\.toml:1:12: error: included file '\.'"),
    Case("include_binary", ["render", "s.toml", "-o", "r.png", "--quiet"],
         files={"s.toml": 'include = ["x.toml"]\n', "x.toml": b"\x00\xff\xfe" * 1000},
         message=r"x\.toml:1:\d+: error: invalid UTF-8"),
    Case("scatter_count_past_memory", RENDER, files={"s.toml": scatter("count = 1000000000\n")},
         exit=(1, 2, 3), message=r"scatter|memory|instances", timeout=20),
    Case("scatter_density_astronomical", RENDER, files={"s.toml": scatter("density = 1e300\n")},
         exit=(1, 2, 3), message=r"candidates", timeout=10),
    Case("scatter_density_past_min_distance", RENDER, files={"s.toml": scatter("density = 1\nmin_distance = 1\n")},
         message=r"s\.toml:10:11: error: 'density' = 1 is more than min_distance 1 allows"),
    Case("scatter_on_itself", RENDER, files={"s.toml": PLANE + '[object.s]\ntype = "scatter"\nsource = "b"\n'
                                                      'on = "s"\ncount = 1\n'},
         message=r"object 's' scatters on itself"),
    Case("instance_chain", RENDER,
         files={"s.toml": PLANE + '[object.i]\ntype = "instance"\nsource = "b"\n[object.j]\ntype = "instance"\n'
                                  'source = "i"\n'},
         message=r"object 'j' places 'i', a instance"),
    Case("scatter_window_off_the_float_range", RENDER,
         files={"s.toml": '[object.p]\ntype = "plane"\nsize = [1e30, 1e30]\n[object.b]\ntype = "sphere"\n'
                          '[object.s]\ntype = "scatter"\nsource = "b"\non = "p"\ncount = 10\n'},
         exit=0, expect_files=["r.png"], timeout=20),
    # Embree 3 asserts on ray origins whose products with 1/direction
    # overflow: the lens is bounded, and a ray it cannot make stays a pinhole ray.
    Case("lens_huge_aperture", RENDER,
         files={"s.toml": PLANE + '[camera]\nposition = [0, 5, 5]\nlook_at = [0, 0, 0]\naperture = 1e30\n'},
         message=r"s\.toml:9:12: error: 'aperture' = 1e\+30 is out of range \(0 … 1e\+09\)"),
    Case("lens_largest_aperture_tiny_focus", RENDER,
         files={"s.toml": PLANE + '[camera]\nposition = [0, 5, 5]\nlook_at = [0, 0, 0]\naperture = 1e9\n'
                                  'focus_distance = 1e-30\n'},
         exit=0, expect_files=["r.png"]),
]


def overlapping_triangles(n: int) -> str:
    # n long thin triangles across the whole square: each covers every bin.
    lines = [f"v 0 0 {i / n:.9f}\nv 1 0 {i / n:.9f}\nv 1 0 {(i + 0.5) / n:.9f}" for i in range(n)]
    lines = []
    for i in range(n):
        lines.append(f"v 0 0 0\nv 1 0 1\nv 1 0 {1 - (i + 1) / (2 * n):.9f}")
    faces = [f"f {3 * i + 1} {3 * i + 2} {3 * i + 3}" for i in range(n)]
    return "\n".join(lines + faces) + "\n"


def blended_shells(n: int) -> str:
    out = ['[render]\nmax_depth = 64\n[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\n'
           '[material.g]\nalpha = 0.5\nblend = ["src_alpha", "one_minus_src_alpha"]\nreflective = [1, 1, 1]\n']
    for i in range(n):
        out.append(f'[object.q{i}]\ntype = "plane"\nsize = [4, 4]\nrotate = [90, 0, 0]\ntranslate = [0, 0, {-0.1 * i}]\n'
                   'material = "g"\n')
    return "".join(out)


CASES += [
    Case("scatter_surface_far_from_origin", RENDER,
         files={"s.toml": '[object.p]\ntype = "plane"\ntranslate = [1e20, 0, 0]\n[object.b]\ntype = "sphere"\n'
                          '[object.s]\ntype = "scatter"\nsource = "b"\non = "p"\ndensity = 1\n'},
         message=r"scatter surface lies too far from the origin"),
    Case("scatter_mesh_all_overlapping", ["render", "s.toml", "-o", "r.png", "--size", "16", "--quiet"],
         files={"m.obj": lambda: overlapping_triangles(200000),
                "s.toml": '[object.m]\ntype = "mesh"\nfile = "m.obj"\n[object.b]\ntype = "sphere"\n'
                          '[object.s]\ntype = "scatter"\nsource = "b"\non = "m"\ncount = 10\n'},
         message=r"overlap too much seen from above", timeout=30),
    Case("blended_reflective_shells", ["render", "s.toml", "-o", "r.png", "--size", "16", "--quiet"],
         files={"s.toml": lambda: blended_shells(12)}, exit=0, expect_files=["r.png"], timeout=30),
    Case("scatter_on_ifs_points", RENDER,
         files={"f.ifs": "ifs: two\nmap 0.5 0 0 0.5 0 0 1\nmap 0.5 0 0 0.5 0.5 0 1\n",
                "s.toml": '[object.f]\ntype = "fractal"\nkind = "ifs"\nfile = "f.ifs"\n[object.b]\ntype = "sphere"\n'
                          '[object.s]\ntype = "scatter"\nsource = "b"\non = "f"\ncount = 3\n'},
         message=r"scatters on 'f', a point set"),
]

CASES += [
    Case("layers_hundred_thousand", RENDER,
         files={"s.toml": lambda: PLANE + '[material.m]\nlayers = [' +
                ", ".join(['{ texture = "checker" }'] * 100000) + ']\n'},
         message=r"s\.toml:7:10: error: at most 16 texture layers \(got 100000\)", timeout=20),
    Case("julia_nan", RENDER, files={"s.toml": PLANE + '[material.m]\ntexture = "julia:nan,0"\n'},
         message=r"s\.toml:7:11: error: 'texture' = \"julia:nan,0\": a Julia texture is"),
    Case("displaced_plane_absurdly_long", RENDER,
         files={"s.toml": '[object.p]\ntype = "plane"\nsize = [2, 5e17]\ndisplace = "clouds"\nresolution = 3\n'},
         exit=(1, 2), message=r"displaced plane .* rows deep"),
    Case("ifs_empty_file", RENDER,
         files={"f.ifs": "", "s.toml": '[object.f]\ntype = "fractal"\nkind = "ifs"\nfile = "f.ifs"\n'},
         exit=(1, 2), message=r"f\.ifs|IFS"),
    Case("include_hundred_thousand_names", RENDER,
         files={"s.toml": lambda: "include = [" + ", ".join(['"x.toml"'] * 100000) + "]\n",
                "x.toml": PLANE},
         message=r"more than 1024 includes in all", timeout=20),
]
