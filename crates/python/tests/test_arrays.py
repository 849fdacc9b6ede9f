"""Arrays of any dtype and layout, adjacency as pairs or a matrix, the GIL released."""

import threading
import time

import numpy as np
import pytest

import spacewise


@pytest.fixture(scope="module")
def scan():
    return spacewise.synth(seed=11, difficulty="easy", points=60_000)


def arrays(scan):
    c = scan.cloud
    labels = c.labels
    spaces = np.array([labels[i] if i >= 0 else -1 for i in c.spaces], dtype=np.int64)
    return c.xyz, c.classes, spaces


def test_dtypes_and_layouts_give_one_model(scan):
    xyz, classes, spaces = arrays(scan)
    ref = spacewise.reconstruct(xyz, classes, spaces).to_json()
    assert spacewise.reconstruct(np.asfortranarray(xyz), classes.astype(np.int32), spaces.astype(np.int32)).to_json() == ref
    assert spacewise.reconstruct(xyz[::1], classes.astype(np.float64), spaces.astype(np.float64)).to_json() == ref
    assert spacewise.reconstruct(xyz.tolist(), classes.tolist(), spaces.tolist()).to_json() == ref
    # Spaces as indices into labels; string labels.
    names = [f"Room {l}" for l in scan.cloud.labels]
    m = spacewise.reconstruct(scan.cloud.xyz, classes, scan.cloud.spaces, labels=names)
    assert {s.source_label for s in m.spaces} <= set(names)


def test_adjacency_pairs_and_matrix(scan):
    xyz, classes, spaces = arrays(scan)
    pairs = scan.adjacency
    by_pairs = spacewise.reconstruct(xyz, classes, spaces, adjacency=pairs)
    labels = sorted(set(int(s) for s in spaces if s >= 0))
    m = np.zeros((len(labels), len(labels)), dtype=np.int8)
    for a, b in pairs:
        i, j = labels.index(a), labels.index(b)
        m[i, j] = m[j, i] = 1
    by_matrix = spacewise.reconstruct(xyz, classes, spaces, adjacency=m)
    assert by_pairs.to_json() == by_matrix.to_json()
    assert {tuple(sorted(p)) for p in by_pairs.adjacency} == {tuple(sorted(p)) for p in pairs}
    with pytest.raises(spacewise.InputError, match="rows"):
        spacewise.reconstruct(xyz, classes, spaces, adjacency=np.zeros((3, 3)))


def test_gil_is_released_while_reconstructing(scan):
    xyz, classes, spaces = arrays(scan)
    done = threading.Event()

    def work():
        spacewise.reconstruct(xyz, classes, spaces)
        done.set()

    t = threading.Thread(target=work)
    ticks = 0
    t.start()
    start = time.perf_counter()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    # With the GIL held the loop could not run while the pipeline works.
    assert ticks > 20, (ticks, time.perf_counter() - start)


def test_unlabelled_cloud_is_segmented():
    raw = spacewise.synth(seed=4, difficulty="easy", points=80_000, raw=True)
    assert set(np.unique(raw.cloud.classes)) == {255}
    model = spacewise.reconstruct(raw.cloud.xyz, stations=raw.stations)
    assert len(model.spaces) >= 2 and model.walls


def test_synth_and_evaluate(scan):
    xyz, classes, spaces = arrays(scan)
    model = spacewise.reconstruct(xyz, classes, spaces)
    r = spacewise.evaluate(scan.reference, model)
    assert isinstance(r, dict)
    flat = repr(r)
    assert "thickness" in flat and "length" in flat
    assert spacewise.CLASS_CODES["wall"] == 3 and spacewise.CLASS_CODES["ceiling"] == 0
    assert "[placement]" in spacewise.config("thesis")
