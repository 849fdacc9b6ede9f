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
        # Several runs, so that the work outlasts the loop's ticks on a fast machine too (one
        # run took 0.024 s, 18 ticks, on a quiet CI machine).
        for _ in range(5):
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
    # The arrays' own cloud is segmented in place; a Cloud, the caller's, through a copy: the
    # same model, and the Cloud is left unlabelled.
    assert spacewise.reconstruct(raw.cloud, stations=raw.stations).to_json() == model.to_json()
    assert set(np.unique(raw.cloud.classes)) == {255}


def test_synth_and_evaluate(scan):
    xyz, classes, spaces = arrays(scan)
    model = spacewise.reconstruct(xyz, classes, spaces)
    r = spacewise.evaluate(scan.reference, model)
    assert isinstance(r, dict)
    flat = repr(r)
    assert "thickness" in flat and "length" in flat
    assert spacewise.CLASS_CODES["wall"] == 3 and spacewise.CLASS_CODES["ceiling"] == 0
    assert "[placement]" in spacewise.config("thesis")


def test_cloud_of_arrays_gives_its_arrays_back(scan):
    c = scan.cloud
    assert c.xyz.flags["F_CONTIGUOUS"] and c.xyz.shape == (len(c), 3)
    made = spacewise.Cloud(c.xyz, c.classes, c.spaces, labels=c.labels)
    assert made.path is None and len(made) == len(c)
    assert np.array_equal(made.xyz, c.xyz) and np.array_equal(made.classes, c.classes)
    assert np.array_equal(made.spaces, c.spaces) and made.labels == c.labels
    # C order, the rows interleaved, is laid into the same columns.
    again = spacewise.Cloud(np.ascontiguousarray(c.xyz), c.classes, c.spaces, labels=c.labels)
    assert np.array_equal(again.xyz, c.xyz)
    assert spacewise.reconstruct(made).to_json() == spacewise.reconstruct(c).to_json()
    # Without classes or spaces: every point "other" (255), in no space (-1).
    bare = spacewise.Cloud(c.xyz)
    assert set(np.unique(bare.classes)) == {255} and set(np.unique(bare.spaces)) == {-1}


def test_space_values_of_every_dtype_and_size():
    xyz = np.zeros((8, 3))
    classes = np.array([3, 3, 1, 1, 0, 0, 2, 2], dtype=np.uint8)
    values = [5, 5, -1, 70_000, 5, 2**40, -7, 70_000]
    # Labels interned in order of first appearance, small ones and large alike.
    expect_labels = [5, 70_000, 2**40]
    expect = [0, 0, -1, 1, 0, 2, -1, 1]
    c = spacewise.Cloud(xyz, classes, np.array(values, dtype=np.int64))
    assert c.labels == expect_labels and c.spaces.tolist() == expect
    for dtype in (np.int8, np.int16, np.int32, np.uint8, np.uint16, np.uint32, np.uint64, np.float32, np.float64):
        small = np.array([5, 5, -1, 9, 5, 7, -1, 9]).astype(dtype) if np.issubdtype(dtype, np.signedinteger) or dtype in (np.float32, np.float64) else np.array([5, 5, 0, 9, 5, 7, 0, 9]).astype(dtype)
        c = spacewise.Cloud(xyz, classes, small)
        got = [c.labels[i] if i >= 0 else -1 for i in c.spaces]
        assert got == [int(v) if v >= 0 else -1 for v in small.tolist()], dtype
    # A strided view is read as its values.
    longer = np.repeat(np.array(values, dtype=np.int64), 2)
    assert spacewise.Cloud(xyz, classes, longer[::2]).spaces.tolist() == expect
    with pytest.raises(spacewise.InputError, match="not an index into the 2 labels"):
        spacewise.Cloud(xyz, classes, np.array([0, 1, 2, 0, 0, 0, 0, 0]), labels=["a", "b"])
    with pytest.raises(spacewise.InputError, match="too large"):
        spacewise.Cloud(xyz, classes, np.array([2**63] * 8, dtype=np.uint64))


def test_unknown_class_codes_are_counted():
    xyz = np.zeros((6, 3))
    c = spacewise.Cloud(xyz, np.array([3, 9, 9, 300, -2, 1], dtype=np.int32))
    assert dict(c.unknown_codes) == {"9": 2, "300": 1, "-2": 1}
    assert c.classes.tolist() == [3, 255, 255, 255, 255, 1]
    # A Cloud's classes are read as its class column, a copy of them through the code table:
    # the same classes and unknown codes (255, "other", unknown to CLASS_CODES).
    for codes in (c.classes, c.classes.copy(), c.classes[:]):
        again = spacewise.Cloud(xyz, codes)
        assert again.classes.tolist() == c.classes.tolist() and dict(again.unknown_codes) == {"255": 4}
    # Under another class map the codes are the map's.
    other = spacewise.Cloud(xyz, c.classes, class_map={"wall": 255, "floor": 1})
    assert other.classes.tolist() == [255, 3, 3, 3, 3, 1] and dict(other.unknown_codes) == {"3": 1}
    m = spacewise.Cloud(xyz, np.array([13, 9, 9, 300, 300, 11]), class_map={"wall": 13, "floor": 11, "clutter": 300})
    assert m.classes.tolist() == [3, 255, 255, 2, 2, 1] and dict(m.unknown_codes) == {"9": 2}
