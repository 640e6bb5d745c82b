"""Bad values inside inputs: NUL and control bytes in text inputs, IFS
probabilities that overflow, a define chain that overflows, PNG headers that
claim more pixels than the file can hold or the memory limit allows. And the
image environment, which never worked: a valid 8×4 PNG renders."""

import zlib

from hostile import Case
import struct

from _inputs import GRAMMAR, IFS, FLAME, OBJ, MESH_SCENE, png

LSYSTEM = ["lsystem", "g.lsys", "--quiet"]
IFS_ARGS = ["fractal", "ifs", "--file", "f.ifs", "-o", "f.png", "--points", "1000", "--quiet"]
FLAME_ARGS = ["fractal", "flame", "--file", "f.ifs", "-o", "f.png", "--points", "1000", "--quiet"]
PREVIEW = ["preview", "h.png", "-o", "p.png", "--quiet"]
RENDER = ["render", "s.toml", "-o", "r.png", "--quiet"]

# 30000 × 30000 RGB claimed by a PNG of about 70 bytes (the data is 100 zeros).
LIAR = png(30000, 30000, idat=zlib.compress(b"\0" * 100, 9))
SKY = png(8, 4, rows=b"".join(b"\0" + bytes([40 * y, 80, 200]) * 8 for y in range(4)))

