#!/usr/bin/env bash
# The renderer against POV-Ray 3.7 on the same scene: a 1025² diamond-square
# terrain from one 16-bit PNG (POV-Ray: height_field; proc: a heightmap
# object, an Embree GRID), 1920×1080, one parallel light with shadows, no
# anti-aliasing, 2 threads. Whole processes, timed with hyperfine.
#
#   bench/compare_povray.sh [build/release/cli/proc]
set -euo pipefail
proc=${1:-build/release/cli/proc}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$proc" terrain --size 1025 --roughness 0.8 --seed 7 --height "$work/h.png" -q
lo=$(oiiotool --info -v "$work/h.png" | sed -n 's/.*proc:height_min: "\(.*\)"/\1/p')
hi=$(oiiotool --info -v "$work/h.png" | sed -n 's/.*proc:height_max: "\(.*\)"/\1/p')
range=$(python3 -c "print($hi - ($lo))")

cat > "$work/t.toml" <<TOML
[render]
size = [1920, 1080]
spp = 1
ambient = [0.2, 0.2, 0.2]
[camera]
position = [512, 380, 1300]
look_at = [512, -60, 380]
fov = 50
[[light]]
type = "directional"
direction = [0.5, -0.7, -0.3]
[object.terrain]
type = "heightmap"
file = "h.png"
TOML

# POV-Ray is left-handed and maps the image's rows along +z: mirror z so
# both programs see the terrain from the same side. Horizontal angle for a
# 50° vertical field of view at 16:9: 2·atan(tan(25°)·16/9) = 79.31°.
cat > "$work/t.pov" <<POV
#version 3.7;
global_settings { assumed_gamma 1.0 ambient_light rgb 1 }
camera { perspective location <512, 380, -1300 + 1024> look_at <512, -60, -380 + 1024>
         right x*1920/1080 angle 79.31 }
light_source { <0, 0, 0> color rgb 1 parallel point_at <0.5, -0.7, 0.3> translate <-500, 700, -300> }
height_field { png "h.png" smooth
  scale <1024, $range, 1024> translate <0, $lo, 0>
  pigment { color rgb 0.8 } finish { ambient 0.2 diffuse 1 } }
POV

cd "$work"
abs_proc=$(cd "$OLDPWD" && realpath "$proc")
hyperfine --warmup 1 --runs ${RUNS:-5} --export-json "$work/result.json" \
  "povray +It.pov +Op.png +W1920 +H1080 -A +WT2 -D +FN -GA" \
  "$abs_proc render t.toml -o r.png --threads 2 -q" >&2
python3 - "$work/result.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))["results"]
pov, ours = r[0]["median"], r[1]["median"]
print(f"povray median {pov:.3f} s, proc render median {ours:.3f} s: proc is {pov / ours:.2f}x faster")
PY
if [ -n "${KEEP:-}" ]; then cp p.png "$KEEP/povray.png"; cp r.png "$KEEP/proc.png"; fi
