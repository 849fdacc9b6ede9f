"""IfcOpenShell's view of an IFC model, for tests/ifc.rs: element counts and each wall's
straight-box parameters, derived from IfcOpenShell's own world-coordinate geometry.

Usage: ifc_reference.py model.ifc  -> JSON on stdout:
  {"counts": {"storeys": n, "spaces": n, "walls": n, "doors": n, "windows": n},
   "walls": {GlobalId: {"axis": [[x, y], [x, y]], "thickness": t, "height": h,
                        "base": z, "straight": bool}}, "unmeshed": [GlobalId, ...]}

A wall's parameters as spacewise-ifc derives them: its plan direction is the long side of the
smallest rectangle around its vertices in plan (rotating calipers over the convex hull), the
axis is the centre line of that rectangle, its thickness the short side, its height the extent
in z and its base the lowest z. "straight" says whether every vertex lies on one of the two long
faces (within 5 mm); a wall that is not a straight box is still its smallest rectangle, and the
test compares it too (and counts it).
"""
import json
import math
import sys

import ifcopenshell
import ifcopenshell.geom


def hull(points):
    pts = sorted(set(points))
    if len(pts) < 3:
        return pts

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def box(plan):
    """(direction, (lo_along, hi_along), (lo_across, hi_across)) of the smallest rectangle."""
    h = hull(plan)
    best = None
    for i in range(len(h)):
        a, b = h[i], h[(i + 1) % len(h)]
        dx, dy = b[0] - a[0], b[1] - a[1]
        n = math.hypot(dx, dy)
        if n < 1e-9:
            continue
        d = (dx / n, dy / n)
        al = [p[0] * d[0] + p[1] * d[1] for p in h]
        ac = [-p[0] * d[1] + p[1] * d[0] for p in h]
        area = (max(al) - min(al)) * (max(ac) - min(ac))
        if best is None or area < best[0]:
            best = (area, d, (min(al), max(al)), (min(ac), max(ac)))
    if best is None:
        return None
    _, d, along, across = best
    if along[1] - along[0] < across[1] - across[0]:
        # the long side is the wall's direction
        d2 = (-d[1], d[0])
        al = [-p[0] * d[0] * 0 + p[0] * d2[0] + p[1] * d2[1] for p in h]
        ac = [-p[0] * d2[1] + p[1] * d2[0] for p in h]
        d, along, across = d2, (min(al), max(al)), (min(ac), max(ac))
    return d, along, across


def wall_params(verts):
    plan = [(round(v[0], 6), round(v[1], 6)) for v in verts]
    b = box(plan)
    if b is None:
        return None
    d, (a0, a1), (c0, c1) = b
    mid = (c0 + c1) / 2
    n = (-d[1], d[0])
    p0 = [a0 * d[0] + mid * n[0], a0 * d[1] + mid * n[1]]
    p1 = [a1 * d[0] + mid * n[0], a1 * d[1] + mid * n[1]]
    zs = [v[2] for v in verts]
    straight = all(
        min(abs((-x * d[1] + y * d[0]) - c0), abs((-x * d[1] + y * d[0]) - c1)) < 0.005
        for x, y in plan
    )
    return {
        "axis": [p0, p1],
        "thickness": c1 - c0,
        "height": max(zs) - min(zs),
        "base": min(zs),
        "straight": straight,
    }


def main(path):
    f = ifcopenshell.open(path)
    counts = {
        "storeys": len(f.by_type("IfcBuildingStorey")),
        "spaces": len(f.by_type("IfcSpace")),
        "walls": len(f.by_type("IfcWall")),
        "doors": len(f.by_type("IfcDoor")),
        "windows": len(f.by_type("IfcWindow")),
    }
    settings = ifcopenshell.geom.settings()
    settings.set("use-world-coords", True)
    # the body alone, without its openings cut, as spacewise-ifc meshes it
    settings.set("disable-opening-subtractions", True)
    walls, unmeshed = {}, []
    for w in f.by_type("IfcWall"):
        try:
            shape = ifcopenshell.geom.create_shape(settings, w)
        except Exception:
            unmeshed.append(w.GlobalId)
            continue
        v = shape.geometry.verts
        verts = [(v[i], v[i + 1], v[i + 2]) for i in range(0, len(v), 3)]
        p = wall_params(verts) if verts else None
        if p is None:
            unmeshed.append(w.GlobalId)
        else:
            walls[w.GlobalId] = p
    print(json.dumps({"counts": counts, "walls": walls, "unmeshed": unmeshed}))


if __name__ == "__main__":
    main(sys.argv[1])
