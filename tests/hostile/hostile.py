#!/usr/bin/env python3
"""Hostile-input regression corpus (issue 13): generates each case's inputs,
runs `proc` on them and checks the contract every bad input must meet.

Each case must:
  * exit with its expected code (1 runtime failure, 2 bad usage or input; a
    few functional cases expect 0),
  * print exactly one line on stderr for a failure (`proc: error: ...`),
    matching the case's pattern,
  * finish within its timeout (a test timeout, not a performance claim),
  * stay within its memory cap (peak RSS of the child),
  * leave no new file and no temporary file in its folder, and leave every
    file that was there before (inputs and "previous outputs") unchanged.

A case may name follow-up runs (`then`): each runs in the same folder after
the main run, without the case's `env`, and must exit 0; the folder checks
apply after the last one (e.g. a run killed with SIGKILL, then a run that must
remove the temporary file the killed one left).

Cases live in cases/<class>.py, each a list CASES of Case objects; ctest runs
one test per class (`hostile.<class>`). Large inputs are generated here at run
time, so the repository holds no large files.

  hostile.py --proc build/release/cli/proc --class parse      # run one class
  hostile.py --proc ... --class parse --case long_line -v     # one case
  hostile.py --list                                           # classes and cases
  hostile.py --export DIR                                     # write every case's inputs to DIR
"""

from __future__ import annotations

import argparse
import hashlib
import importlib.util
import os
import re
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Union

HERE = Path(__file__).resolve().parent
SKIP = 77  # ctest SKIP_RETURN_CODE

Content = Union[bytes, str, Callable[[], bytes]]


@dataclass
class Case:
    name: str
    args: list[str]  # proc's arguments; "{d}" is replaced by the case folder
    exit: Union[int, tuple[int, ...]] = 2
    message: str = ""  # regex searched in the error line
    files: dict[str, Content] = field(default_factory=dict)  # inputs to create
    previous: dict[str, Content] = field(default_factory=dict)  # earlier outputs that must survive
    # Symlinks and special files: name -> target ("fifo" makes a FIFO).
    links: dict[str, str] = field(default_factory=dict)
    fifos: list[str] = field(default_factory=list)
    expect_files: list[str] = field(default_factory=list)  # outputs a successful case must create
    timeout: float = 20.0
    memory_cap: int = 1 << 30  # bytes of peak RSS allowed
    stdout: str = ""  # "" = captured; a path (e.g. /dev/full) to redirect stdout to
    stdin: Content = b""
    tmpfs: str = ""  # mount a tmpfs of this size on the case folder (root only)
    env: dict[str, str] = field(default_factory=dict)
    # A signal sent `kill_after` seconds after start (e.g. SIGKILL); the
    # expected exit code is then -signal (or 128 + signal from a handler).
    kill: int = 0
    kill_after: float = 0.0
    # Extra check on the folder after the run: fn(folder) -> error text or "".
    check: Callable[[Path], str] | None = None
    lines: int = 1  # stderr lines expected for a failure (warnings may add some)
    rlimit_as: int = 0  # ulimit -v for the child, in bytes (0: none)
    # Follow-up runs in the same folder ("{d}" replaced), each must exit 0.
    then: list[list[str]] = field(default_factory=list)


def load_classes() -> dict[str, list[Case]]:
    classes: dict[str, list[Case]] = {}
    sys.path.insert(0, str(HERE))
    sys.path.insert(0, str(HERE / "cases"))
    for path in sorted((HERE / "cases").glob("*.py")):
        if path.name.startswith("_"):
            continue
        spec = importlib.util.spec_from_file_location(f"hostile_cases_{path.stem}", path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        classes[path.stem] = module.CASES
    return classes


def materialise(content: Content) -> bytes:
    if callable(content):
        content = content()
    if isinstance(content, str):
        content = content.encode()
    return content


def snapshot(folder: Path) -> dict[str, str]:
    """Every entry under folder (hidden ones included) -> hash or kind."""
    result = {}
    for root, dirs, files in os.walk(folder):
        for name in dirs + files:
            p = Path(root) / name
            rel = str(p.relative_to(folder))
            if p.is_symlink():
                result[rel] = "link:" + os.readlink(p)
            elif p.is_fifo():
                result[rel] = "fifo"
            elif p.is_dir():
                result[rel] = "dir"
            else:
                result[rel] = hashlib.sha256(p.read_bytes()).hexdigest()
    return result


def mount_tmpfs(folder: Path, size: str) -> str:
    if os.geteuid() != 0:
        return "not root"
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(folder)],
                       capture_output=True, text=True)
    return "" if r.returncode == 0 else (r.stderr.strip() or "mount failed")


