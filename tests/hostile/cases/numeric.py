"""Bad numbers on the command line: empty, not finite, negative counts,
digits past 64 bits, and scales that overflow what the outputs can hold.
Each is one usage error (exit 2) naming the option, before any work."""

from hostile import Case

GRAMMAR = "axiom: F\niterations: 1\nF -> F+F\n"

# (verb arguments, option) for numeric options of every verb: each gets "".
OPTIONS = [
    (["terrain", "-o", "h.png", "--size", "33"], "--amplitude"),
    (["terrain", "-o", "h.png", "--size", "33"], "--roughness"),
    (["terrain", "-o", "h.png", "--size", "33"], "--cell-size"),
    (["terrain", "-o", "h.png", "--size", "33"], "--height-scale"),
    (["terrain", "--mesh", "t.obj", "--size", "33"], "--decimate"),
    (["terrain", "--mesh", "t.obj", "--size", "33"], "--triangles"),
    (["noise", "-o", "n.png", "--size", "32"], "--frequency"),
    (["noise", "-o", "n.png", "--size", "32"], "--octaves"),
    (["noise", "-o", "n.png", "--size", "32"], "--lacunarity"),
    (["noise", "-o", "n.png", "--size", "32"], "--z"),
    (["noise", "-o", "n.png", "--size", "32"], "--w"),
    (["noise", "-o", "n.png", "--size", "32"], "--warp"),
    (["noise", "sample"], "--frequency"),
    (["lsystem", "g.lsys"], "--iterations"),
    (["lsystem", "g.lsys"], "--max-modules"),
    (["lsystem", "g.lsys"], "--trace"),
    (["lsystem", "g.lsys", "--mesh", "p.obj"], "--sides"),
    (["fractal", "mandelbrot", "-o", "m.png", "--size", "32"], "--iterations"),
    (["fractal", "mandelbrot", "-o", "m.png", "--size", "32"], "--spp"),
    (["fractal", "menger", "--mesh", "m.obj"], "--level"),
    (["fractal", "ifs", "--file", "f.ifs", "-o", "i.png", "--size", "32"], "--points"),
    (["fractal", "ifs", "--file", "f.ifs", "-o", "i.png", "--size", "32"], "--depth"),
]
IFS = "ifs: square\nmap 0.5 0 0 0.5 0 0 1\nmap 0.5 0 0 0.5 0.5 0 1\n"
FILES = {"g.lsys": GRAMMAR, "f.ifs": IFS}


def bad(name: str, args: list[str], option: str, value: str, message: str) -> Case:
    return Case(name, args + [option, value, "--quiet"], files=FILES,
                message=option + ": .*" + message)


CASES = []
for args, option in OPTIONS:
    CASES.append(bad(f"{args[0]}{'_' + args[1] if args[1] in ('sample', 'mandelbrot', 'menger', 'ifs') else ''}"
                     f"{option.replace('-', '_')}_empty", args, option, "", "an empty value is not a number"))
CASES += [
    bad("noise_z_nan", ["noise", "-o", "n.png", "--size", "32"], "--z", "nan", "'nan' is not a finite number"),
    bad("noise_w_inf", ["noise", "-o", "n.png", "--size", "32"], "--w", "inf", "'inf' is not a finite number"),
    bad("terrain_amplitude_overflow", ["terrain", "-o", "h.png", "--size", "33"], "--amplitude", "1e400",
        "out of the range of a double"),
    bad("terrain_triangles_negative", ["terrain", "--mesh", "t.obj", "--size", "33"], "--triangles", "-7",
        "negative"),
    bad("terrain_triangles_one", ["terrain", "--mesh", "t.obj", "--size", "33"], "--triangles", "1", "at least 2"),
    bad("terrain_triangles_huge", ["terrain", "--mesh", "t.obj", "--size", "33"], "--triangles", "9" * 40,
        "out of range"),
    bad("terrain_precision_empty", ["terrain", "--mesh", "t.obj", "--size", "33"], "--precision", "", "not in range"),
    bad("terrain_precision_nan", ["terrain", "--mesh", "t.obj", "--size", "33"], "--precision", "nan",
        "not in range 0 to 17"),
    bad("lsystem_precision_negative", ["lsystem", "g.lsys", "--mesh", "p.obj"], "--precision", "-1",
        "not in range 0 to 17"),
    bad("fractal_precision_huge", ["fractal", "menger", "--mesh", "m.obj"], "--precision", "9" * 30,
        "not in range 0 to 17"),
    bad("lsystem_max_modules_negative", ["lsystem", "g.lsys"], "--max-modules", "-1", "negative"),
    bad("lsystem_max_modules_huge", ["lsystem", "g.lsys"], "--max-modules", "9" * 100_000, "out of range"),
    bad("lsystem_trace_negative", ["lsystem", "g.lsys"], "--trace", "-1", "negative"),
    bad("ifs_depth_negative", ["fractal", "ifs", "--file", "f.ifs", "-o", "i.png", "--size", "32"], "--depth", "-1",
        "negative"),
    Case("noise_octaves_words", ["noise", "-o", "n.png", "--size", "32", "--octaves", "eight", "--quiet"],
         message=r"^proc noise: error: Could not convert: --octaves = eight \(see 'proc noise --help'\)$"),
    Case("terrain_amplitude_trailing", ["terrain", "-o", "h.png", "--size", "33", "--amplitude", "1.5x", "--quiet"],
         message=r"Could not convert: --amplitude = 1\.5x"),
    # Scales that overflow float vertices or the curvature's differences.
    Case("terrain_mesh_height_scale_1e308", ["terrain", "--size", "33", "--height-scale", "1e308", "--mesh", "t.obj",
                                             "--quiet"], message=r"height scale 1e\+308 makes heights overflow"),
    Case("terrain_curvature_height_scale_1e308", ["terrain", "--size", "33", "--height-scale", "1e308",
                                                  "--curvature", "c.exr", "--quiet"],
         message=r"no curvature can be computed"),
]

