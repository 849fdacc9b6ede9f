"""Edit operations on a Model (spacewise_edit), as spacewise edit makes them."""

import math

import pytest

import spacewise
from conftest import run


@pytest.fixture(scope="module")
def reference():
    return spacewise.synth(seed=3, difficulty="easy", points=20_000).reference


def edge_on(space, wall):
    """The length of the space's edges along the wall's faces, and which side of the axis
    they are on (+1 left of axis[0] -> axis[1], -1 right)."""
    (x0, y0), (x1, y1) = wall.axis
    length = math.hypot(x1 - x0, y1 - y0)
    d = ((x1 - x0) / length, (y1 - y0) / length)
    n = (-d[1], d[0])
    total, side = 0.0, 0
    pts = space.polygon
    for (ax, ay), (bx, by) in zip(pts, pts[1:] + pts[:1]):
        ex, ey = bx - ax, by - ay
        le = math.hypot(ex, ey)
        if le < 1e-9 or abs(ex / le * d[1] - ey / le * d[0]) > 1e-6:
            continue
        offs = [(px - x0) * n[0] + (py - y0) * n[1] for px, py in ((ax, ay), (bx, by))]
        if all(abs(o) <= wall.thickness / 2 + 0.01 for o in offs):
            total += le
            side = 1 if offs[0] > 0 else -1
    return total, side


def test_moving_an_interior_wall_changes_its_two_rooms_by_its_length(reference):
    spaces = {s.id: s for s in reference.spaces}
    moved = 0
    for w in reference.walls:
        if w.kind != "interior" or len(w.spaces) != 2:
            continue
        try:
            m = reference.move_wall(w.id, 0.3)
        except spacewise.EditError:
            continue
        after = {s.id: s for s in m.spaces}
        for sid in w.spaces:
            l, side = edge_on(spaces[sid], w)
            assert l > 0.5, (w.id, sid)
            want = spaces[sid].area - side * 0.3 * l
            assert abs(after[sid].area - want) < 5e-3, (w.id, sid, spaces[sid].area, after[sid].area, want)
        for sid, s in spaces.items():
            if sid not in w.spaces:
                assert after[sid].polygon == s.polygon, (w.id, sid)
        assert m.adjacency == reference.adjacency
        moved += 1
    assert moved >= 2


def test_an_unknown_wall_or_operation_raises_and_changes_nothing(reference):
    before = reference.to_json()
    with pytest.raises(spacewise.EditError, match='move W999:0.3: no wall "W999"') as e:
        reference.move_wall("W999", 0.3)
    assert isinstance(e.value, spacewise.SpacewiseError)
    with pytest.raises(spacewise.EditError, match='no wall "W999"'):
        reference.edit(["height W999:2.5"])
    with pytest.raises(spacewise.EditError, match=r'operation 1 \("mov W1:0.3"\)'):
        reference.edit(["height W1:2.9", "mov W1:0.3"])
    with pytest.raises(spacewise.EditError, match="edit file line 2"):
        reference.edit("# a comment\nmove W1")
    assert reference.to_json() == before


def test_edit_equals_the_command_and_the_typed_methods(binary, reference, tmp_path):
    w = next(w.id for w in reference.walls if w.kind == "interior")
    ops = [f"move {w}:0.1", f"thickness {w}:0.15", f"height {w}:2.9"]
    m = reference.edit(ops)
    assert m.edit([]) == m
    assert reference.edit("\n".join(["# as an --ops file"] + ops)) == m
    assert reference.move_wall(w, 0.1).set_wall_thickness(w, 0.15).set_wall_height(w, 2.9) == m
    wall = next(x for x in m.walls if x.id == w)
    assert (wall.thickness, wall.height) == (0.15, 2.9)
    (tmp_path / "in.json").write_text(reference.to_json())
    out = tmp_path / "cli"
    run(binary, "edit", "--model", tmp_path / "in.json", "--out", out,
        "--move", f"{w}:0.1", "--thickness", f"{w}:0.15", "--height", f"{w}:2.9")
    assert m.to_json() == (out / "model.json").read_text()
    (tmp_path / "py").mkdir()
    m.write_ifc(tmp_path / "py" / "model.ifc")
    assert (tmp_path / "py" / "model.ifc").read_bytes() == (out / "model.ifc").read_bytes()
    # Regularised, as edit --regularise.
    r = reference.regularise()
    out = tmp_path / "cli-regularised"
    run(binary, "edit", "--model", tmp_path / "in.json", "--out", out, "--regularise")
    assert r.to_json() == (out / "model.json").read_text()
    assert all(isinstance(n, str) for n in r.notes)


def test_remove_and_split(reference):
    removed = split = 0
    for w in reference.walls:
        if w.kind != "interior" or len(w.spaces) != 2:
            continue
        try:
            two = reference.split_wall(w.id, w.length / 2)
            assert len(two.walls) == len(reference.walls) + 1
            split += 1
        except spacewise.EditError as e:
            assert "spans the split point" in str(e)
        try:
            merged = reference.remove_wall(w.id)
        except spacewise.EditError as e:
            assert w.id in str(e)
            continue
        assert len(merged.spaces) == len(reference.spaces) - 1
        assert w.id not in {x.id for x in merged.walls}
        removed += 1
    assert removed >= 1 and split >= 1
