"""Outputs of one run are committed together: a run that fails or is killed
after its first output leaves every previous output as it was (no new height
map beside an old mesh, no RAW without its sidecar), and a run killed with
SIGKILL leaves no temporary file that the next run to the folder keeps."""

import signal

from hostile import Case

OLD = b"previous output\n"
STALL = {"PROC_TEST_STALL_WRITE": "30"}  # hold the finished set before the renames
STALL_COMMIT = {"PROC_TEST_STALL_COMMIT": "30"}  # hold it before the temporaries are linked
NEXT = ["terrain", "--size", "17", "-q", "--height", "next.png"]

CASES = [
    # The height map fits on the 1 MiB tmpfs, the mesh does not.
    Case("height_then_full_disk", ["terrain", "--size", "257", "-q", "--height", "h.png", "--mesh", "t.ply"],
         exit=1, message=r"t\.ply: cannot write", tmpfs="1M", previous={"h.png": OLD, "t.ply": OLD}),
    Case("raw_sidecar_then_full_disk", ["terrain", "--size", "1025", "-q", "--height", "h.r16"],
         exit=1, message=r"h\.r16: cannot write", tmpfs="1M", previous={"h.r16": OLD, "h.r16.json": OLD}),
    Case("image_then_full_aov", ["render", "s.toml", "-q", "--size", "1024x1024", "-o", "r.png", "--aov", "normal"],
         exit=1, message=r"r\.normal\.exr: cannot write", tmpfs="1M",
         files={"s.toml": "[object.ball]\ntype = \"sphere\"\n"}, previous={"r.png": OLD, "r.normal.exr": OLD}),
    # SIGTERM while the finished set waits for its renames: the handler
    # removes the temporaries, the previous outputs stay.
    Case("sigterm_before_renames", ["terrain", "--size", "65", "-q", "--height", "h.png", "--normal", "n.exr"],
         kill=signal.SIGTERM, kill_after=1.5, env=STALL, previous={"h.png": OLD, "n.exr": OLD}),
    # SIGKILL there leaves linked temporaries: the next run to the folder
    # removes them (they are no longer locked).
    Case("sigkill_before_renames", ["terrain", "--size", "65", "-q", "--height", "h.png", "--normal", "n.exr"],
         kill=signal.SIGKILL, kill_after=1.5, env=STALL, previous={"h.png": OLD, "n.exr": OLD},
         then=[NEXT], expect_files=["next.png"]),
    # SIGKILL while writing: a PNG's temporary is unnamed (O_TMPFILE), so
    # nothing is left even without a next run ...
    Case("sigkill_unnamed_temporary", ["terrain", "--size", "65", "-q", "--height", "h.png"],
         kill=signal.SIGKILL, kill_after=1.5, env=STALL_COMMIT, previous={"h.png": OLD}),
    # ... an EXR's is named (OpenImageIO writes by name): the next run removes it.
    Case("sigkill_named_temporary", ["terrain", "--size", "65", "-q", "--height", "h.exr"],
         kill=signal.SIGKILL, kill_after=1.5, env=STALL_COMMIT, previous={"h.exr": OLD},
         then=[NEXT], expect_files=["next.png"]),
]
