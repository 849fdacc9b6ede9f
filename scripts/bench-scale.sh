#!/usr/bin/env bash
# Times `spacewise info` (reading only) against `spacewise reconstruct` on the same file,
# interleaved, N runs each, and prints the medians, their ratio and the peak memory.
# Usage: scripts/bench-scale.sh FILE [N]
set -euo pipefail
file=$1
n=${2:-5}
bin=${SPACEWISE:-target/release/spacewise}
out=$(mktemp -d)
info=(); rec=(); mem=0
for _ in $(seq "$n"); do
    t=$( { /usr/bin/time -f "%e %M" "$bin" info "$file" >/dev/null; } 2>&1 | tail -1)
    info+=("${t% *}")
    t=$( { /usr/bin/time -f "%e %M" "$bin" reconstruct --cloud "$file" --out "$out" >/dev/null; } 2>&1 | tail -1)
    rec+=("${t% *}")
    m=${t#* }; [ "$m" -gt "$mem" ] && mem=$m
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
mi=$(median "${info[@]}"); mr=$(median "${rec[@]}")
echo "$file: info median ${mi} s, reconstruct median ${mr} s, ratio $(awk "BEGIN {printf \"%.2f\", $mr/$mi}"), reconstruct peak memory $((mem / 1024)) MB ($n runs each, interleaved)"
rm -rf "$out"
