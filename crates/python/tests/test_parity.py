"""Every reader, and reconstruct from numpy arrays, against the binary: model.json, IFC and
glTF byte for byte."""

import numpy as np
import pytest

import spacewise
from conftest import cli_reconstruct, need

FILES = ["cloud.txt", "cloud.ply", "cloud.las", "cloud.laz", "cloud.pcd", "cloud.e57", "s3dis/Area_1"]


@pytest.mark.parametrize("name", FILES)
def test_every_reader_arrays_equal_cli(binary, storey, tmp_path, name):
    path = storey / name
    cloud = spacewise.read(path)
    assert len(cloud) > 10_000
    xyz, classes, spaces = cloud.xyz, cloud.classes, cloud.spaces
    assert xyz.dtype == np.float64 and xyz.shape == (len(cloud), 3)
    assert classes.shape == spaces.shape == (len(cloud),)
    model = spacewise.reconstruct(xyz, classes, spaces, labels=cloud.labels)
    cli = cli_reconstruct(binary, tmp_path, "--cloud", path)
    assert model.to_json() == (cli / "model.json").read_text()
    # The Cloud itself gives the same model.
    assert spacewise.reconstruct(cloud).to_json() == model.to_json()


def test_ifc_glb_svg_equal_cli(binary, storey, tmp_path):
    path = storey / "cloud.ply"
    model = spacewise.reconstruct(spacewise.read(path))
    cli = cli_reconstruct(binary, tmp_path, "--cloud", path)
    model.write_ifc(tmp_path / "model.ifc")
    model.write_glb(tmp_path / "model.glb")
    assert (tmp_path / "model.ifc").read_bytes() == (cli / "model.ifc").read_bytes()
    assert (tmp_path / "model.glb").read_bytes() == (cli / "model.glb").read_bytes()
    assert model.glb() == (cli / "model.glb").read_bytes()
    assert model.plan_svg(spacewise.read(path)) == (cli / "plan.svg").read_text()


def test_semantic_and_spaces_pair_with_adjacency(binary, storey, tmp_path):
    sem = spacewise.read(storey / "semantic.txt", role="semantic")
    spc = spacewise.read(storey / "spaces.txt", role="spaces")
    pairs = spacewise.read_adjacency(storey / "adjacency.csv")
    model = spacewise.reconstruct(sem, space_cloud=spc, adjacency=pairs, preset="thesis")
    cli = cli_reconstruct(
        binary, tmp_path, "--semantic", storey / "semantic.txt", "--spaces", storey / "spaces.txt",
        "--adjacency", storey / "adjacency.csv", "--preset", "thesis",
    )
    assert model.to_json() == (cli / "model.json").read_text()


def test_config_and_class_map_as_the_flags(binary, storey, tmp_path):
    cloud = spacewise.read(storey / "cloud.ply")
    # Codes shifted by 10, mapped back as --classes would.
    codes = cloud.classes.astype(np.int32) + 10
    model = spacewise.reconstruct(
        cloud.xyz, codes, cloud.spaces, labels=cloud.labels,
        class_map={"ceiling": 10, "floor": 11, "clutter": 12, "wall": 13, "door": 14, "window": 15},
        config={"refine": {"cell": 1.5}, "placement.d1": 0.25},
    )
    cli = cli_reconstruct(binary, tmp_path, "--cloud", storey / "cloud.ply", "--set", "refine.cell=1.5", "--d1", "0.25")
    assert model.to_json() == (cli / "model.json").read_text()


def test_laspy_arrays_equal_cli(binary, storey, tmp_path):
    laspy = need("laspy")
    las = laspy.read(storey / "cloud.las")
    xyz = np.column_stack([las.x, las.y, las.z])
    model = spacewise.reconstruct(xyz, np.asarray(las.classification), np.asarray(las.space))
    cli = cli_reconstruct(binary, tmp_path, "--cloud", storey / "cloud.las")
    assert model.to_json() == (cli / "model.json").read_text()


def test_json_round_trip(storey):
    model = spacewise.reconstruct(spacewise.read(storey / "cloud.ply"))
    again = spacewise.Model.from_json(model.to_json())
    assert again == model and again.to_json() == model.to_json()


def test_synth_and_evaluate_equal_cli(binary, storey, tmp_path):
    import json

    from conftest import run

    s = spacewise.synth(seed=5, points=100_000)
    assert s.reference.to_json() == (storey / "reference.json").read_text()
    assert len(s.cloud) == len(spacewise.read(storey / "cloud.ply"))
    model = spacewise.reconstruct(s.cloud)
    (tmp_path / "model.json").write_text(model.to_json())
    cli = json.loads(run(binary, "eval", "--json", "--reference", storey / "reference.json", "--model", tmp_path / "model.json"))
    assert spacewise.evaluate(s.reference, model) == cli


def test_synth_pilasters_as_the_flag(binary, tmp_path):
    from conftest import run

    s = spacewise.synth(seed=4, points=60_000, pilasters=1.0)
    run(binary, "synth", "--seed", 4, "--points", 60_000, "--pilasters", 1, "--formats", "ply", "--out", tmp_path)
    assert s.reference.to_json() == (tmp_path / "reference.json").read_text()
    cli = spacewise.read(tmp_path / "cloud.ply")
    assert np.array_equal(s.cloud.xyz, cli.xyz) and np.array_equal(s.cloud.classes, cli.classes)
    plain = spacewise.synth(seed=4, points=60_000)
    assert not np.array_equal(plain.cloud.xyz, s.cloud.xyz), "the piers are scanned"
    with pytest.raises(spacewise.InputError, match="pilasters"):
        spacewise.synth(seed=4, points=60_000, pilasters=1.5)