CASES = [
    # NUL and control bytes.
    Case("grammar_nul", LSYSTEM, files={"g.lsys": "axiom: F\x00G\nangle: 90\n"},
         message=r"g\.lsys:1:9: error: a NUL byte \(0x00\): not a text file"),
    Case("grammar_nul_in_rule", LSYSTEM, files={"g.lsys": GRAMMAR + "G -> F\x00\n"},
         message=r"g\.lsys:5:7: error: a NUL byte"),
    Case("grammar_control_byte", LSYSTEM, files={"g.lsys": "axiom: F\x01\nangle: 90\n"},
         message=r"g\.lsys:1:9: error: control character 0x01"),
    Case("scene_grammar_nul", RENDER,
         files={"s.toml": MESH_SCENE.replace('"mesh"', '"lsystem"').replace("m.obj", "g.lsys"),
                "g.lsys": "axiom: F\x00\n"}, message=r"g\.lsys:1:9: error: a NUL byte"),
    # "0.5\09" was read as 0.5 (strtod stops at the NUL).
    Case("ifs_nul_cuts_number", IFS_ARGS, files={"f.ifs": "map 0.5\x009 0 0 0.5 0 0 0.5\nmap 0.5 0 0 0.5 0.5 0 0.5\n"},
         message=r"f\.ifs:1:8: error: a NUL byte"),
    Case("flame_nul", FLAME_ARGS, files={"f.ifs": FLAME.replace("var linear 1", "var linear 1\x00")},
         message=r"f\.ifs:2:13: error: a NUL byte"),
    # IFS weights that overflow.
    Case("ifs_probabilities_sum_inf", IFS_ARGS,
         files={"f.ifs": "map 0.5 0 0 0.5 0 0 1e308\nmap 0.5 0 0 0.5 0.5 0 1e308\n"},
         message=r"f\.ifs:2:1: error: the probabilities sum to inf"),
    Case("ifs_probability_inf", IFS_ARGS, files={"f.ifs": "map 0.5 0 0 0.5 0 0 inf\nmap 0.5 0 0 0.5 0.5 0 1\n"},
         message=r"f\.ifs:1:\d+: error: 'inf' is not a finite number"),
    Case("ifs_probability_negative", IFS_ARGS,
         files={"f.ifs": "map 0.5 0 0 0.5 0 0 -0.5\nmap 0.5 0 0 0.5 0.5 0 1\n"},
         message=r"f\.ifs:1:\d+: error: probability -0.5 is negative"),
    Case("ifs_determinants_overflow", IFS_ARGS,
         files={"f.ifs": "map 1e200 0 0 1e200 0 0\nmap 0.5 0 0 0.5 0.5 0\n"},
         message=r"f\.ifs:1:1: error: the determinants of the maps .* overflow"),
    Case("flame_probabilities_sum_inf", FLAME_ARGS,
         files={"f.ifs": "map 0.5 0 0 0.5 0 0 1e308\nvar linear 1\nmap 0.5 0 0 0.5 0.5 0 1e308\nvar linear 1\n"},
         message=r"f\.ifs:3:1: error: the probabilities sum to inf"),
    # define chains that overflow: the operator's position.
    Case("define_overflow", LSYSTEM, files={"g.lsys": "axiom: F\ndefine: a = 1e300\ndefine: b = a*a\n"},
         message=r"g\.lsys:3:14: error: expression gives inf"),
    Case("define_overflow_power", LSYSTEM, files={"g.lsys": "axiom: F\ndefine: a = 10^400\n"},
         message=r"g\.lsys:2:\d+: error: expression gives inf"),
    # PNG headers that lie, everywhere a PNG is read.
    # An EXR header attribute claiming 2 GB in a 40-byte file: OpenEXR would
    # allocate it before noticing (found by fuzz_mesh).
    Case("exr_attribute_claims_2gb", ["preview", "h.exr", "-o", "p.png", "--quiet"],
         files={"h.exr": b"\x76\x2f\x31\x01\x02\0\0\0channels\0chlist\0" + struct.pack("<i", 0x7fffffff) + b"AB"},
         message=r"h\.exr: not a valid OpenEXR file \(an attribute of 2147483647 bytes", memory_cap=256 << 20,
         timeout=5),
    # OpenEXR reads a fixed-size attribute by its type's layout, not by its
    # declared size: a "compression" declaring 245 bytes made the two walks part
    # ways and OpenEXR reached a string claiming 2 GB (found by fuzz_mesh).
    Case("exr_fixed_attribute_size_lie", ["preview", "h.exr", "-o", "p.png", "--quiet"],
         files={"h.exr": b"\x76\x2f\x31\x01\x02\0\0\0compression\0compression\0" + struct.pack("<i", 200)
                + b"\0" + b"capDate\0string\0" + struct.pack("<i", 0x7ffffff0) + b"x" * 200},
         message=r"h\.exr: not a valid OpenEXR file \(attribute 'compression' of type compression declares 200 bytes; "
                 r"the type has 1\)", memory_cap=256 << 20, timeout=5),
    Case("exr_preview_larger_than_file", ["preview", "h.exr", "-o", "p.png", "--quiet"],
         files={"h.exr": b"\x76\x2f\x31\x01\x02\0\0\0preview\0preview\0" + struct.pack("<iII", 40, 60000, 60000)
                + b"\0" * 32 + b"\0"},
         message=r"h\.exr: not a valid OpenEXR file \(a 60000x60000 preview image in an attribute of 40 bytes\)",
         memory_cap=256 << 20, timeout=5),
    # A data window of 60000x60000 float pixels in a 200-byte file.
    Case("exr_data_window_claims_14gb", ["preview", "h.exr", "-o", "p.png", "--quiet"],
         files={"h.exr": b"\x76\x2f\x31\x01\x02\0\0\0channels\0chlist\0" + struct.pack("<i", 19)
                + b"Y\0" + struct.pack("<iBBBBii", 2, 0, 0, 0, 0, 1, 1) + b"\0"
                + b"dataWindow\0box2i\0" + struct.pack("<i4i", 16, 0, 0, 59999, 59999) + b"\0" * 40},
         message=r"h\.exr: not a valid OpenEXR file \(its data window claims 13\.4 GiB of pixels, more than its "
                 r"\d+ bytes can hold", memory_cap=256 << 20, timeout=5),
    Case("png_claims_30000_preview", PREVIEW, files={"h.png": LIAR}, memory_cap=256 << 20,
         message=r"h\.png: the PNG header claims 30000x30000 pixels .* more than its \d+ bytes can hold"),
    Case("png_claims_30000_heightmap", RENDER, memory_cap=256 << 20,
         files={"s.toml": MESH_SCENE.replace('"mesh"', '"heightmap"').replace("m.obj", "h.png"), "h.png": LIAR},
         message=r"h\.png: the PNG header claims 30000x30000"),
    Case("png_claims_30000_texture", RENDER, memory_cap=256 << 20,
         files={"s.toml": '[render]\nsize = [32, 24]\n\n[material.w]\ntexture = "h.png"\n\n'
                          '[object.m]\ntype = "mesh"\nfile = "m.obj"\nmaterial = "w"\n',
                "m.obj": OBJ, "h.png": LIAR},
         message=r"h\.png: the PNG header claims 30000x30000"),
    Case("png_claims_30000_environment", RENDER, memory_cap=256 << 20,
         files={"s.toml": MESH_SCENE + '\n[environment]\ntype = "image"\nfile = "h.png"\n', "m.obj": OBJ,
                "h.png": LIAR},
         message=r"h\.png: the PNG header claims 30000x30000"),
    # A chunk declaring 2 GB in a 57-byte file: libpng would allocate and clear
    # it before reading (2 GB, 7 s; found by fuzz_mesh under a 2 s limit).
    Case("png_chunk_claims_2gb", PREVIEW, files={"h.png": png(4, 4)[:33] + struct.pack(">I", 0x7ffffff0) + b"tEXt" + b"x" * 20},
         message=r"h\.png: PNG: the tEXt chunk at byte 33 claims 2147483632 bytes, more than the 20 left",
         memory_cap=256 << 20, timeout=5),
    Case("png_truncated", PREVIEW, files={"h.png": png(64, 64)[:60]}, message=r"h\.png: PNG: "),
    # An honest, maximally compressed PNG passes the file-size rule and meets the memory limit.
    Case("png_over_memory_limit", PREVIEW + ["--memory-limit", "4M"], files={"h.png": png(1000, 1000)},
         message=r"reading h\.png needs .* more than the memory limit"),
    # The image environment works (it never did).
    Case("environment_image_renders", RENDER, exit=0, expect_files=["r.png"],
         files={"s.toml": MESH_SCENE + '\n[environment]\ntype = "image"\nfile = "sky.png"\n', "m.obj": OBJ,
                "sky.png": SKY}),
]
