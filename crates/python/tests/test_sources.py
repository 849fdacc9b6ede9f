"""Several files or a folder of them as one cloud (as the binary's --cloud takes them), and
the Cloud's arrays as views of its memory."""

import shutil

import numpy as np
import pytest

import spacewise
from conftest import cli_reconstruct


@pytest.fixture()
def two_scans(storey, tmp_path):
    """A folder of two scans of one storey (a PLY and a text file of the same points) and a
    file that is not a cloud."""
    d = tmp_path / "scans"
    d.mkdir()
    shutil.copy(storey / "cloud.txt", d / "b.txt")
    shutil.copy(storey / "cloud.ply", d / "a.ply")
    (d / "notes.md").write_text("not a cloud")
    return d


def test_a_folder_of_two_scans_is_one_cloud_as_the_cli_reads_it(binary, storey, two_scans, tmp_path):
    one = spacewise.read(storey / "cloud.ply")
    c = spacewise.read(two_scans)
    assert len(c) == 2 * len(one)
    assert c.files == [str(two_scans / "a.ply"), str(two_scans / "b.txt")]
    assert c.path == str(two_scans)
    assert c.scans is not None and c.scans.dtype == np.uint32
    assert np.array_equal(np.bincount(c.scans), [len(one), len(one)])
    assert np.array_equal(c.xyz[: len(one)], one.xyz)
    # One space table across the files.
    assert sorted(c.labels, key=str) == sorted(one.labels, key=str)
    model = spacewise.reconstruct(c)
    cli = cli_reconstruct(binary, tmp_path, "--cloud", two_scans)
    assert model.to_json() == (cli / "model.json").read_text()
    arrays = spacewise.reconstruct(c.xyz, c.classes, c.spaces, labels=c.labels)
    assert arrays.to_json() == model.to_json()


def test_a_list_of_paths_is_the_folder(two_scans):
    folder = spacewise.read(two_scans)
    listed = spacewise.read([two_scans / "a.ply", str(two_scans / "b.txt")])
    assert listed.path is None and listed.files == folder.files
    assert np.array_equal(listed.xyz, folder.xyz) and np.array_equal(listed.scans, folder.scans)
    assert np.array_equal(listed.spaces, folder.spaces) and listed.labels == folder.labels
    # A list of one file is that file.
    single = spacewise.read([two_scans / "a.ply"])
    assert single.scans is None and single.path == str(two_scans / "a.ply")
    with pytest.raises(spacewise.InputError, match="empty"):
        spacewise.read([])


def test_an_empty_folder_is_an_error_naming_it(tmp_path):
    d = tmp_path / "nothing here"
    d.mkdir()
    (d / "readme.md").write_text("no clouds")
    with pytest.raises(spacewise.SpacewiseError, match="the folder holds no cloud files") as e:
        spacewise.read(d)
    assert str(d) in str(e.value)
    assert isinstance(e.value, spacewise.ReadError)


def test_arrays_are_read_only_views_of_the_cloud(storey):
    c = spacewise.read(storey / "cloud.ply")
    xyz, classes, spaces = c.xyz, c.classes, c.spaces
    assert xyz.base is c and classes.base is c and spaces.base is c
    assert xyz.flags["F_CONTIGUOUS"] and not xyz.flags["WRITEABLE"] and not spaces.flags["WRITEABLE"]
    assert not classes.flags["WRITEABLE"]
    assert classes.dtype == np.uint8 and spaces.dtype == np.int32
    # Every access is a view of the same memory.
    assert np.shares_memory(c.xyz, xyz) and np.shares_memory(c.spaces, spaces)
    assert np.shares_memory(c.classes, classes)
    with pytest.raises(ValueError):
        xyz[0, 0] = 1.0
    with pytest.raises(ValueError):
        classes[0] = 1
    # The views keep the cloud alive.
    del c
    assert np.isfinite(xyz).all() and xyz.shape[1] == 3
    # A cloud of arrays owns a copy, viewed the same way.
    made = spacewise.Cloud(np.array(xyz), spacewise.read(storey / "cloud.ply").classes, spaces)
    assert made.xyz.base is made and np.array_equal(made.xyz, xyz)