def prepare(case: Case, folder: Path) -> None:
    for name, content in {**case.files, **case.previous}.items():
        p = folder / name
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(materialise(content))
    for name, target in case.links.items():
        os.symlink(target, folder / name)
    for name in case.fifos:
        os.mkfifo(folder / name)


def run_case(proc: str, case: Case, verbose: bool) -> tuple[str, str]:
    """Returns ("pass"|"fail"|"skip", detail)."""
    base = Path(tempfile.mkdtemp(prefix=f"hostile-{case.name}-"))
    folder = base / "case"
    folder.mkdir()
    mounted = False
    try:
        if case.tmpfs:
            why = mount_tmpfs(folder, case.tmpfs)
            if why:
                return "skip", f"cannot mount a tmpfs ({why})"
            mounted = True
        prepare(case, folder)
        before = snapshot(folder)
        args = [a.replace("{d}", str(folder)) for a in case.args]
        env = {**os.environ, **case.env}
        stdout = open(case.stdout, "wb") if case.stdout else subprocess.PIPE
        start = time.monotonic()
        def limits():
            if case.rlimit_as:
                resource.setrlimit(resource.RLIMIT_AS, (case.rlimit_as, case.rlimit_as))

        child = subprocess.Popen([proc] + args, cwd=folder, stdin=subprocess.PIPE, stdout=stdout,
                                 stderr=subprocess.PIPE, env=env, start_new_session=True, preexec_fn=limits)
        stdin = materialise(case.stdin)
        chunks: dict[str, bytes] = {"out": b"", "err": b""}

        def pump(name, stream):
            chunks[name] = stream.read()

        def feed():
            try:
                child.stdin.write(stdin)
                child.stdin.close()
            except OSError:
                pass

        threads = [threading.Thread(target=feed)]
        if not case.stdout:
            threads.append(threading.Thread(target=pump, args=("out", child.stdout)))
        threads.append(threading.Thread(target=pump, args=("err", child.stderr)))
        for t in threads:
            t.start()
        timed_out = False
        killed = False
        status = None
        usage = None
        while True:
            pid, status, usage = os.wait4(child.pid, os.WNOHANG)
            if pid:
                break
            elapsed = time.monotonic() - start
            if case.kill and not killed and elapsed >= case.kill_after:
                os.kill(child.pid, case.kill)
                killed = True
            if elapsed > case.timeout:
                timed_out = True
                os.killpg(child.pid, signal.SIGKILL)
                pid, status, usage = os.wait4(child.pid, 0)
                break
            time.sleep(0.01)
        child.returncode = os.waitstatus_to_exitcode(status)
        for t in threads:
            t.join()
        err = chunks["err"]
        seconds = time.monotonic() - start
        if case.stdout:
            stdout.close()
        peak = usage.ru_maxrss * 1024
        err_text = err.decode(errors="replace")
        lines = [l for l in err_text.splitlines() if l.strip()]
        problems = []
        if timed_out:
            problems.append(f"did not finish in {case.timeout:g} s")
        expected = case.exit if isinstance(case.exit, tuple) else (case.exit,)
        if case.kill:
            expected = (-case.kill, 128 + case.kill)
        if not timed_out and child.returncode not in expected:
            problems.append(f"exit {child.returncode}, expected {' or '.join(map(str, expected))}")
        if child.returncode not in (0,) and not case.kill and not timed_out:
            if len(lines) != case.lines:
                problems.append(f"{len(lines)} stderr lines, expected {case.lines}")
            if case.message and not any(re.search(case.message, l) for l in lines):
                problems.append(f"no stderr line matches /{case.message}/")
        if peak > case.memory_cap:
            problems.append(f"peak RSS {peak / 2**20:.0f} MiB over the cap of {case.memory_cap / 2**20:.0f} MiB")
        for follow in case.then:
            follow_args = [a.replace("{d}", str(folder)) for a in follow]
            try:
                r = subprocess.run([proc] + follow_args, cwd=folder, stdin=subprocess.DEVNULL,
                                   capture_output=True, timeout=case.timeout)
                if r.returncode != 0:
                    problems.append(f"follow-up {' '.join(follow)}: exit {r.returncode}: "
                                    + r.stderr.decode(errors="replace").strip()[-300:])
            except subprocess.TimeoutExpired:
                problems.append(f"follow-up {' '.join(follow)}: did not finish in {case.timeout:g} s")
        after = snapshot(folder)
        for name, digest in before.items():
            if after.get(name) != digest:
                problems.append(f"'{name}' was changed or removed")
        created = sorted(set(after) - set(before))
        wanted = set(case.expect_files)
        stray = [n for n in created if n not in wanted]
        if stray:
            problems.append("left behind: " + ", ".join(stray))
        missing = [n for n in case.expect_files if n not in after]
        if missing:
            problems.append("did not write: " + ", ".join(missing))
        if case.check and not problems:
            extra = case.check(folder)
            if extra:
                problems.append(extra)
        detail = f"exit {child.returncode} in {seconds:.2f} s"
        if lines:
            detail += f": {lines[-1][:160]}"
        if problems:
            detail += "\n      " + "\n      ".join(problems)
            if verbose and err_text:
                detail += "\n      stderr: " + err_text[-2000:].replace("\n", "\n              ")
            return "fail", detail
        return "pass", detail
    finally:
        if mounted:
            subprocess.run(["umount", "-l", str(folder)], capture_output=True)
        shutil.rmtree(base, ignore_errors=True)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--proc", help="the proc executable")
    parser.add_argument("--class", dest="cls", help="run the cases of one class")
    parser.add_argument("--case", help="only the case of this name")
    parser.add_argument("--list", action="store_true")
    parser.add_argument("--export", metavar="DIR", help="write every case's inputs to DIR/<class>/<case>/")
    parser.add_argument("-v", "--verbose", action="store_true")
    args = parser.parse_args()
    classes = load_classes()
    if args.list:
        for cls, cases in classes.items():
            print(f"{cls}: " + " ".join(c.name for c in cases))
        return 0
    if args.export:
        for cls, cases in classes.items():
            for case in cases:
                folder = Path(args.export) / cls / case.name
                folder.mkdir(parents=True, exist_ok=True)
                for name, content in case.files.items():
                    (folder / name).parent.mkdir(parents=True, exist_ok=True)
                    (folder / name).write_bytes(materialise(content))
                (folder / "ARGS").write_text(" ".join(case.args) + "\n")
        return 0
    if not args.proc or not args.cls:
        parser.error("--proc and --class are needed (or --list / --export)")
    if args.cls not in classes:
        parser.error(f"no class '{args.cls}' (have: {', '.join(classes)})")
    cases = [c for c in classes[args.cls] if not args.case or c.name == args.case]
    if not cases:
        parser.error(f"no case '{args.case}' in class '{args.cls}'")
    failed = skipped = 0
    for case in cases:
        status, detail = run_case(os.path.abspath(args.proc), case, args.verbose)
        print(f"{status:4}  {args.cls}/{case.name}: {detail}", flush=True)
        failed += status == "fail"
        skipped += status == "skip"
    print(f"{len(cases) - failed - skipped} passed, {failed} failed, {skipped} skipped")
    if failed:
        return 1
    return SKIP if skipped == len(cases) else 0


if __name__ == "__main__":
    sys.exit(main())
