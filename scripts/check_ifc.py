#!/usr/bin/env python3
"""Checks IFC files written by spacewise against their model.json, with IfcOpenShell.

Usage: check_ifc.py MODEL.json FILE.ifc [MODEL.json FILE.ifc ...]

For each pair: `python -m ifcopenshell.validate --rules` finds no error; units are set; every
IfcWall and IfcSpace gets a shape from ifcopenshell.geom; each wall's volume is length x
thickness x height of model.json (less its openings) within 1 %; each space's volume is area x
height within 1 %; counts match; georeferenced models sit near the origin with an
IfcMapConversion; and reading the IFC back gives the walls (axis, thickness, height) and spaces
(labels) of model.json; there are as many IfcDoor and IfcWindow as model.json has doors and
windows, each with its size, a body, its type and common property set, filling an opening of its
wall, and doors are space boundaries of the spaces they connect. Models with storeys[] (issue 11):
one IfcBuildingStorey per storey, named, with its Elevation, listed by the building in order of
elevation; every wall, space, door, window and slab in the storey model.json names; one IfcSlab
per slab (FLOOR or ROOF) with a shape of its outline's area x thickness (1 %), a material layer
set usage and Qto_SlabBaseQuantities.
"""
import json
import math
import subprocess
import sys

import ifcopenshell
import ifcopenshell.geom
import ifcopenshell.util.shape
import ifcopenshell.util.placement


def fail(msg):
    raise AssertionError(msg)


