#!/usr/bin/env bash
# proc fractal with solid guessing against XaoS 4.2 (Debian `xaos`, which
# guesses by default), headless (Qt's offscreen platform), the same view:
# the full Mandelbrot set, centre −0.5, height 2.5 (radius 1.25), 1000
# iterations, 1920×1080 PNG. Whole processes, timed with hyperfine.
#
#   bench/compare_xaos.sh [build/release/cli/proc]
set -euo pipefail
proc=$(realpath "${1:-build/release/cli/proc}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/m.xaf" <<'XAF'
(initstate)
(formula 'mandel)
(maxiter 1000)
(view -0.5 0 4.4444444444 2.5)
(usleep 1000000)
XAF
cd "$work"
export QT_QPA_PLATFORM=offscreen
hyperfine --warmup 1 --runs ${RUNS:-5} --export-json "$work/result.json" \
  "xaos -render m.xaf -basename x -size 1920x1080 -renderframerate 1" \
  "$proc fractal mandelbrot --center -0.5,0 --radius 1.25 --iterations 1000 --size 1920x1080 --guess -o p.png -q" \
  "$proc fractal mandelbrot --center -0.5,0 --radius 1.25 --iterations 1000 --size 1920x1080 -o p.png -q" >&2
python3 - "$work/result.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))["results"]
x, g, s = (q["median"] for q in r)
print(f"xaos median {x:.3f} s; proc --guess {g:.3f} s ({x / g:.2f}x); proc (SIMD, no guessing) {s:.3f} s ({x / s:.2f}x)")
PY
