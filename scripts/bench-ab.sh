#!/usr/bin/env bash
# Compares two builds on one file: `spacewise info` and `spacewise reconstruct --cloud FILE`
# of each, interleaved (before, after, before, ...), N rounds; prints per build the wall and
# CPU (user + system) medians, reconstruct/info for both, and the peak memory.
# Usage: scripts/bench-ab.sh BEFORE_BINARY AFTER_BINARY FILE [N]
set -euo pipefail
before=$1; after=$2; file=$3; n=${4:-5}
out=$(mktemp -d)
declare -A t
one() { { /usr/bin/time -f "%e %U %S %M" "$@" >/dev/null; } 2>&1 | tail -1; }
for _ in $(seq "$n"); do
    for b in before after; do
        bin=${!b}
        read -r e u s _ <<<"$(one "$bin" info "$file")"
        t[iw-$b]+="$e "; t[ic-$b]+="$(awk "BEGIN {print $u + $s}") "
        read -r e u s m <<<"$(one "$bin" reconstruct --cloud "$file" --out "$out")"
        t[rw-$b]+="$e "; t[rc-$b]+="$(awk "BEGIN {print $u + $s}") "; t[m-$b]+="$m "
    done
done
median() { printf '%s\n' $1 | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
for b in before after; do
    iw=$(median "${t[iw-$b]}"); rw=$(median "${t[rw-$b]}")
    ic=$(median "${t[ic-$b]}"); rc=$(median "${t[rc-$b]}")
    m=$(printf '%s\n' ${t[m-$b]} | sort -g | tail -1)
    echo "$b ($file, $n rounds): wall info $iw s, reconstruct $rw s, ratio $(awk "BEGIN {printf \"%.2f\", $rw / $iw}");" \
        "cpu info $ic s, reconstruct $rc s, ratio $(awk "BEGIN {printf \"%.2f\", $rc / $ic}"); peak $((m / 1024)) MB"
done
rm -rf "$out"
