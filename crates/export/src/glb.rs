//! Binary glTF 2.0 (`.glb`) of a model's walls and spaces, for any 3D or web viewer.
//!
//! Walls are boxes around their axes with their doors' and windows' holes (exterior dark grey,
//! interior light grey); spaces are
//! translucent prisms over their polygons, one colour each. One node per element, named by its
//! id. glTF is y-up: model (x, y, z) becomes (x, z, -y), in the same local frame as the IFC
//! (georeferenced models sit near the origin; see [`crate::ifc::Placement`]).

use crate::ifc::Placement;
use spacewise_model::{geom, Model, WallKind};

const SPACE_COLOURS: [[f32; 3]; 6] = [
    [0.55, 0.75, 0.95],
    [0.95, 0.8, 0.55],
    [0.6, 0.9, 0.6],
    [0.95, 0.65, 0.8],
    [0.95, 0.9, 0.5],
    [0.75, 0.7, 0.95],
];

#[derive(Default)]
struct Mesh {
    pos: Vec<[f32; 3]>,
    nrm: Vec<[f32; 3]>,
    idx: Vec<u32>,
}

impl Mesh {
    /// A planar polygon (already triangulated as `tris` over `pts`) with one normal.
    fn face(&mut self, pts: &[[f64; 3]], tris: &[[usize; 3]], n: [f64; 3]) {
        let base = self.pos.len() as u32;
        for p in pts {
            // y-up: (x, y, z) -> (x, z, -y)
            self.pos.push([p[0] as f32, p[2] as f32, -p[1] as f32]);
            self.nrm.push([n[0] as f32, n[2] as f32, -n[1] as f32]);
        }
        for t in tris {
            self.idx.extend(t.iter().map(|&k| base + k as u32));
        }
    }

    /// A prism over a counter-clockwise polygon from `z0` to `z1`.
    fn prism(&mut self, poly: &[[f64; 2]], z0: f64, z1: f64) {
        let tris = triangulate(poly);
        let top: Vec<[f64; 3]> = poly.iter().map(|p| [p[0], p[1], z1]).collect();
        self.face(&top, &tris, [0.0, 0.0, 1.0]);
        let bottom: Vec<[f64; 3]> = poly.iter().map(|p| [p[0], p[1], z0]).collect();
        let flipped: Vec<[usize; 3]> = tris.iter().map(|t| [t[0], t[2], t[1]]).collect();
        self.face(&bottom, &flipped, [0.0, 0.0, -1.0]);
        let n = poly.len();
        for k in 0..n {
            let (a, b) = (poly[k], poly[(k + 1) % n]);
            let len = geom::dist(a, b).max(1e-12);
            let nrm = [(b[1] - a[1]) / len, -(b[0] - a[0]) / len, 0.0];
            let quad = [
                [a[0], a[1], z0],
                [b[0], b[1], z0],
                [b[0], b[1], z1],
                [a[0], a[1], z1],
            ];
            self.face(&quad, &[[0, 1, 2], [0, 2, 3]], nrm);
        }
    }
}

/// Ear clipping of a simple counter-clockwise polygon.
pub fn triangulate(poly: &[[f64; 2]]) -> Vec<[usize; 3]> {
    let mut idx: Vec<usize> = (0..poly.len()).collect();
    let mut out = Vec::new();
    let cross = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    };
    let mut guard = 0;
    while idx.len() > 3 && guard < 10_000 {
        guard += 1;
        let n = idx.len();
        let mut clipped = false;
        for k in 0..n {
            let (i0, i1, i2) = (idx[(k + n - 1) % n], idx[k], idx[(k + 1) % n]);
            let (a, b, c) = (poly[i0], poly[i1], poly[i2]);
            if cross(a, b, c) <= 1e-12 {
                continue;
            }
            let inside = idx.iter().any(|&j| {
                j != i0 && j != i1 && j != i2 && {
                    let p = poly[j];
                    cross(a, b, p) > 1e-12 && cross(b, c, p) > 1e-12 && cross(c, a, p) > 1e-12
                }
            });
            if !inside {
                out.push([i0, i1, i2]);
                idx.remove(k);
                clipped = true;
                break;
            }
        }
        if !clipped {
            // Collinear leftovers: drop a vertex on a straight run.
            let n = idx.len();
            if let Some(k) = (0..n).find(|&k| {
                cross(
                    poly[idx[(k + n - 1) % n]],
                    poly[idx[k]],
                    poly[idx[(k + 1) % n]],
                )
                .abs()
                    <= 1e-12
            }) {
                idx.remove(k);
            } else {
                break;
            }
        }
    }
    if idx.len() == 3 {
        out.push([idx[0], idx[1], idx[2]]);
    }
    out
}

/// Compact JSON of a value, as `serde_json` writes it, onto `out`.
fn write_json(out: &mut Vec<u8>, v: &serde_json::Value) {
    // Writing into a Vec fails on nothing, and a Value has only string keys.
    serde_json::to_writer(out, v).expect("json");
}

