#!/usr/bin/env python3
"""Builds proc.1 at build time (issue 17): help2man for the synopsis and the
top-level options, and a section per verb from that verb's own --help, so
the page says what the binary accepts.

Usage: man_page.py --proc PATH --help2man PATH --out proc.1
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile


def run(args):
    return subprocess.run(args, capture_output=True, text=True, check=True).stdout


def roff_literal(text):
    """Help text as a preformatted roff block: backslashes escaped, lines
    starting with . or ' guarded."""
    out = []
    for line in text.rstrip("\n").split("\n"):
        line = line.replace("\\", "\\e")
        if line.startswith((".", "'")):
            line = "\\&" + line
        out.append(line)
    return ".nf\n" + "\n".join(out) + "\n.fi\n"


def subcommands(help_text):
    """The names listed under "Subcommands:" in CLI11's help."""
    names, inside = [], False
    for line in help_text.split("\n"):
        if line.startswith("Subcommands:"):
            inside = True
            continue
        if inside:
            m = re.match(r"^  ([a-z][a-z0-9-]*)\s", line)
            if m:
                names.append(m.group(1))
            elif line and not line.startswith(" "):
                inside = False
    return names


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--proc", required=True)
    ap.add_argument("--help2man", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    top = run([a.proc, "--help"])
    sections = []
    for verb in subcommands(top):
        text = run([a.proc, verb, "--help"])
        sections.append((f"proc {verb}", text))
        for sub in subcommands(text):
            sections.append((f"proc {verb} {sub}", run([a.proc, verb, sub, "--help"])))
    include = ["[VERBS]\n"]
    for name, text in sections:
        include.append(f'.SS "{name}"\n' + roff_literal(text))
    include.append("""[EXIT STATUS]
0 success; 1 a runtime failure (I/O, a limit reached while running); 2 bad
usage or input; 128+N after signal N. An error is one line on stderr,
\\fBproc VERB: error: \\&...\\fR, or \\fBfile:line:col: error: \\&...\\fR for a place in a
file. Outputs are written atomically: a failed run leaves the previous files.
[FILES]
Grammars (\\fI*.lsys\\fR), scenes (\\fI*.toml\\fR), IFS files (\\fI*.ifs\\fR) and
the metadata of images and meshes are described in docs/FORMATS.md; the
\\fB\\-\\-json\\fR report in docs/JSON.md.
[SEE ALSO]
\\fBproc completion bash|zsh|fish\\fR prints a shell completion script.
""")
    with tempfile.NamedTemporaryFile("w", suffix=".h2m", delete=False) as f:
        f.write("\n".join(include))
        include_path = f.name
    try:
        tmp = a.out + ".tmp"
        # A fixed date keeps the page byte-identical from build to build.
        env = dict(os.environ, SOURCE_DATE_EPOCH=os.environ.get("SOURCE_DATE_EPOCH", "1765929600"))
        subprocess.run([a.help2man, "--no-info", "--no-discard-stderr", "--include", include_path,
                        "--name", "procedural content generator: terrain, noise, fractals, L-system plants",
                        "--output", tmp, a.proc], check=True, env=env)
        os.replace(tmp, a.out)
    finally:
        os.unlink(include_path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
