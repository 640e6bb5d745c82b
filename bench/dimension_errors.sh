#!/bin/sh
# Error against time of the dimension estimates (issue 14): for each command,
# the estimate and its 95 % interval from one --json run, and the whole
# command's time as hyperfine's median of RUNS runs.
#   bench/dimension_errors.sh [PROC] [RUNS]
set -eu
PROC=${1:-build/release/cli/proc}
RUNS=${2:-5}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
row() {  # label, exact value, json key of the estimate, json key of the fit, command…
  label=$1 exact=$2 key=$3 fit=$4
  shift 4
  "$PROC" "$@" --json -q >"$TMP/out.json"
  hyperfine -N -r "$RUNS" --export-json "$TMP/h.json" "$PROC $* -q" >/dev/null 2>&1
  python3 - "$TMP/out.json" "$TMP/h.json" "$label" "$exact" "$key" "$fit" "$*" <<'PY'
import json, sys, statistics
out, h, label, exact, key, fit, cmd = sys.argv[1:]
r = json.load(open(out))["results"]
d, ci = r[key], r[fit]["confidence_95"]
times = json.load(open(h))["results"][0]["times"]
lo = r[fit].get("box_min", r[fit].get("r_min")); hi = r[fit].get("box_max", r[fit].get("r_max"))
print(f"| `proc {cmd}` | {d:.4f} ± {ci:.4f} | {d - float(exact):+.4f} | {'yes' if abs(d - float(exact)) <= ci else 'no'} | {lo:.3g} … {hi:.3g} | {statistics.median(times):.3f} s |")
PY
}
K=1.2618595071429148 C=1.8927892607143721 S=1.5849625007211563
echo "| command | estimate ± 95 % | error | within | fit range | time (median of $RUNS) |"
echo "|---|---:|---:|:---:|---:|---:|"
for l in 5 6 7 8 9; do row "koch $l" $K box_counting_dimension dimension_fit fractal koch --level $l --svg "$TMP/k.svg"; done
for l in 4 5 6; do row "carpet $l" $C box_counting_dimension dimension_fit fractal carpet --level $l --svg "$TMP/c.svg"; done
for l in 8 10; do row "sierpinski $l" $S box_counting_dimension dimension_fit fractal sierpinski --level $l --svg "$TMP/s.svg"; done
for n in 2000 5000 10000 20000; do
  side=$(python3 -c "print(int(2.5 * $n ** (1 / 1.71)) + 64)")
  row "dla $n" 1.71 mass_radius_dimension mass_radius_fit fractal dla --points $n --size "${side}x$side" -o "$TMP/d.png"
done
