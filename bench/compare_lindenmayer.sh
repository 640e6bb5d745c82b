#!/usr/bin/env bash
# Side-by-side L-system throughput: ours (bench_lsystem) and the npm package
# `lindenmayer` (installed here with npm into a temporary folder — never
# vendored), in one run, one thread each. Prints a Markdown table.
#   bench/compare_lindenmayer.sh [build/release]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
npm install --silent --no-audit --no-fund --prefix "$tmp" lindenmayer@1.5.4 >/dev/null
"$build/bench/bench_lsystem" --benchmark_repetitions=7 --benchmark_report_aggregates_only=true \
  --benchmark_format=json > "$tmp/ours.json"
node bench/lindenmayer/bench.mjs "$tmp/node_modules/lindenmayer" > "$tmp/theirs.jsonl"
python3 - "$tmp/ours.json" "$tmp/theirs.jsonl" <<'PY'
import json, sys
ours = {b["run_name"].split("/")[0].replace("BM_", "").lower(): b
        for b in json.load(open(sys.argv[1]))["benchmarks"] if b.get("aggregate_name") == "median"}
theirs = {j["case"]: j for j in map(json.loads, open(sys.argv[2]))}
print("| case | modules | ours (modules/s) | lindenmayer (modules/s) | ratio |")
print("|---|---:|---:|---:|---:|")
for case in ["plain", "parametric", "context"]:
    o = ours[case]
    rate = o["modules_per_second"]
    if case in theirs:
        t = theirs[case]
        them = t["modules"] / t["seconds"]
        check = "" if int(t["modules"]) == int(o["modules"]) else f" (they made {t['modules']})"
        print(f"| {case} | {int(o['modules']):,} | {rate:.3g} | {them:.3g}{check} | {rate / them:.1f}x |")
    else:
        print(f"| {case} | {int(o['modules']):,} | {rate:.3g} | - | - |")
PY
