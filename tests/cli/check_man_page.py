#!/usr/bin/env python3
"""The built man page (issue 17) has a section for every verb and sub-verb
`proc --help` lists, and renders without warnings.

Usage: check_man_page.py --proc PATH --page build/.../proc.1
"""
import argparse
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "cli"))
from man_page import subcommands  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--proc", required=True)
    ap.add_argument("--page", required=True)
    a = ap.parse_args()
    if not os.path.isfile(a.page):
        print(f"{a.page}: not built (is help2man installed? scripts/bootstrap installs it)")
        return 1
    page = open(a.page).read()
    problems = []
    if not page.startswith(".\\\" DO NOT MODIFY") or '.TH PROC "1"' not in page:
        problems.append("not a help2man page with .TH PROC 1")
    help_text = subprocess.run([a.proc, "--help"], capture_output=True, text=True).stdout
    verbs = subcommands(help_text)
    if len(verbs) < 8:
        problems.append(f"only {len(verbs)} verbs in proc --help")
    for verb in verbs:
        names = [verb] + [f"{verb} {s}" for s in subcommands(
            subprocess.run([a.proc, verb, "--help"], capture_output=True, text=True).stdout)]
        for n in names:
            if f'.SS "proc {n}"' not in page:
                problems.append(f"no section for proc {n}")
    for section in ("EXIT STATUS", "FILES", "SEE ALSO", "VERBS"):
        if f'.SH "{section}"' not in page and f".SH {section}" not in page:
            problems.append(f"no {section} section")
    if shutil.which("man"):
        r = subprocess.run(["man", "--warnings", "-l", a.page], capture_output=True, text=True,
                           env=dict(os.environ, MANWIDTH="100", MAN_KEEP_FORMATTING="0"))
        if r.returncode != 0 or r.stderr.strip():
            problems.append(f"man -l: exit {r.returncode}: {r.stderr.strip()[:300]}")
        if "proc info" not in r.stdout:
            problems.append("the rendered page lacks 'proc info'")
    for p in problems:
        print("fail ", p)
    print(f"{len(verbs)} verbs checked, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
