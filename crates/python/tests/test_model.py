"""The model's typed elements, and its IFC as IfcOpenShell reads it."""

import pytest

import spacewise
from conftest import need


@pytest.fixture(scope="module")
def model(storey):
    return spacewise.reconstruct(spacewise.read(storey / "cloud.ply"))


def test_typed_elements(model):
    assert model.spaces and model.walls and model.openings
    s = model.spaces[0]
    assert isinstance(s, spacewise.Space) and isinstance(s.source_label, int)
    assert s.area > 1 and len(s.polygon) >= 4 and isinstance(s.polygon[0], tuple)
    w = model.walls[0]
    assert isinstance(w, spacewise.Wall) and w.kind in ("interior", "exterior")
    assert w.length > 0 and 0 < w.thickness < 1 and w.thickness_source in ("measured", "assumed")
    o = model.openings[0]
    assert isinstance(o, spacewise.Opening) and o.kind in ("door", "window")
    assert o.wall in {w.id for w in model.walls}
    assert model.storeys and model.storeys[0].name
    assert {s.kind for s in model.slabs} <= {"floor", "roof"}
    assert all(len(p) == 2 for p in model.adjacency)
    assert "walls" in repr(model)


def test_ifc_opens_in_ifcopenshell_with_the_walls(model, tmp_path):
    ifcopenshell = need("ifcopenshell")
    model.write_ifc(tmp_path / "m.ifc")
    f = ifcopenshell.open(str(tmp_path / "m.ifc"))
    walls = f.by_type("IfcWall")
    assert len(walls) == len(model.walls)
    assert sorted(w.Name for w in walls) == sorted(w.id for w in model.walls)
    assert len(f.by_type("IfcSpace")) == len(model.spaces)
    assert len(f.by_type("IfcDoor")) + len(f.by_type("IfcWindow")) == len(model.openings)
