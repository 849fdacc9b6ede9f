#!/usr/bin/env python3
"""Benchmarks of the Python package (BENCHMARKS.md, "Python package").

overhead: `spacewise reconstruct --cloud FILE` against the same work from Python (read, then
reconstruct from the numpy arrays, or from the Cloud itself; model.json, plan.svg, model.ifc,
model.glb), each a fresh process, interleaved for ROUNDS rounds (every order in turn); prints
per-round times and the medians, and checks that the model.json files are equal byte for byte
every round. The time compared is read + reconstruct: for the binary the "in X s" of its
summary line (from before reading to the model, no file written yet), for Python
`spacewise.read` + `spacewise.reconstruct` (with the arrays' getters between them), each
process's own clock; the binary's read + its stages' sum is printed beside it, and for the
arrays also the call alone (the getters, which read the arrays out of the Cloud, left out).

    python scripts/bench-python.py overhead BIN CLOUD [ROUNDS]

dask: a batch of storeys through examples/dask_batch.py's run_batch on a LocalCluster
against a sequential loop over the same reconstruct_file, interleaved for ROUNDS rounds.

    python scripts/bench-python.py dask OUT SCAN [SCAN ...]
"""

import itertools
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
import numpy  # whoever has arrays has numpy loaded: not the call's cost
import spacewise
# numpy's import starts OpenBLAS's threads, which spin for a while and take the cores from the
# read's threads (measured: a 3 M-point read 0.257-0.267 s right after the import, 0.216-0.229
# s a second later): whoever has numpy loaded imported it long before.
time.sleep(1.0)
t1 = time.perf_counter()
c = spacewise.read(sys.argv[1])
t2 = time.perf_counter()
if sys.argv[3] == "arrays":
    xyz, classes, spaces, labels = c.xyz, c.classes, c.spaces, c.labels
    tg = time.perf_counter()
    m = spacewise.reconstruct(xyz, classes, spaces, labels=labels)
else:
    tg = t2
    m = spacewise.reconstruct(c)
