#!/usr/bin/env bash
# Two builds of proc on one command, in interleaved pairs (old, new, old,
# new …), so that load on a shared machine falls on both alike; prints the
# medians and their ratio.
#   bench/compare_builds.sh OLD_PROC NEW_PROC PAIRS -- ARGS…
# e.g. (d7fa109's proc built into /tmp/old):
#   bench/compare_builds.sh /tmp/old/proc build/release/cli/proc 15 -- \
#     fractal mandelbrot --size 1920x1080 -o /tmp/m.png --quiet
set -euo pipefail
[ $# -ge 5 ] && [ "$4" = "--" ] || { echo "usage: $0 OLD_PROC NEW_PROC PAIRS -- ARGS…" >&2; exit 2; }
old=$1 new=$2 pairs=$3
shift 4
now() { date +%s.%N; }
told=() tnew=()
for _ in $(seq "$pairs"); do
  s=$(now); "$old" "$@" >/dev/null 2>&1; e=$(now); told+=("$(awk -v a="$s" -v b="$e" 'BEGIN {print b - a}')")
  s=$(now); "$new" "$@" >/dev/null 2>&1; e=$(now); tnew+=("$(awk -v a="$s" -v b="$e" 'BEGIN {print b - a}')")
done
median() { printf '%s\n' "$@" | sort -n | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }
mo=$(median "${told[@]}") mn=$(median "${tnew[@]}")
echo "old median ${mo} s, new median ${mn} s, new/old $(awk -v a="$mo" -v b="$mn" 'BEGIN {printf "%.3f", b / a}') ($pairs pairs)"