def check(model_path, ifc_path):
    model = json.load(open(model_path))
    r = subprocess.run([sys.executable, "-m", "ifcopenshell.validate", "--rules", ifc_path], capture_output=True, text=True)
    if r.returncode != 0 or "0 error(s) found" not in (r.stdout + r.stderr):
        fail(f"{ifc_path}: validation failed:\n{r.stdout[-3000:]}{r.stderr[-3000:]}")
    f = ifcopenshell.open(ifc_path)
    units = {u.UnitType: u.Name for u in f.by_type("IfcSIUnit")}
    for ut, name in [("LENGTHUNIT", "METRE"), ("AREAUNIT", "SQUARE_METRE"), ("VOLUMEUNIT", "CUBIC_METRE"), ("PLANEANGLEUNIT", "RADIAN")]:
        if units.get(ut) != name:
            fail(f"{ifc_path}: {ut} is {units.get(ut)}, not {name}")
    walls = {w.Name: w for w in f.by_type("IfcWall")}
    spaces = f.by_type("IfcSpace")
    if len(walls) != len(model["walls"]) or len(spaces) != len(model["spaces"]):
        fail(f"{ifc_path}: {len(walls)} walls, {len(spaces)} spaces; model.json has {len(model['walls'])}, {len(model['spaces'])}")
    settings = ifcopenshell.geom.settings()
    openings = {}
    for o in model.get("openings", []):
        openings.setdefault(o["wall"], []).append(o)
    # Map conversion (georeferenced models) and the local frame.
    mc = f.by_type("IfcMapConversion")
    far = any(abs(c) > 10_000 for w in model["walls"] for p in w["axis"] for c in p)
    if far and not mc:
        fail(f"{ifc_path}: georeferenced model without IfcMapConversion")
    if mc:
        m = mc[0]
        e0, n0, h0 = m.Eastings, m.Northings, m.OrthogonalHeight
        a, b = m.XAxisAbscissa, m.XAxisOrdinate or 0.0
        norm = math.hypot(a, b)
        a, b = a / norm, b / norm
    else:
        e0 = n0 = h0 = 0.0
        a, b = 1.0, 0.0
    big = [p.Coordinates for p in f.by_type("IfcCartesianPoint") if any(abs(c) > 10_000 for c in p.Coordinates)]
    if big:
        fail(f"{ifc_path}: coordinates far from the origin: {big[:3]}")

    def world(x, y):
        return (e0 + a * x - b * y, n0 + b * x + a * y)

    for w in model["walls"]:
        ent = walls.get(w["id"])
        if ent is None:
            fail(f"{ifc_path}: no IfcWall named {w['id']}")
        shape = ifcopenshell.geom.create_shape(settings, ent)
        vol = ifcopenshell.util.shape.get_volume(shape.geometry)
        length = math.dist(w["axis"][0], w["axis"][1])
        expect = length * w["thickness"] * w["height"]
        expect -= sum(o["width"] * o["height"] * w["thickness"] for o in openings.get(w["id"], []))
        if abs(vol - expect) > 0.01 * expect:
            fail(f"{ifc_path}: wall {w['id']} volume {vol:.4f} m3, model.json {expect:.4f} m3")
        # Read back: placement origin is the axis start, x along the axis.
        mat = ifcopenshell.util.placement.get_local_placement(ent.ObjectPlacement)
        x, y = world(mat[0][3], mat[1][3])
        if math.dist((x, y), w["axis"][0]) > 0.01:
            fail(f"{ifc_path}: wall {w['id']} starts at {(x, y)}, model.json {w['axis'][0]}")
        z = mat[2][3] + h0
        if abs(z - w["base_elevation"]) > 0.01:
            fail(f"{ifc_path}: wall {w['id']} base {z}, model.json {w['base_elevation']}")
        qto = [d.RelatingPropertyDefinition for d in ent.IsDefinedBy if d.RelatingPropertyDefinition.Name == "Qto_WallBaseQuantities"]
        q = {x.Name: getattr(x, "LengthValue", None) for x in qto[0].Quantities}
        if abs(q["Width"] - w["thickness"]) > 1e-4 or abs(q["Height"] - w["height"]) > 1e-4 or abs(q["Length"] - length) > 1e-4:
            fail(f"{ifc_path}: wall {w['id']} quantities {q} differ from model.json")
    labels = sorted(str(s["source_label"]) for s in model["spaces"])
    if sorted(s.Name for s in spaces) != labels:
        fail(f"{ifc_path}: space names {sorted(s.Name for s in spaces)}, model.json labels {labels}")
    by_id = {s["id"]: s for s in model["spaces"]}
    for ent in spaces:
        sp = by_id[ent.LongName]
        shape = ifcopenshell.geom.create_shape(settings, ent)
        vol = ifcopenshell.util.shape.get_volume(shape.geometry)
        expect = sp["area"] * sp["height"]
        if abs(vol - expect) > 0.01 * expect:
            fail(f"{ifc_path}: space {sp['id']} volume {vol:.3f}, model.json {expect:.3f}")
    # Doors and windows: as many as model.json has, each with a shape, filling an opening of
    # its wall, with its size and the common property set.
    for kind, entity, pset in [("door", "IfcDoor", "Pset_DoorCommon"), ("window", "IfcWindow", "Pset_WindowCommon")]:
        want = [o for o in model.get("openings", []) if o["type"] == kind]
        got = {e.Name: e for e in f.by_type(entity)}
        if len(got) != len(want):
            fail(f"{ifc_path}: {len(got)} {entity}, model.json has {len(want)} {kind}s")
        for o in want:
            ent = got.get(o["id"])
            if ent is None:
                fail(f"{ifc_path}: no {entity} named {o['id']}")
            if abs(ent.OverallWidth - o["width"]) > 1e-3 or abs(ent.OverallHeight - o["height"]) > 1e-3:
                fail(f"{ifc_path}: {o['id']} is {ent.OverallWidth} x {ent.OverallHeight}, model.json {o['width']} x {o['height']}")
            shape = ifcopenshell.geom.create_shape(settings, ent)
            if ifcopenshell.util.shape.get_volume(shape.geometry) <= 0:
                fail(f"{ifc_path}: {o['id']} has no body")
            fills = ent.FillsVoids
            if not fills or fills[0].RelatingOpeningElement.VoidsElements[0].RelatingBuildingElement.Name != o["wall"]:
                fail(f"{ifc_path}: {o['id']} does not fill an opening of {o['wall']}")
            props = {d.RelatingPropertyDefinition.Name for d in ent.IsDefinedBy}
            if pset not in props or not ent.IsTypedBy:
                fail(f"{ifc_path}: {o['id']} lacks {pset} or its type")
    # Columns: as many as model.json has, each with a body of its footprint times its height,
    # PILASTER where it stands against a wall, typed, with its common property set.
    cols = {c.Name: c for c in f.by_type("IfcColumn")}
    if len(cols) != len(model.get("columns", [])):
        fail(f"{ifc_path}: {len(cols)} IfcColumn, model.json has {len(model.get('columns', []))} columns")
    for col in model.get("columns", []):
        ent = cols.get(col["id"])
        if ent is None:
            fail(f"{ifc_path}: no IfcColumn named {col['id']}")
        kind = "PILASTER" if col.get("wall") else "COLUMN"
        if ent.PredefinedType != kind or not ent.IsTypedBy:
            fail(f"{ifc_path}: {col['id']} is {ent.PredefinedType} or untyped, expected {kind}")
        shape = ifcopenshell.geom.create_shape(settings, ent)
        vol = ifcopenshell.util.shape.get_volume(shape.geometry)
        expect = polygon_area(col["polygon"]) * col["height"]
        if abs(vol - expect) > 0.01 * expect + 1e-6:
            fail(f"{ifc_path}: column {col['id']} volume {vol:.4f}, model.json {expect:.4f}")
        props = {d.RelatingPropertyDefinition.Name for d in ent.IsDefinedBy}
        if "Pset_ColumnCommon" not in props:
            fail(f"{ifc_path}: {col['id']} lacks Pset_ColumnCommon")
    boundaries = len(f.by_type("IfcRelSpaceBoundary"))
    expect_b = sum(len(w["spaces"]) for w in model["walls"])
    expect_b += sum(len(o.get("spaces", [])) for o in model.get("openings", []) if o["type"] == "door")
    if boundaries != expect_b:
        fail(f"{ifc_path}: {boundaries} space boundaries, expected {expect_b}")
    nstoreys = check_storeys(ifc_path, model, f, settings, h0)
    print(f"ok {ifc_path}: {nstoreys} storeys, {len(f.by_type('IfcSlab'))} slabs, {len(cols)} columns, {len(walls)} walls, {len(spaces)} spaces, {boundaries} boundaries, "
          f"{len(f.by_type('IfcRelConnectsPathElements'))} joins, {len(f.by_type('IfcOpeningElement'))} openings "
          f"({len(f.by_type('IfcDoor'))} doors, {len(f.by_type('IfcWindow'))} windows), "
          f"{'map conversion' if mc else 'local coordinates'}")


