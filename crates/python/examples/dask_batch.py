"""Many storeys at once on Dask: each task reads one scan and writes its IFC.

    python examples/dask_batch.py OUT_DIR SCAN [SCAN ...]            # a LocalCluster here
    python examples/dask_batch.py --scheduler tcp://host:8786 OUT_DIR SCAN ...   # a real cluster

The same `reconstruct_file` runs on a laptop's LocalCluster and on a cluster's workers (each
worker needs `pip install spacewise` and the files on a shared path). Only paths and a small
summary travel between scheduler and workers; the points stay in the worker that reads them.
spacewise releases the GIL while it works, and the pipeline uses every core of its worker
(rayon), so one thread per worker process is the usual choice; on a machine of many cores,
several workers with RAYON_NUM_THREADS set to their share of the cores. On one small machine
a plain loop is as fast (BENCHMARKS.md: 2 workers on 2 cores ran 8 storeys at 0.88-0.94x the
loop's rate): the gain is the same code on many machines.
"""

from __future__ import annotations

import argparse
import os
import time
from typing import Sequence

import spacewise


def reconstruct_file(path: str, out_dir: str, preset: str = "default") -> dict:
    """Reads one storey's scan, reconstructs it and writes OUT_DIR/<name>.ifc and .json."""
    t = time.perf_counter()
    cloud = spacewise.read(path)
    model = spacewise.reconstruct(cloud, preset=preset)
    stem = os.path.splitext(os.path.basename(path.rstrip("/")))[0]
    ifc = os.path.join(out_dir, stem + ".ifc")
    model.write_ifc(ifc)
    with open(os.path.join(out_dir, stem + ".json"), "w", encoding="utf-8") as f:
        f.write(model.to_json())
    return {
        "scan": path,
        "ifc": ifc,
        "points": len(cloud),
        "spaces": len(model.spaces),
        "walls": len(model.walls),
        "openings": len(model.openings),
        "warnings": len(model.warnings),
        "seconds": time.perf_counter() - t,
    }


def run_batch(client, paths: Sequence[str], out_dir: str, preset: str = "default") -> list[dict]:
    """Runs `reconstruct_file` on every scan as one Dask task each; results in input order.
    A failing scan raises its SpacewiseError here (naming the file)."""
    os.makedirs(out_dir, exist_ok=True)
    futures = [
        client.submit(reconstruct_file, p, out_dir, preset, key=f"spacewise-{i}-{os.path.basename(p)}")
        for i, p in enumerate(paths)
    ]
    return client.gather(futures)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes")
    ap.add_argument("--preset", default="default")
    ap.add_argument("out_dir")
    ap.add_argument("scans", nargs="+")
    a = ap.parse_args()
    from dask.distributed import Client, LocalCluster

    if a.scheduler:
        client = Client(a.scheduler)
    else:
        client = Client(LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True))
    t = time.perf_counter()
    with client:
        for r in run_batch(client, a.scans, a.out_dir, a.preset):
            print(f"{r['scan']}: {r['spaces']} spaces, {r['walls']} walls -> {r['ifc']} ({r['seconds']:.1f} s)")
    print(f"{len(a.scans)} scans in {time.perf_counter() - t:.1f} s")


if __name__ == "__main__":
    main()
