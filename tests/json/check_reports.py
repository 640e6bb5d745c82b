#!/usr/bin/env python3
"""Runs every proc verb with --json and validates each object against
docs/report.schema.json (issue 17), with checks the schema cannot make:

  * `--json` alone: stdout is exactly one JSON object, the human summary
    goes to stderr; `--json=FILE` writes the same shape to the file and
    leaves stdout to the verb's data;
  * every listed output exists and has the listed size in bytes;
  * the command named in the object is the verb that ran.

Usage: check_reports.py --proc build/release/cli/proc --root SOURCE_DIR
Exit 0 all valid, 1 a failure (each printed), 77 python3-jsonschema missing.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

try:
    import jsonschema
except ImportError:
    print("python3-jsonschema is not installed: skipped")
    sys.exit(77)


def commands(root):
    g = os.path.join(root, "grammars")
    gallery = os.path.join(root, "gallery")
    # (verb, args, stdin). {d} is the run's folder.
    return [
        ("terrain", ["terrain", "--size", "65", "--height", "{d}/h.png", "--normal", "{d}/n.png",
                     "--mesh", "{d}/t.obj"], None),
        ("terrain", ["terrain", "--size", "33", "--height", "{d}/h.exr", "--slope", "{d}/s.png"], None),
        ("noise", ["noise", "--size", "32", "-o", "{d}/n.png"], None),
        ("noise", ["noise", "--size", "32", "--type", "fbm", "--octaves", "4", "--height", "{d}/nh.png"], None),
        ("noise sample", ["noise", "sample"], "0.5 0.5 0.5\n1 2\n0.1 0.2 0.3 0.4\n"),
        ("lsystem", ["lsystem", f"{g}/abop-1.24a.lsys", "--mesh", "{d}/p.glb", "--svg", "{d}/p.svg"], None),
        ("lsystem", ["lsystem", f"{g}/abop-2.6a.lsys", "-n", "3"], None),
        ("lsystem check", ["lsystem", "check", f"{g}/abop-1.24a.lsys"], None),
        ("lsystem check", ["lsystem", "check", "{d}/lint.lsys"], None),
        ("render", ["render", f"{gallery}/plants.toml", "--size", "32x24", "-o", "{d}/r.png"], None),
        ("preview", ["preview", f"{g}/abop-1.24a.lsys", "--size", "32x24", "-o", "{d}/pv.png"], None),
        ("fractal", ["fractal", "mandelbrot", "--size", "32x24", "-o", "{d}/m.png",
                     "--iterations-out", "{d}/m.exr"], None),
        ("fractal", ["fractal", "mandelbrot", "--size", "16x12", "--center", "-0.75,0.1", "--radius", "1e-30",
                     "--iterations", "200", "-o", "{d}/deep.png"], None),
        ("fractal", ["fractal", "koch", "--svg", "{d}/k.svg", "-o", "{d}/k.png", "--size", "32x32"], None),
        ("fractal", ["fractal", "menger", "--level", "1", "--mesh", "{d}/me.ply"], None),
        ("fractal", ["fractal", "ifs", "--file", f"{g}/ifs/fern.ifs", "--size", "32x32", "--points", "2000",
                     "-o", "{d}/i.png"], None),
        ("fractal", ["fractal", "flame", "--file", f"{g}/ifs/flame.ifs", "--size", "32x32", "--points", "2000",
                     "-o", "{d}/f.png"], None),
        ("fractal", ["fractal", "plasma", "--size", "33", "-o", "{d}/pl.png"], None),
        ("fractal", ["fractal", "dla", "--size", "32", "--points", "50", "-o", "{d}/dla.png"], None),
        # After the runs above: what they wrote, and the inputs they read.
        ("info", ["info", "{d}/h.png", "{d}/h.exr", "{d}/t.obj", "{d}/p.glb", "{d}/me.ply", "{d}/m.exr",
                  f"{g}/abop-2.6a.lsys", f"{gallery}/plants.toml", f"{g}/ifs/fern.ifs", f"{g}/ifs/flame.ifs",
                  "{d}/k.svg", "{d}/p.svg"],
         None),
    ]


def check_object(obj, verb, validator, where):
    problems = [f"{where}: {e.json_path}: {e.message}" for e in validator.iter_errors(obj)]
    if obj.get("command") != verb:
        problems.append(f"{where}: command is {obj.get('command')!r}, ran {verb!r}")
    for o in obj.get("outputs", []):
        path = o.get("path", "")
        if not os.path.isfile(path):
            problems.append(f"{where}: output {path} does not exist")
        elif os.path.getsize(path) != o.get("bytes"):
            problems.append(f"{where}: output {path} is {os.path.getsize(path)} bytes, listed {o.get('bytes')}")
    return problems


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--proc", required=True)
    ap.add_argument("--root", required=True)
    args = ap.parse_args()
    with open(os.path.join(args.root, "docs", "report.schema.json")) as f:
        schema = json.load(f)
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    problems = []
    verbs_seen = set()
    with tempfile.TemporaryDirectory(prefix="proc-json-") as d:
        with open(os.path.join(d, "lint.lsys"), "w") as f:
            f.write("axiom: A\nA -> B\nQ -> A\n")
        for n, (verb, argv, stdin) in enumerate(commands(args.root)):
            argv = [a.replace("{d}", d) for a in argv]
            where = " ".join(argv)
            # --json alone: one object on stdout; the summary (not --quiet) on stderr.
            r = subprocess.run([args.proc] + argv + ["--json"], input=(stdin or "").encode(),
                               capture_output=True, timeout=300)
            if r.returncode != 0:
                problems.append(f"{where} --json: exit {r.returncode}: {r.stderr.decode()[-300:]}")
                continue
            try:
                obj = json.loads(r.stdout)
            except ValueError as e:
                problems.append(f"{where} --json: stdout is not one JSON object: {e}")
                continue
            problems += check_object(obj, verb, validator, where + " --json")
            if verb not in ("noise sample", "lsystem check", "info") and "done in" not in r.stderr.decode():
                problems.append(f"{where} --json: no summary on stderr")
            verbs_seen.add(verb)
            # --json=FILE: the same shape in the file; stdout keeps the verb's data.
            report = os.path.join(d, f"report-{n}.json")
            r = subprocess.run([args.proc] + argv + [f"--json={report}", "--quiet"],
                               input=(stdin or "").encode(), capture_output=True, timeout=300)
            if r.returncode != 0:
                problems.append(f"{where} --json=FILE: exit {r.returncode}: {r.stderr.decode()[-300:]}")
                continue
            with open(report) as f:
                problems += check_object(json.load(f), verb, validator, where + " --json=FILE")
            if stdin or verb == "info":
                if verb == "info":
                    if not r.stdout.decode().startswith(argv[1] + ": image,"):
                        problems.append(f"{where} --json=FILE: the text form is missing from stdout")
                    continue
                # The same numbers as the text form, point by point.
                text = [[float(x) for x in line.split()] for line in r.stdout.decode().splitlines()]
                listed = [[s["value"]] + s["gradient"] for s in obj["results"]["samples"]]
                if text != listed:
                    problems.append(f"{where}: --json samples {listed} differ from the text {text}")
    every = set(schema["properties"]["command"]["enum"])
    if verbs_seen != every:
        problems.append(f"verbs not checked: {sorted(every - verbs_seen)}")
    for p in problems:
        print("fail ", p)
    print(f"{len(commands(args.root)) * 2} reports of {len(verbs_seen)} verbs checked, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