# Deep zoom (issue 16): any radius parses, but what cannot be computed is
# refused before any work, with nothing written.
M = ["fractal", "mandelbrot", "-o", "m.png", "--size", "32x18", "--quiet"]
CASES += [
    Case("deep_radius_past_the_precision_cap", M + ["--radius", "1e-99999999"],
         message=r"needs \d+ bits of precision, more than the 16777216 proc supports"),
    Case("deep_radius_exponent_beyond_1e9", M + ["--radius", "1e-99999999999"], message=r"has a bad exponent"),
    Case("deep_radius_zero", M + ["--radius", "0e-5000"], message=r"must be positive"),
    Case("deep_radius_negative", M + ["--radius", "-1e-400"], message=r"must be positive"),
    Case("deep_center_not_a_number", M + ["--center", "0x1p3,0", "--radius", "1e-400"],
         message=r"is not a decimal number"),
    Case("deep_center_nan", M + ["--center", "nan,0", "--radius", "1e-400"], message=r"is not a decimal number"),
    Case("deep_bla_tolerance_zero", M + ["--bla-tolerance", "0"], message=r"--bla-tolerance 0: use a number in \(0, 1\)"),
    Case("deep_bla_tolerance_nan", M + ["--bla-tolerance", "nan"], message=r"--bla-tolerance"),
    Case("deep_number_double_too_deep", M + ["--radius", "1e-300", "--number", "double"],
         message=r"--number double: a pixel spacing of 1e-301 has deltas whose squares leave double's range"),
    Case("deep_number_unknown", M + ["--number", "quad"], message=r"--number: quad not in \{auto,double,floatexp\}"),
    Case("deep_method_unknown", M + ["--method", "fast"], message=r"--method: fast not in \{auto,double,perturbation\}"),
    Case("deep_method_on_julia", ["fractal", "julia", "-o", "j.png", "--method", "perturbation", "--quiet"],
         message=r"only mandelbrot has a perturbation path"),
    Case("deep_reference_half", M + ["--radius", "1e-400", "--reference", "0.25"], message=r"expected RE,IM"),
    Case("deep_reference_empty_parts", M + ["--radius", "1e-400", "--reference", ","],
         message=r"--reference ,: expected RE,IM \(both parts\)"),
    Case("deep_reference_shallow", M + ["--reference", "0.25,0"], message=r"--reference applies to perturbation"),
    Case("deep_reference_check_negative", M + ["--reference-check", "-5"], message=r"--reference-check: .-5. is negative"),
    Case("deep_distance_colouring", M + ["--radius", "1e-400", "--colouring", "distance"],
         message=r"--colouring distance needs the double path"),
    Case("deep_julia_refused", ["fractal", "julia", "-o", "j.png", "--radius", "1e-400", "--quiet"],
         message=r"a zoom of 1e400 needs perturbation, which proc has for mandelbrot only"),
    # 1e9 iterations of a reference orbit would need 57 GB: refused by the memory check.
    Case("deep_orbit_memory", M + ["--radius", "1e-400", "--iterations", "1000000000"],
         message=r"the reference orbit needs .* more than the memory limit"),
]