def polygon_area(poly):
    o = poly[0]
    a = 0.0
    for k in range(len(poly)):
        p, q = poly[k], poly[(k + 1) % len(poly)]
        a += (p[0] - o[0]) * (q[1] - o[1]) - (q[0] - o[0]) * (p[1] - o[1])
    return abs(a) / 2.0


def storey_of(ent):
    """The storey an element is contained in (spaces: aggregated by)."""
    for rel in getattr(ent, "ContainedInStructure", None) or []:
        return rel.RelatingStructure
    for rel in getattr(ent, "Decomposes", None) or []:
        return rel.RelatingObject
    return None


def check_storeys(ifc_path, model, f, settings, h0):
    storeys = f.by_type("IfcBuildingStorey")
    want = model.get("storeys", [])
    if not want:
        if len(storeys) != 1:
            fail(f"{ifc_path}: {len(storeys)} storeys for a model without storeys[]")
        return 1
    if len(storeys) != len(want):
        fail(f"{ifc_path}: {len(storeys)} IfcBuildingStorey, model.json has {len(want)} storeys")
    building = f.by_type("IfcBuilding")[0]
    listed = [o for rel in building.IsDecomposedBy for o in rel.RelatedObjects]
    elevations = [s.Elevation for s in listed]
    if elevations != sorted(elevations):
        fail(f"{ifc_path}: storeys not in order of elevation: {elevations}")
    by_name = {s.Name: s for s in storeys}
    for st in want:
        ent = by_name.get(st["name"])
        if ent is None:
            fail(f"{ifc_path}: no IfcBuildingStorey named {st['name']}")
        if abs(ent.Elevation + h0 - st["elevation"]) > 1e-3:
            fail(f"{ifc_path}: storey {st['name']} Elevation {ent.Elevation} (+{h0}), model.json {st['elevation']}")
        z = ifcopenshell.util.placement.get_local_placement(ent.ObjectPlacement)[2][3] + h0
        if abs(z - st["elevation"]) > 1e-3:
            fail(f"{ifc_path}: storey {st['name']} placed at {z}, model.json {st['elevation']}")
    lowest = want[0]["name"]
    entities = {"walls": "IfcWall", "spaces": "IfcSpace"}
    for key, entity in entities.items():
        ents = f.by_type(entity)
        by = {(e.LongName if entity == "IfcSpace" else e.Name): e for e in ents}
        for el in model[key]:
            s = storey_of(by[el["id"]])
            if s is None or s.Name != el.get("storey", lowest):
                fail(f"{ifc_path}: {entity} {el['id']} in storey {s and s.Name}, model.json {el.get('storey')}")
    walls_storey = {w["id"]: w.get("storey", lowest) for w in model["walls"]}
    for o in model.get("openings", []):
        for ent in f.by_type("IfcDoor") + f.by_type("IfcWindow"):
            if ent.Name == o["id"]:
                s = storey_of(ent)
                if s is None or s.Name != walls_storey[o["wall"]]:
                    fail(f"{ifc_path}: {o['id']} in storey {s and s.Name}, its wall in {walls_storey[o['wall']]}")
    slabs = {s.Name: s for s in f.by_type("IfcSlab")}
    if len(slabs) != len(model.get("slabs", [])):
        fail(f"{ifc_path}: {len(slabs)} IfcSlab, model.json has {len(model.get('slabs', []))} slabs")
    for sl in model.get("slabs", []):
        ent = slabs.get(sl["id"])
        if ent is None:
            fail(f"{ifc_path}: no IfcSlab named {sl['id']}")
        if ent.PredefinedType != sl["type"].upper():
            fail(f"{ifc_path}: slab {sl['id']} is {ent.PredefinedType}, model.json {sl['type']}")
        s = storey_of(ent)
        if s is None or s.Name != sl["storey"]:
            fail(f"{ifc_path}: slab {sl['id']} in storey {s and s.Name}, model.json {sl['storey']}")
        shape = ifcopenshell.geom.create_shape(settings, ent)
        vol = ifcopenshell.util.shape.get_volume(shape.geometry)
        expect = polygon_area(sl["polygon"]) * sl["thickness"]
        if abs(vol - expect) > 0.01 * expect:
            fail(f"{ifc_path}: slab {sl['id']} volume {vol:.4f} m3, model.json {expect:.4f} m3")
        top = ifcopenshell.util.placement.get_local_placement(ent.ObjectPlacement)[2][3] + h0 + sl["thickness"]
        if abs(top - sl["top"]) > 1e-3:
            fail(f"{ifc_path}: slab {sl['id']} top at {top}, model.json {sl['top']}")
        mats = [r.RelatingMaterial for r in ent.HasAssociations if r.is_a("IfcRelAssociatesMaterial")]
        if not any(m.is_a("IfcMaterialLayerSetUsage") for m in mats):
            fail(f"{ifc_path}: slab {sl['id']} has no IfcMaterialLayerSetUsage")
        props = {d.RelatingPropertyDefinition.Name for d in ent.IsDefinedBy}
        if "Qto_SlabBaseQuantities" not in props or not ent.IsTypedBy:
            fail(f"{ifc_path}: slab {sl['id']} lacks Qto_SlabBaseQuantities or its type")
    return len(storeys)


def main(args):
    if len(args) < 2 or len(args) % 2:
        print(__doc__)
        return 2
    failures = 0
    for k in range(0, len(args), 2):
        try:
            check(args[k], args[k + 1])
        except AssertionError as e:
            print(f"FAILED {e}")
            failures += 1
    total = len(args) // 2
    print(f"{total - failures} passed, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
