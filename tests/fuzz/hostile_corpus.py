#!/usr/bin/env python3
"""The hostile-input corpus (tests/hostile) as fuzz-target inputs, and the
mesh target's seed corpus.

Every input file of every hostile case goes to the fuzz target that parses
its kind: grammars (.lsys) to fuzz_lsystem, scenes (.toml) to fuzz_scene, IFS
and flame files (.ifs) to fuzz_ifs, meshes and height maps to fuzz_mesh (with
the format byte mesh_fuzz.cpp reads first; a RAW's sidecar, when the case has
one, in front of the samples). Files of other kinds are left out. The
hostile corpus is generated (some inputs are tens of megabytes), so nothing
large is stored in the repository.

  hostile_corpus.py --run build/fuzz/tests/fuzz     # each target on its inputs, -timeout=2
  hostile_corpus.py --export DIR                    # DIR/<target>/<class>.<case>.<file>
  hostile_corpus.py --seed-mesh build/release/cli/proc   # rewrite corpus/mesh's generated seeds

--run feeds each target its files (libFuzzer runs each file once, whole,
whatever -max_len says) with a 2 s per-input timeout and a 2 GiB RSS limit;
a crash, leak, timeout or RSS overrun fails the run (exit 1) and names the
file it happened on. Inputs over 256 KiB are skipped (see MAX_RUN_BYTES).
"""

from __future__ import annotations

import argparse
import hashlib
import os
import shutil
import struct
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
HOSTILE = HERE.parent / "hostile" / "hostile.py"

# mesh_fuzz.cpp's kFormatNames: the first byte of a fuzz_mesh input.
MESH_FORMATS = ["obj", "ply", "stl", "off", "glb", "png", "r16", "exr", "tif"]
MESH_EXTENSIONS = {**{f: f for f in MESH_FORMATS}, "raw": "r16", "tiff": "tif"}
TARGETS = {"lsys": "lsystem", "toml": "scene", "ifs": "ifs"}
TIMEOUT_S = 2
RSS_LIMIT_MB = 2048
# Larger inputs (10^5 scene objects, a 2 MB expression, a 50 MB line) are far
# beyond the targets' -max_len and take 5-40 s under ASan + UBSan (0.5-3 s in
# a release build): --run leaves them to hostile.parse on the release build.
MAX_RUN_BYTES = 256 << 10


def mesh_input(ext: str, data: bytes, sidecar: bytes | None = None) -> bytes:
    """A fuzz_mesh input: the format byte, then the file (RAW: a 16-bit
    little-endian sidecar length, the sidecar, the samples)."""
    fmt = MESH_EXTENSIONS[ext]
    head = bytes([MESH_FORMATS.index(fmt)])
    if fmt == "r16":
        sidecar = sidecar or b""
        if len(sidecar) > 0xFFFF:
            raise ValueError("a RAW sidecar over 64 KiB cannot be encoded")
        head += struct.pack("<H", len(sidecar)) + sidecar
    return head + data


def target_inputs(folder: Path) -> list[tuple[str, str, bytes]]:
    """(target, name, input) for each file of an exported hostile case."""
    out = []
    for p in sorted(folder.rglob("*")):
        if not p.is_file() or p.is_symlink():
            continue
        ext = p.suffix.lower().lstrip(".")
        if ext in TARGETS:
            out.append((TARGETS[ext], p.name, p.read_bytes()))
        elif ext in MESH_EXTENSIONS:
            side = p.with_name(p.name + ".json")
            sidecar = side.read_bytes() if MESH_EXTENSIONS[ext] == "r16" and side.is_file() else None
            out.append(("mesh", p.name, mesh_input(ext, p.read_bytes(), sidecar)))
    return out


def export(dest: Path) -> dict[str, list[Path]]:
    """Writes the hostile corpus as DIR/<target>/<class>.<case>.<file>, each
    distinct input once; returns the files per target."""
    with tempfile.TemporaryDirectory(prefix="hostile-export-") as raw:
        subprocess.run([sys.executable, str(HOSTILE), "--export", raw], check=True)
        seen: set[str] = set()
        files: dict[str, list[Path]] = {}
        for case in sorted(Path(raw).glob("*/*")):
            for target, name, data in target_inputs(case):
                digest = hashlib.sha1(target.encode() + data).hexdigest()
                if digest in seen:
                    continue
                seen.add(digest)
                path = dest / target / f"{case.parent.name}.{case.name}.{name}"
                path.parent.mkdir(parents=True, exist_ok=True)
                path.write_bytes(data)
                files.setdefault(target, []).append(path)
        return files


