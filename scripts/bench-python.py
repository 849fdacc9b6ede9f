#!/usr/bin/env python3
"""Benchmarks of the Python package (BENCHMARKS.md, "Python package").

overhead: `spacewise reconstruct --cloud FILE` against the same work from Python (read,
the arrays, reconstruct from them, model.json, plan.svg, model.ifc, model.glb), each a fresh
process, interleaved for ROUNDS rounds; prints per-round times and the medians, and checks
that the two model.json files are equal byte for byte every round.

    python scripts/bench-python.py overhead BIN CLOUD [ROUNDS]

dask: a batch of storeys through examples/dask_batch.py's run_batch on a LocalCluster
against a sequential loop over the same reconstruct_file, interleaved for ROUNDS rounds.

    python scripts/bench-python.py dask OUT SCAN [SCAN ...]
"""

import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

PY = r"""
import sys, time
t0 = time.perf_counter()
import spacewise
t1 = time.perf_counter()
c = spacewise.read(sys.argv[1])
t2 = time.perf_counter()
m = spacewise.reconstruct(c.xyz, c.classes, c.spaces, labels=c.labels)
t3 = time.perf_counter()
out = sys.argv[2]
open(out + "/model.json", "w").write(m.to_json())
open(out + "/plan.svg", "w").write(m.plan_svg(c))
m.write_ifc(out + "/model.ifc")
m.write_glb(out + "/model.glb")
t4 = time.perf_counter()
print(f"import {t1 - t0:.3f} read {t2 - t1:.3f} reconstruct {t3 - t2:.3f} write {t4 - t3:.3f}")
"""


def timed(cmd):
    t = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True)
    dt = time.perf_counter() - t
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed: {r.stderr}")
    return dt, r.stdout


def overhead(binary, cloud, rounds):
    cli_wall, cli_inner, py_wall, py_inner = [], [], [], []
    with tempfile.TemporaryDirectory(prefix="python-bench-") as tmp:
        a, b = os.path.join(tmp, "cli"), os.path.join(tmp, "py")
        os.makedirs(b)
        for k in range(rounds):
            order = [0, 1] if k % 2 == 0 else [1, 0]
            for which in order:
                if which == 0:
                    dt, out = timed([binary, "reconstruct", "--cloud", cloud, "--out", a])
                    # read + stages, from the binary's own report
                    read = float(re.search(r"reading ([0-9.]+) s", out).group(1))
                    stages = sum(float(x) for x in re.findall(r"^\s+\S+\s+([0-9.]+) ms", out, re.M)) / 1e3
                    cli_wall.append(dt)
                    cli_inner.append(read + stages)
                    print(f"round {k} cli    wall {dt:.2f} s, read+reconstruct {read + stages:.2f} s", flush=True)
                else:
                    dt, out = timed([sys.executable, "-c", PY, cloud, b])
                    f = dict(zip(out.split()[0::2], map(float, out.split()[1::2])))
                    py_wall.append(dt)
                    py_inner.append(f["read"] + f["reconstruct"])
                    print(f"round {k} python wall {dt:.2f} s, read+reconstruct {f['read'] + f['reconstruct']:.2f} s ({out.strip()})", flush=True)
            same = open(os.path.join(a, "model.json"), "rb").read() == open(os.path.join(b, "model.json"), "rb").read()
            assert same, "model.json differs"
    med = statistics.median
    print(f"medians over {rounds} interleaved rounds:")
    print(f"  read+reconstruct: cli {med(cli_inner):.2f} s, python {med(py_inner):.2f} s, overhead {100 * (med(py_inner) / med(cli_inner) - 1):+.1f} %")
    print(f"  whole process:    cli {med(cli_wall):.2f} s, python {med(py_wall):.2f} s, overhead {100 * (med(py_wall) / med(cli_wall) - 1):+.1f} %")
    print("  model.json equal byte for byte in every round")


def dask(out, scans, rounds=3, workers=2):
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "crates", "python", "examples"))
    import dask_batch
    from dask.distributed import Client, LocalCluster

    seq, par = [], []
    t = time.perf_counter()
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(cluster)
    client.run(lambda: __import__("spacewise"))
    startup = time.perf_counter() - t
    for k in range(rounds):
        t = time.perf_counter()
        for p in scans:
            dask_batch.reconstruct_file(p, out)
        seq.append(time.perf_counter() - t)
        t = time.perf_counter()
        dask_batch.run_batch(client, scans, out)
        par.append(time.perf_counter() - t)
        print(f"round {k}: sequential {seq[-1]:.2f} s, dask ({workers} workers x 1 thread) {par[-1]:.2f} s", flush=True)
    client.close()
    cluster.close()
    med = statistics.median
    n = len(scans)
    print(f"cluster start {startup:.1f} s (not counted); medians over {rounds} rounds of {n} storeys:")
    print(f"  sequential {med(seq):.2f} s ({60 * n / med(seq):.1f} storeys/min), dask {med(par):.2f} s ({60 * n / med(par):.1f} storeys/min), speed-up {med(seq) / med(par):.2f}x")


if __name__ == "__main__":
    if sys.argv[1] == "overhead":
        overhead(sys.argv[2], sys.argv[3], int(sys.argv[4]) if len(sys.argv) > 4 else 5)
    elif sys.argv[1] == "dask":
        dask(sys.argv[2], sys.argv[3:])
    else:
        sys.exit(__doc__)
