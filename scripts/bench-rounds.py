#!/usr/bin/env python3
"""Compares builds on one file, round by round: per round and build `spacewise info FILE` then
`spacewise reconstruct --cloud FILE` (the builds' order alternating from round to round), and
prints per build the medians of both walls, the ratio of the medians, the median of each
round's own ratio (robust to the host's speed drifting during the run), and the median of
reconstruct's wall after its own read (its wall less the read time it prints).

Usage: scripts/bench-rounds.py ROUNDS FILE BUILD...
"""
import re
import shutil
import statistics as st
import subprocess
import sys
import tempfile
import time

n, f, builds = int(sys.argv[1]), sys.argv[2], sys.argv[3:]
out = tempfile.mkdtemp(prefix="spacewise-bench-rounds-")
runs = {b: {"info": [], "rec": [], "ratio": [], "after": []} for b in builds}


def wall(cmd):
    t = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, check=True)
    return time.perf_counter() - t, p.stdout


for k in range(n):
    for b in builds if k % 2 == 0 else builds[::-1]:
        wi, _ = wall([b, "info", f])
        wr, text = wall([b, "reconstruct", "--cloud", f, "--out", out])
        read = float(re.search(r"\(reading ([0-9.]+) s\)", text)[1])
        r = runs[b]
        r["info"].append(wi)
        r["rec"].append(wr)
        r["ratio"].append(wr / wi)
        r["after"].append(wr - read)
shutil.rmtree(out, ignore_errors=True)
for b in builds:
    r = {k: st.median(v) for k, v in runs[b].items()}
    print(
        f"{b}: info {r['info']:.3f} s, reconstruct {r['rec']:.3f} s, "
        f"ratio of medians {r['rec'] / r['info']:.3f}, median ratio {r['ratio']:.3f}, "
        f"after the read {1e3 * r['after']:.0f} ms"
    )