def run(fuzzers: Path) -> int:
    with tempfile.TemporaryDirectory(prefix="hostile-fuzz-") as work:
        files = export(Path(work))
        failed = ran = skipped = 0
        for target, paths in sorted(files.items()):
            binary = fuzzers / f"fuzz_{target}"
            if not binary.exists():
                print(f"hostile-fuzz: {binary} is missing (build the fuzz preset)")
                return 1
            big = [p for p in paths if p.stat().st_size > MAX_RUN_BYTES]
            for p in big:
                print(f"hostile-fuzz: skipped {p.name} ({p.stat().st_size} bytes > {MAX_RUN_BYTES}; "
                      "tests/hostile runs it on the release build)")
            paths = [p for p in paths if p not in big]
            ran += len(paths)
            skipped += len(big)
            # One process per target (each file run once, in order): it stops
            # at the first finding, whose file is the last one it was running.
            r = subprocess.run([str(binary), f"-timeout={TIMEOUT_S}", f"-rss_limit_mb={RSS_LIMIT_MB}"]
                               + [str(p) for p in paths],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, cwd=work)
            log = r.stdout.decode(errors="replace")
            if r.returncode != 0:
                failed += 1
                running = [l for l in log.splitlines() if l.startswith("Running: ")]
                culprit = Path(running[-1][len("Running: "):]).name if running else "?"
                print(f"FAIL  fuzz_{target} on {culprit}: exit {r.returncode}\n      "
                      + "\n      ".join(log.strip().splitlines()[-30:]))
            print(f"hostile-fuzz: fuzz_{target}: {len(paths)} inputs")
        print(f"hostile-fuzz: {ran} inputs run, {skipped} skipped, {len(files)} targets, {failed} failed")
        return 1 if failed else 0


def seed_mesh(proc: str) -> int:
    """Rewrites corpus/mesh's generated seeds: small valid files of every
    format written by proc, and the hostile corpus's meshes and images of up
    to 64 KiB. Hand-made seeds (the GLBs with accessor lies) stay."""
    corpus = HERE / "corpus" / "mesh"
    for old in corpus.glob("gen-*"):
        old.unlink()
    with tempfile.TemporaryDirectory(prefix="mesh-seeds-") as work:
        w = Path(work)
        runs = [["terrain", "--size", "5", "-o", "h16.png", "--mesh", "m.obj", "--normal", "n.png"],
                ["terrain", "--size", "5", "-o", "h8.png", "--bits", "8", "--mesh", "m.ply"],
                ["terrain", "--size", "5", "-o", "h.r16", "--mesh", "m.stl"],
                ["terrain", "--size", "5", "-o", "h.exr", "--mesh", "m.off"],
                ["terrain", "--size", "5", "-o", "h16.tif", "--mesh", "m.glb"],
                ["terrain", "--size", "4x3", "-o", "h32.tif", "--bits", "32"]]
        for args in runs:
            subprocess.run([proc] + args + ["--quiet"], cwd=w, check=True)
        written = 0
        for p in sorted(w.iterdir()):
            ext = p.suffix.lstrip(".")
            if ext not in MESH_EXTENSIONS:
                continue
            side = p.with_name(p.name + ".json")
            data = mesh_input(ext, p.read_bytes(), side.read_bytes() if side.is_file() else None)
            (corpus / f"gen-valid-{p.name}").write_bytes(data)
            written += 1
        hostile = Path(work) / "hostile"
        files = export(hostile)
        for path in files.get("mesh", []):
            if path.stat().st_size <= 64 << 10:
                shutil.copyfile(path, corpus / f"gen-hostile-{path.name}")
                written += 1
    print(f"wrote {written} seeds to {corpus}")
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--run", metavar="FUZZERS", help="folder of the fuzz_* binaries")
    group.add_argument("--export", metavar="DIR", help="write the inputs per target to DIR/<target>/")
    group.add_argument("--seed-mesh", metavar="PROC", help="rewrite corpus/mesh/gen-* with this proc")
    args = parser.parse_args()
    if args.run:
        return run(Path(args.run).resolve())
    if args.export:
        files = export(Path(args.export))
        for target, paths in sorted(files.items()):
            print(f"{target}: {len(paths)} inputs")
        return 0
    return seed_mesh(os.path.abspath(args.seed_mesh))


if __name__ == "__main__":
    sys.exit(main())