/// A JSON array written element by element, so that a large model's document never sits in
/// memory as a tree of values (several hundred bytes an element) but as its text.
#[derive(Default)]
struct Array {
    text: Vec<u8>,
    len: usize,
}

impl Array {
    /// Appends an element; returns its index.
    fn push(&mut self, v: serde_json::Value) -> usize {
        self.text.push(if self.len == 0 { b'[' } else { b',' });
        write_json(&mut self.text, &v);
        self.len += 1;
        self.len - 1
    }

    fn finish_into(self, out: &mut Vec<u8>) {
        if self.len == 0 {
            out.push(b'[');
        }
        out.extend_from_slice(&self.text);
        out.push(b']');
    }
}

fn pad(v: &mut Vec<u8>, with: u8) {
    while !v.len().is_multiple_of(4) {
        v.push(with);
    }
}

/// The `.glb` bytes of a model, [sanitized](crate::sanitize) first.
pub fn write(m: &Model) -> Vec<u8> {
    let clean = crate::sanitize::sanitize(m);
    let m = &clean.model;
    let place = Placement::of(m);
    let mut bin: Vec<u8> = Vec::new();
    let mut accessors = Array::default();
    let mut views = Array::default();
    let mut meshes = Array::default();
    let mut nodes = Array::default();
    let mut materials = vec![
        serde_json::json!({"name": "exterior wall", "pbrMetallicRoughness": {"baseColorFactor": [0.35, 0.35, 0.37, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.9}}),
        serde_json::json!({"name": "interior wall", "pbrMetallicRoughness": {"baseColorFactor": [0.72, 0.72, 0.72, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.9}}),
    ];
    let slab_material = materials.len() + SPACE_COLOURS.len();
    for (k, c) in SPACE_COLOURS.iter().enumerate() {
        materials.push(serde_json::json!({"name": format!("space {k}"), "alphaMode": "BLEND", "doubleSided": true,
            "pbrMetallicRoughness": {"baseColorFactor": [c[0], c[1], c[2], 0.35], "metallicFactor": 0.0, "roughnessFactor": 1.0}}));
    }
    let mut push = |name: &str, mesh: Mesh, material: usize| {
        let mut add_view = |bytes: &[u8], target: u32| {
            let offset = bin.len();
            bin.extend_from_slice(bytes);
            pad(&mut bin, 0);
            views.push(serde_json::json!({"buffer": 0, "byteOffset": offset, "byteLength": bytes.len(), "target": target}))
        };
        let pos: Vec<u8> = mesh
            .pos
            .iter()
            .flat_map(|p| p.iter().flat_map(|v| v.to_le_bytes()))
            .collect();
        let nrm: Vec<u8> = mesh
            .nrm
            .iter()
            .flat_map(|p| p.iter().flat_map(|v| v.to_le_bytes()))
            .collect();
        let idx: Vec<u8> = mesh.idx.iter().flat_map(|v| v.to_le_bytes()).collect();
        let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
        for p in &mesh.pos {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let vp = add_view(&pos, 34962);
        let vn = add_view(&nrm, 34962);
        let vi = add_view(&idx, 34963);
        let a = accessors.len;
        accessors.push(serde_json::json!({"bufferView": vp, "componentType": 5126, "count": mesh.pos.len(), "type": "VEC3", "min": lo, "max": hi}));
        accessors.push(serde_json::json!({"bufferView": vn, "componentType": 5126, "count": mesh.nrm.len(), "type": "VEC3"}));
        accessors.push(serde_json::json!({"bufferView": vi, "componentType": 5125, "count": mesh.idx.len(), "type": "SCALAR"}));
        let mesh = meshes.push(serde_json::json!({"name": name, "primitives": [{"attributes": {"POSITION": a, "NORMAL": a + 1}, "indices": a + 2, "material": material}]}));
        nodes.push(serde_json::json!({"name": name, "mesh": mesh}));
    };
    let z0 = place.origin[2];
    let openings = m.openings_by_wall();
    for w in &m.walls {
        let (a, b) = (place.local(w.axis[0]), place.local(w.axis[1]));
        let len = geom::dist(a, b).max(1e-9);
        let u = [(b[0] - a[0]) / len, (b[1] - a[1]) / len];
        let n = [-u[1] * w.thickness / 2.0, u[0] * w.thickness / 2.0];
        // One box per solid part: the wall with its doors' and windows' holes.
        let mut mesh = Mesh::default();
        let own = openings.get(w.id.as_str()).map_or(&[][..], |v| &v[..]);
        for [s0, s1, h0, h1] in w.pieces(own) {
            let (p, q) = (
                [a[0] + u[0] * s0, a[1] + u[1] * s0],
                [a[0] + u[0] * s1, a[1] + u[1] * s1],
            );
            let poly = vec![
                [p[0] - n[0], p[1] - n[1]],
                [q[0] - n[0], q[1] - n[1]],
                [q[0] + n[0], q[1] + n[1]],
                [p[0] + n[0], p[1] + n[1]],
            ];
            let base = w.base_elevation - z0;
            mesh.prism(&poly, base + h0, base + h1);
        }
        if mesh.pos.is_empty() {
            continue;
        }
        push(
            &w.id,
            mesh,
            if w.kind == WallKind::Exterior { 0 } else { 1 },
        );
    }
    for (k, s) in m.spaces.iter().enumerate() {
        let poly: Vec<[f64; 2]> = s.polygon.iter().map(|p| place.local(*p)).collect();
        let mut mesh = Mesh::default();
        mesh.prism(
            &poly,
            s.floor_elevation - z0,
            s.floor_elevation - z0 + s.height,
        );
        push(&s.id, mesh, 2 + k % SPACE_COLOURS.len());
    }
    // Slabs, after the spaces (so that the materials of files without slabs stay as they were).
    for sl in &m.slabs {
        let poly: Vec<[f64; 2]> = sl.polygon.iter().map(|p| place.local(*p)).collect();
        let mut mesh = Mesh::default();
        mesh.prism(&poly, sl.top - sl.thickness - z0, sl.top - z0);
        if !mesh.pos.is_empty() {
            push(&sl.id, mesh, slab_material);
        }
    }
    if !m.slabs.is_empty() {
        materials.push(serde_json::json!({"name": "slab", "pbrMetallicRoughness": {"baseColorFactor": [0.62, 0.6, 0.56, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.9}}));
    }
    // Columns last, their material only when there are some.
    let column_material = materials.len();
    for c in &m.columns {
        let poly: Vec<[f64; 2]> = c.polygon.iter().map(|p| place.local(*p)).collect();
        let mut mesh = Mesh::default();
        mesh.prism(
            &poly,
            c.base_elevation - z0,
            c.base_elevation - z0 + c.height,
        );
        if !mesh.pos.is_empty() {
            push(&c.id, mesh, column_material);
        }
    }
    if !m.columns.is_empty() {
        materials.push(serde_json::json!({"name": "column", "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.48, 0.45, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.9}}));
    }
    // The document's keys in the order serde_json writes a map's (sorted), the large arrays
    // as they were written. glTF allows no empty array and no empty buffer: an empty model is a
    // scene without nodes.
    let asset = serde_json::json!({"version": "2.0", "generator": concat!("spacewise ", env!("CARGO_PKG_VERSION"))});
    let mut json = Vec::new();
    if nodes.len == 0 {
        json.extend_from_slice(b"{\"asset\":");
        write_json(&mut json, &asset);
        json.extend_from_slice(b",\"scene\":0,\"scenes\":[{}]}");
    } else {
        let scenes = serde_json::json!([{"nodes": (0..nodes.len).collect::<Vec<_>>()}]);
        json.extend_from_slice(b"{\"accessors\":");
        accessors.finish_into(&mut json);
        json.extend_from_slice(b",\"asset\":");
        write_json(&mut json, &asset);
        json.extend_from_slice(b",\"bufferViews\":");
        views.finish_into(&mut json);
        json.extend_from_slice(b",\"buffers\":");
        write_json(&mut json, &serde_json::json!([{"byteLength": bin.len()}]));
        json.extend_from_slice(b",\"materials\":");
        write_json(&mut json, &serde_json::Value::from(materials));
        json.extend_from_slice(b",\"meshes\":");
        meshes.finish_into(&mut json);
        json.extend_from_slice(b",\"nodes\":");
        nodes.finish_into(&mut json);
        json.extend_from_slice(b",\"scene\":0,\"scenes\":");
        write_json(&mut json, &scenes);
        json.push(b'}');
    }
    pad(&mut json, b' ');
    let bin_chunk = if bin.is_empty() { 0 } else { 8 + bin.len() };
    let total = 12 + 8 + json.len() + bin_chunk;
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    if !bin.is_empty() {
        out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(&bin);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangulates_an_l() {
        let l = vec![
            [0.0, 0.0],
            [8.0, 0.0],
            [8.0, 4.0],
            [4.0, 4.0],
            [4.0, 6.0],
            [0.0, 6.0],
        ];
        let t = triangulate(&l);
        assert_eq!(t.len(), 4);
        let area: f64 = t
            .iter()
            .map(|t| geom::area(&[l[t[0]], l[t[1]], l[t[2]]]))
            .sum();
        assert!((area - 40.0).abs() < 1e-9);
    }

    #[test]
    fn glb_layout() {
        let mut m = Model::default();
        m.spaces.push(spacewise_model::Space::new(
            "S1",
            spacewise_model::Label::Int(1),
            vec![[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]],
            0.0,
            2.7,
        ));
        let g = write(&m);
        assert_eq!(&g[0..4], b"glTF");
        assert_eq!(
            u32::from_le_bytes(g[8..12].try_into().unwrap()) as usize,
            g.len()
        );
        let jl = u32::from_le_bytes(g[12..16].try_into().unwrap()) as usize;
        let doc: serde_json::Value = serde_json::from_slice(&g[20..20 + jl]).unwrap();
        assert_eq!(doc["nodes"][0]["name"], "S1");
        assert_eq!(doc["accessors"][0]["max"][1], 2.7f32 as f64);
    }
}
