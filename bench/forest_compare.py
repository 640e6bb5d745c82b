#!/usr/bin/env python3
"""The forest against itself with one tree (docs/PERFORMANCE.md).

Runs `proc render` on gallery/forest.toml, bench/scenes/forest-1.toml and
bench/scenes/forest-each-1.toml in turn, N rounds interleaved (the machine is
shared: each round runs all three back to back), and prints the median wall
time, peak resident memory (GNU time's %M) and the median stage times from
--json, with the ratios to the one-tree scene.

    python3 bench/forest_compare.py --proc build/release/cli/proc --rounds 5
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = [("forest", "gallery/forest.toml"), ("one tree", "bench/scenes/forest-1.toml"),
          ("one placement each", "bench/scenes/forest-each-1.toml")]
STAGES = ["generate", "scatter", "bvh", "render"]


def run(proc, scene, out, extra):
    js = out + ".json"
    cmd = ["/usr/bin/time", "-f", "%e %M", proc, "render", scene, "-o", out, "--quiet", "--json=" + js] + extra
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    if r.returncode != 0:
        sys.exit(f"{scene}: {r.stderr.strip()}")
    wall, rss = r.stderr.strip().splitlines()[-1].split()
    with open(js) as f:
        stats = json.load(f)["stats"]
    return float(wall), int(rss) / 1024.0, stats


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--proc", default=os.path.join(ROOT, "build/release/cli/proc"))
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--size", default=None, help="override the render size, e.g. 960x540")
    a = ap.parse_args()
    extra = ["--size", a.size] if a.size else []
    rows = {name: [] for name, _ in SCENES}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(a.rounds):
            for name, scene in SCENES:
                rows[name].append(run(os.path.abspath(a.proc), scene, os.path.join(tmp, "out.png"), extra))
    base = None
    print(f"| scene | wall s | peak MiB | " + " | ".join(f"{s} s" for s in STAGES) +
          " | instances | instanced primitives |")
    print("|---|---:|---:|" + "---:|" * len(STAGES) + "---:|---:|")
    med = {}
    for name, _ in SCENES:
        r = rows[name]
        wall = statistics.median(x[0] for x in r)
        rss = statistics.median(x[1] for x in r)
        st = [statistics.median(x[2]["times"].get(s, 0.0) for x in r) for s in STAGES]
        counts = r[-1][2]["counts"]
        med[name] = (wall, rss, st)
        print(f"| {name} | {wall:.2f} | {rss:.0f} | " + " | ".join(f"{t:.2f}" for t in st) +
              f" | {counts.get('instances', 0)} | {counts.get('instanced_primitives', 0)} |")
    w0, m0, s0 = med["one tree"]
    w1, m1, s1 = med["forest"]
    print(f"\nforest / one tree: wall {w1 / w0:.2f}×, memory {m1 / m0:.2f}×, " +
          ", ".join(f"{s} {a_ / b_:.2f}×" for s, a_, b_ in zip(STAGES, s1, s0) if b_ > 0))
    w2, m2, s2 = med["one placement each"]
    print(f"forest / one placement each: wall {w1 / w2:.2f}×, memory {m1 / m2:.2f}×")


if __name__ == "__main__":
    main()
