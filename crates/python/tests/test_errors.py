"""Errors are SpacewiseError subclasses carrying the library's messages, naming the file."""

import numpy as np
import pytest

import spacewise


def test_missing_file_names_it(tmp_path):
    p = tmp_path / "nope.ply"
    with pytest.raises(spacewise.ReadError) as e:
        spacewise.read(p)
    assert str(p) in str(e.value) and isinstance(e.value, spacewise.SpacewiseError)


def test_bad_file_names_it_and_its_line(tmp_path):
    p = tmp_path / "bad.txt"
    p.write_text("x y z class space\n1 2 3 3 1\n1 2 x 3 1\n")
    with pytest.raises(spacewise.SpacewiseError) as e:
        spacewise.read(p, role="combined")
    assert f"{p}:3" in str(e.value)


def test_truncated_ply_names_it(storey, tmp_path):
    p = tmp_path / "cut.ply"
    p.write_bytes((storey / "cloud.ply").read_bytes()[:5000])
    with pytest.raises(spacewise.ReadError, match=str(p)):
        spacewise.read(p)


def test_bad_model_names_file_and_place(tmp_path):
    p = tmp_path / "model.json"
    p.write_text('{"schema": "spacewise.model/1", "walls": [{"id": "W1", "axis": [[0, 0], [1, 0]], "thickness": -1, "height": 3}]}')
    with pytest.raises(spacewise.ModelError) as e:
        spacewise.Model.read(p)
    assert str(p) in str(e.value) and "walls[0].thickness" in str(e.value)
    with pytest.raises(spacewise.ModelError):
        spacewise.Model.from_json("{")


def test_reconstruct_errors_name_the_file(tmp_path):
    p = tmp_path / "nowalls.txt"
    p.write_text("x y z class space\n" + "".join(f"{i * 0.1} 0 0 1 1\n{i * 0.1} 1 0 0 1\n" for i in range(50)))
    with pytest.raises(spacewise.ReconstructError) as e:
        spacewise.reconstruct(spacewise.read(p))
    assert str(p) in str(e.value) and "wall" in str(e.value)


def test_arrays_and_config_errors():
    xyz = np.zeros((4, 3))
    with pytest.raises(spacewise.InputError, match="shape"):
        spacewise.reconstruct(np.zeros((4, 2)), [3, 3, 3, 3])
    with pytest.raises(spacewise.InputError, match="3 values for 4 points"):
        spacewise.reconstruct(xyz, [3, 3, 3])
    with pytest.raises(spacewise.InputError, match="not an integer"):
        spacewise.reconstruct(xyz, np.array([3.5, 3, 3, 3]))
    with pytest.raises(spacewise.ConfigError, match="d1"):
        spacewise.reconstruct(xyz, [3, 3, 1, 1], config={"placement": {"d1": -1.0}})
    with pytest.raises(spacewise.ConfigError, match="no key"):
        spacewise.reconstruct(xyz, [3, 3, 1, 1], config={"placement.nothing": 1})
    with pytest.raises(spacewise.ConfigError):
        spacewise.reconstruct(xyz, [3, 3, 1, 1], preset="fast")
    with pytest.raises(spacewise.InputError, match="class"):
        spacewise.reconstruct(xyz, [3, 3, 1, 1], class_map="wal=3")
    with pytest.raises(spacewise.ReconstructError):
        spacewise.reconstruct(xyz, [3, 3, 1, 1], [-1, -1, -1, -1])


def test_write_error_names_the_file(storey, tmp_path):
    model = spacewise.reconstruct(spacewise.read(storey / "cloud.ply"))
    p = tmp_path / "missing-folder" / "m.ifc"
    with pytest.raises(spacewise.WriteError, match="missing-folder"):
        model.write_ifc(p)
