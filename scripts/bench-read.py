#!/usr/bin/env python3
"""Reading speed: `spacewise info` against pyarrow and laspy, and reconstruct against info.

Makes the files (generated buildings, `spacewise synth`) in a folder outside the repository,
then times, paired and alternating which runs first in each round, median of N rounds:

- text: `spacewise info FILE` against `pyarrow.csv.read_csv` of the same headerless
  `x y z class` file (3.4 M and 30 M lines), Python's start and pyarrow's import included;
- LAZ: `spacewise info FILE` against `laspy.read` with the lazrs parallel backend (3.4 M points);
- `spacewise reconstruct --cloud FILE` against `spacewise info FILE` on three storeys of about
  1 M, 3.4 M and 10 M points, text (`x y z class space`) and LAZ.

Prints the tables as Markdown (BENCHMARKS.md's "Reading speed").

Usage: scripts/bench-read.py [--dir /tmp/spacewise-bench-read] [--rounds 5] [--bin target/release/spacewise]
pyarrow, laspy and lazrs are installed into DIR/venv when the Python given (--python, default
python3) lacks them.
"""

import argparse
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from datetime import datetime, timezone

# (name, seed, points, formats): the storeys.
FILES = [
    ("s1m", 41, 1_000_000, "txt,laz"),
    ("s3m", 30, 3_400_000, "txt,laz"),
    ("s10m", 40, 10_000_000, "txt,laz"),
    ("s30m", 50, 30_000_000, "txt"),
]

ARROW = (
    "import sys, pyarrow.csv as c; "
    "t = c.read_csv(sys.argv[1], parse_options=c.ParseOptions(delimiter=' '), "
    "read_options=c.ReadOptions(column_names=['x', 'y', 'z', 'class'])); "
    "print(t.num_rows)"
)
LASPY = (
    "import sys, laspy; "
    "las = laspy.read(sys.argv[1], laz_backend=laspy.LazBackend.LazrsParallel); "
    "print(len(las.points))"
)


def run(cmd):
    """Wall time of one run of `cmd` (its output discarded); fails loudly."""
    t = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t


def paired(a, b, rounds):
    """Medians of `a` and `b`, run in pairs, the first alternating."""
    ta, tb = [], []
    for r in range(rounds):
        if r % 2 == 0:
            ta.append(run(a))
            tb.append(run(b))
        else:
            tb.append(run(b))
            ta.append(run(a))
    return statistics.median(ta), statistics.median(tb)


def python_with(python, d):
    """A Python that imports pyarrow, laspy and lazrs: the one given, or a venv in `d`."""
    probe = [python, "-c", "import pyarrow, laspy, lazrs"]
    if subprocess.run(probe, stderr=subprocess.DEVNULL).returncode == 0:
        return python
    venv = os.path.join(d, "venv")
    py = os.path.join(venv, "bin", "python")
    if not os.path.exists(py):
        subprocess.run([sys.executable, "-m", "venv", venv], check=True)
    subprocess.run([py, "-m", "pip", "install", "--quiet", "pyarrow", "laspy", "lazrs"], check=True)
    return py


def make_files(bin, d):
    for name, seed, points, formats in FILES:
        out = os.path.join(d, name)
        if not os.path.exists(os.path.join(out, "semantic.txt")):
            subprocess.run(
                [bin, "synth", "--seed", str(seed), "--points", str(points), "--formats", formats,
                 "--out", out],
                check=True, stdout=subprocess.DEVNULL,
            )
        bare = os.path.join(out, "xyzc.txt")
        if not os.path.exists(bare):
            # The same `x y z class` lines without their header (pyarrow is given the names).
            with open(os.path.join(out, "semantic.txt")) as src, open(bare, "w") as dst:
                src.readline()
                while True:
                    block = src.read(1 << 24)
                    if not block:
                        break
                    dst.write(block)


def num(n):
    return f"{n:,}".replace(",", " ")


def lines(path):
    with open(path, "rb") as f:
        return sum(block.count(b"\n") for block in iter(lambda: f.read(1 << 24), b""))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dir", default=os.path.join(tempfile.gettempdir(), "spacewise-bench-read"))
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--bin", default="target/release/spacewise")
    ap.add_argument("--python", default="python3")
    a = ap.parse_args()
    os.makedirs(a.dir, exist_ok=True)
    bin = os.path.abspath(a.bin)
    make_files(bin, a.dir)
    py = python_with(a.python, a.dir)
    f = lambda name, file: os.path.join(a.dir, name, file)
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    load = os.getloadavg()
    print(f"Date: {datetime.now(timezone.utc):%Y-%m-%d %H:%M} UTC. Machine: {platform.machine()}, "
          f"{os.cpu_count()} cores ({cpu}), load average {load[0]:.1f} at the start. "
          f"Command: `scripts/bench-read.py --rounds {a.rounds}` (paired runs, the first of each "
          f"pair alternating, medians of {a.rounds}).\n")
    print("| file | lines | `spacewise info` | pyarrow `read_csv` (Python start included) | ratio (target ≤ 1.0) |")
    print("|---|---:|---:|---:|---:|")
    for name, label in [("s3m", "text `x y z class`, 3.4 M"), ("s30m", "text `x y z class`, 30 M")]:
        p = f(name, "xyzc.txt")
        ti, ta = paired([bin, "info", p], [py, "-c", ARROW, p], a.rounds)
        print(f"| {label} | {num(lines(p))} | {ti:.2f} s | {ta:.2f} s | **{ti / ta:.2f}** |")
    print()
    print("| file | points | `spacewise info` | laspy + lazrs (parallel; Python start included) | ratio (target < 1.0) |")
    print("|---|---:|---:|---:|---:|")
    p = f("s3m", "cloud.laz")
    ti, tl = paired([bin, "info", p], [py, "-c", LASPY, p], a.rounds)
    n = lines(f("s3m", "xyzc.txt"))
    print(f"| LAZ, 3.4 M | {num(n)} | {ti:.2f} s | {tl:.2f} s | **{ti / tl:.2f}** |")
    print()
    print("| storey | points | format | `info` | `reconstruct` | ratio (target ≤ 1.25) |")
    print("|---|---:|---|---:|---:|---:|")
    with tempfile.TemporaryDirectory() as out:
        for name in ["s1m", "s3m", "s10m"]:
            n = lines(f(name, "xyzc.txt"))
            for fmt, file in [("text", "cloud.txt"), ("LAZ", "cloud.laz")]:
                p = f(name, file)
                ti, tr = paired([bin, "info", p], [bin, "reconstruct", "--cloud", p, "--out", out], a.rounds)
                print(f"| {name} | {num(n)} | {fmt} | {ti:.2f} s | {tr:.2f} s | **{tr / ti:.2f}** |")


if __name__ == "__main__":
    main()
