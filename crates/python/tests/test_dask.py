"""A batch of 4 storeys on dask.distributed (a LocalCluster; the same code runs on a real
cluster): each task reads one file and writes its IFC."""

import pathlib
import sys

import pytest

import spacewise
from conftest import run, need

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "examples"))


def test_dask_batch_of_four_storeys(binary, tmp_path):
    distributed = need("dask.distributed")
    import dask_batch

    scans = []
    for seed in (21, 22, 23, 24):
        out = tmp_path / f"in{seed}"
        run(binary, "synth", "--seed", seed, "--points", 60_000, "--formats", "laz", "--out", out)
        p = out / f"storey{seed}.laz"
        (out / "cloud.laz").rename(p)
        scans.append(str(p))
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            results = dask_batch.run_batch(client, scans, str(tmp_path / "out"))
    assert [r["scan"] for r in results] == scans
    for r in results:
        assert pathlib.Path(r["ifc"]).stat().st_size > 10_000 and r["walls"] > 4
        # The worker's model is the one made here.
        here = spacewise.reconstruct(spacewise.read(r["scan"]))
        assert pathlib.Path(r["ifc"]).with_suffix(".json").read_text() == here.to_json()