t3 = time.perf_counter()
out = sys.argv[2]
open(out + "/model.json", "w").write(m.to_json())
open(out + "/plan.svg", "w").write(m.plan_svg(c))
m.write_ifc(out + "/model.ifc")
m.write_glb(out + "/model.glb")
t4 = time.perf_counter()
print(f"import {t1 - t0:.3f} read {t2 - t1:.3f} reconstruct {t3 - t2:.3f} write {t4 - t3:.3f} getters {tg - t2:.3f}")
"""


def timed(cmd):
    t = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True)
    dt = time.perf_counter() - t
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed: {r.stderr}")
    return dt, r.stdout


def overhead(binary, cloud, rounds):
    inner = {"cli": [], "arrays": [], "cloud": []}
    wall = {"cli": [], "arrays": [], "cloud": []}
    kinds = list(inner)
    # The arrays' read + reconstruct without the getters (reading the arrays out of the
    # Cloud, which a caller with arrays of their own does not do): the call alone.
    call = []
    with tempfile.TemporaryDirectory(prefix="python-bench-") as tmp:
        # Every order of the three in turn: each follows each of the others equally often (a
        # rotation alone had the arrays always follow the binary, whose exit and files slowed
        # whichever process came next).
        orders = list(itertools.permutations(kinds))
        for k in range(rounds):
            for which in orders[k % len(orders)]:
                out = os.path.join(tmp, which)
                os.makedirs(out, exist_ok=True)
                if which == "cli":
                    dt, text = timed([binary, "reconstruct", "--cloud", cloud, "--out", out])
                    # read + reconstruct, the binary's own clock: "in X s (reading Y s)"
                    total, read = map(float, re.search(r" in ([0-9.]+) s \(reading ([0-9.]+) s\)", text).groups())
                    stages = sum(float(x) for x in re.findall(r"^\s+\S+\s+([0-9.]+) ms", text, re.M)) / 1e3
                    t = total
                    text = f"read {read:.2f} read+stages {read + stages:.3f}"

                else:
                    dt, text = timed([sys.executable, "-c", PY, cloud, out, which])
                    f = dict(zip(text.split()[0::2], map(float, text.split()[1::2])))
                    t = f["read"] + f["reconstruct"]
                    if which == "arrays":
                        call.append(t - f["getters"])
                wall[which].append(dt)
                inner[which].append(t)
                print(f"round {k} {which:<6} wall {dt:.2f} s, read+reconstruct {t:.2f} s {text.strip()}", flush=True)
            models = {w: open(os.path.join(tmp, w, "model.json"), "rb").read() for w in kinds}
            assert models["cli"] == models["arrays"] == models["cloud"], "model.json differs"
    med = statistics.median
    print(f"medians over {rounds} interleaved rounds:")
    for w in ("arrays", "cloud"):
        print(f"  python ({w}): read+reconstruct {med(inner[w]):.2f} s against the cli's {med(inner['cli']):.2f} s ({100 * (med(inner[w]) / med(inner['cli']) - 1):+.1f} %); "
              f"whole process {med(wall[w]):.2f} s against {med(wall['cli']):.2f} s ({100 * (med(wall[w]) / med(wall['cli']) - 1):+.1f} %)")
    for w in ("arrays", "cloud"):
        ratios = [p / c for p, c in zip(inner[w], inner["cli"])]
        print(f"  python ({w}): median of the per-round ratios (read+reconstruct) {100 * (med(ratios) - 1):+.1f} %")
    ratios = [a / c for a, c in zip(inner["arrays"], inner["cloud"])]
    print(f"  python (arrays) against python (cloud): median of the per-round ratios {100 * (med(ratios) - 1):+.1f} %")
    ratios = [a / c for a, c in zip(call, inner["cli"])]
    print(f"  python (arrays, the call alone: getters {med([a - c for a, c in zip(inner['arrays'], call)]):.3f} s left out): "
          f"read+reconstruct {med(call):.2f} s ({100 * (med(call) / med(inner['cli']) - 1):+.1f} %), median of the per-round ratios {100 * (med(ratios) - 1):+.1f} %")
    print("  model.json equal byte for byte in every round")


def dask(out, scans, rounds=3, workers=2):
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "crates", "python", "examples"))
    import dask_batch
    from dask.distributed import Client, LocalCluster

    # Two clusters: workers whose pipeline uses every core (rayon's default), and workers of
    # one rayon thread each (RAYON_NUM_THREADS=1: one storey per core).
    clients, startup = {}, {}
    for name, env in (("dask", {}), ("dask-1-thread", {"RAYON_NUM_THREADS": "1"})):
        t = time.perf_counter()
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None, env=env)
        clients[name] = Client(cluster)
        clients[name].run(lambda: __import__("spacewise"))
        startup[name] = time.perf_counter() - t
    times = {"sequential": [], **{k: [] for k in clients}}
    for k in range(rounds):
        t = time.perf_counter()
        for p in scans:
            dask_batch.reconstruct_file(p, out)
        times["sequential"].append(time.perf_counter() - t)
        for name, client in clients.items():
            t = time.perf_counter()
            dask_batch.run_batch(client, scans, out)
            times[name].append(time.perf_counter() - t)
        print(f"round {k}: " + ", ".join(f"{n} {v[-1]:.2f} s" for n, v in times.items()), flush=True)
    for c in clients.values():
        c.cluster.close()
        c.close()
    med = statistics.median
    n = len(scans)
    print(f"cluster start {', '.join(f'{k} {v:.1f} s' for k, v in startup.items())} (not counted); medians over {rounds} rounds of {n} storeys, {workers} workers x 1 thread:")
    seq = med(times["sequential"])
    for name, v in times.items():
        print(f"  {name:<14} {med(v):.2f} s ({60 * n / med(v):.1f} storeys/min, {seq / med(v):.2f}x the sequential loop)")


if __name__ == "__main__":
    if sys.argv[1] == "overhead":
        overhead(sys.argv[2], sys.argv[3], int(sys.argv[4]) if len(sys.argv) > 4 else 5)
    elif sys.argv[1] == "dask":
        dask(sys.argv[2], sys.argv[3:])
    else:
        sys.exit(__doc__)
