//! The ray caster: every triangle of the scene in a bounding volume hierarchy (`bvh`, SAH),
//! the nearest hit of a ray found by visiting the boxes it meets nearest first (its
//! `nearest_traverse_iterator`) and testing their triangles from both sides (a model's
//! faces are not all wound outwards), until the next box begins beyond the nearest hit.

use bvh::aabb::{Aabb, Bounded};
use bvh::bounding_hierarchy::BHShape;
use bvh::bvh::Bvh;
use bvh::ray::Ray;
use nalgebra::{Point3, Vector3};

/// One triangle of the scene, in the scene's frame (world less [`Scene::origin`]).
#[derive(Debug, Clone)]
struct Tri {
    v: [Point3<f64>; 3],
    /// The mesh it belongs to.
    mesh: u32,
    node: usize,
}

/// Boxes of flat triangles are padded by this (m), so that no box has a zero side.
const PAD: f64 = 1e-6;

impl Bounded<f64, 3> for Tri {
    fn aabb(&self) -> Aabb<f64, 3> {
        let mut lo = self.v[0];
        let mut hi = self.v[0];
        for p in &self.v[1..] {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let pad = Vector3::new(PAD, PAD, PAD);
        Aabb::with_bounds(lo - pad, hi + pad)
    }
}

impl BHShape<f64, 3> for Tri {
    fn set_bh_node_index(&mut self, index: usize) {
        self.node = index;
    }

    fn bh_node_index(&self) -> usize {
        self.node
    }
}

/// What a ray hit first.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Distance along the ray (its direction a unit vector), m.
    pub t: f64,
    /// The mesh hit (the index it was given to [`Scene::new`]).
    pub mesh: u32,
    /// The triangle's unit normal, turned to face the ray's origin.
    pub normal: [f64; 3],
}

/// A mesh: its vertices (world) and triangles (indices into them).
pub type Mesh<'a> = (&'a [[f64; 3]], &'a [[u32; 3]]);

/// Triangles to cast rays against.
pub struct Scene {
    /// World coordinates of the scene's frame's origin (the meshes' centre), so that the
    /// hierarchy works near zero whatever the model's coordinates.
    pub origin: [f64; 3],
    tris: Vec<Tri>,
    bvh: Option<Bvh<f64, 3>>,
}

impl Scene {
    /// The scene of `meshes`, each its vertices (world) and triangles (indices into them);
    /// a mesh's index in the list is what [`Hit::mesh`] names. Degenerate triangles and
    /// indices out of range are left out.
    pub fn new(meshes: &[Mesh]) -> Scene {
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for v in meshes.iter().flat_map(|m| m.0.iter()) {
            for k in 0..3 {
                lo[k] = lo[k].min(v[k]);
                hi[k] = hi[k].max(v[k]);
            }
        }
        let origin: [f64; 3] = std::array::from_fn(|k| {
            if lo[k] <= hi[k] {
                ((lo[k] + hi[k]) / 2.0).round()
            } else {
                0.0
            }
        });
        let mut tris = Vec::new();
        for (m, (v, t)) in meshes.iter().enumerate() {
            let at = |i: u32| {
                v.get(i as usize)
                    .map(|p| Point3::new(p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]))
            };
            for tri in t.iter() {
                let (Some(a), Some(b), Some(c)) = (at(tri[0]), at(tri[1]), at(tri[2])) else {
                    continue;
                };
                let area = (b - a).cross(&(c - a)).norm();
                if area.is_nan() || area <= 1e-12 {
                    continue;
                }
                tris.push(Tri {
                    v: [a, b, c],
                    mesh: m as u32,
                    node: 0,
                });
            }
        }
        let bvh = (!tris.is_empty()).then(|| Bvh::build(&mut tris));
        Scene { origin, tris, bvh }
    }

    /// How many triangles it holds.
    pub fn len(&self) -> usize {
        self.tris.len()
    }

    pub fn is_empty(&self) -> bool {
        self.tris.is_empty()
    }

    /// The nearest hit of the ray from `o` (world) along the unit vector `d` between `t0` and
    /// `t1` (m), if any.
    pub fn first_hit(&self, o: [f64; 3], d: [f64; 3], t0: f64, t1: f64) -> Option<Hit> {
        let bvh = self.bvh.as_ref()?;
        let p = Point3::new(
            o[0] - self.origin[0],
            o[1] - self.origin[1],
            o[2] - self.origin[2],
        );
        let ray = Ray::new(p, Vector3::new(d[0], d[1], d[2]));
        let mut best: Option<(f64, &Tri)> = None;
        for tri in bvh.nearest_traverse_iterator(&ray, &self.tris) {
            let reach = best.map_or(t1, |b| b.0);
            match ray.intersection_slice_for_aabb(&tri.aabb()) {
                Some((enter, _)) if enter > reach => break,
                None => continue,
                _ => {}
            }
            if let Some(t) = crossing(&ray, &tri.v) {
                if t > t0 && t < reach {
                    best = Some((t, tri));
                }
            }
        }
        let (t, tri) = best?;
        let n = (tri.v[1] - tri.v[0])
            .cross(&(tri.v[2] - tri.v[0]))
            .normalize();
        let n = if n.dot(&ray.direction) > 0.0 { -n } else { n };
        Some(Hit {
            t,
            mesh: tri.mesh,
            normal: [n.x, n.y, n.z],
        })
    }
}

/// Where the ray crosses the triangle, from either side (Möller-Trumbore without culling).
fn crossing(ray: &Ray<f64, 3>, v: &[Point3<f64>; 3]) -> Option<f64> {
    let (e1, e2) = (v[1] - v[0], v[2] - v[0]);
    let p = ray.direction.cross(&e2);
    let det = e1.dot(&p);
    if det.abs() < 1e-14 {
        return None;
    }
    let inv = 1.0 / det;
    let s = ray.origin - v[0];
    let u = s.dot(&p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(&e1);
    let w = ray.direction.dot(&q) * inv;
    if w < 0.0 || u + w > 1.0 {
        return None;
    }
    Some(e2.dot(&q) * inv)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A closed box from `lo` to `hi` as 12 triangles, wound one way or the other by `flip`.
    pub fn cuboid(lo: [f64; 3], hi: [f64; 3], flip: bool) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
        let v: Vec<[f64; 3]> = (0..8)
            .map(|k| {
                [
                    if k & 1 == 0 { lo[0] } else { hi[0] },
                    if k & 2 == 0 { lo[1] } else { hi[1] },
                    if k & 4 == 0 { lo[2] } else { hi[2] },
                ]
            })
            .collect();
        let quads = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        let mut t = Vec::new();
        for q in quads {
            let (a, b) = if flip {
                ([q[0], q[2], q[1]], [q[0], q[3], q[2]])
            } else {
                ([q[0], q[1], q[2]], [q[0], q[2], q[3]])
            };
            t.push(a);
            t.push(b);
        }
        (v, t)
    }

    #[test]
    fn a_box_room_is_hit_at_its_walls_from_inside_either_winding() {
        for flip in [false, true] {
            // a room 4 × 3 × 2.5 m, seen from (1, 1, 1.5)
            let (v, t) = cuboid([0.0, 0.0, 0.0], [4.0, 3.0, 2.5], flip);
            let s = Scene::new(&[(&v, &t)]);
            assert_eq!(s.len(), 12);
            let o = [1.0, 1.0, 1.5];
            let h = s.first_hit(o, [1.0, 0.0, 0.0], 0.0, 100.0).unwrap();
            assert!((h.t - 3.0).abs() < 1e-9, "{h:?}");
            assert!((h.normal[0] + 1.0).abs() < 1e-9, "faces the scanner: {h:?}");
            let h = s.first_hit(o, [0.0, 0.0, -1.0], 0.0, 100.0).unwrap();
            assert!((h.t - 1.5).abs() < 1e-9 && h.normal[2] > 0.99, "{h:?}");
            let h = s.first_hit(o, [0.0, 0.0, 1.0], 0.0, 100.0).unwrap();
            assert!((h.t - 1.0).abs() < 1e-9 && h.normal[2] < -0.99, "{h:?}");
            let d = [-0.6, -0.8, 0.0];
            let h = s.first_hit(o, d, 0.0, 100.0).unwrap();
            assert!((h.t - 1.25).abs() < 1e-9, "{h:?}");
            // out of reach
            assert!(s.first_hit(o, [1.0, 0.0, 0.0], 0.0, 2.9).is_none());
        }
    }

    #[test]
    fn the_nearest_of_several_solids_occludes_the_rest() {
        let (rv, rt) = cuboid([0.0, 0.0, 0.0], [10.0, 10.0, 3.0], false);
        let (bv, bt) = cuboid([4.0, 4.5, 0.0], [5.0, 5.5, 1.0], false);
        let s = Scene::new(&[(&rv, &rt), (&bv, &bt)]);
        let o = [1.0, 5.0, 0.5];
        let h = s.first_hit(o, [1.0, 0.0, 0.0], 0.0, 100.0).unwrap();
        assert_eq!(h.mesh, 1);
        assert!((h.t - 3.0).abs() < 1e-9, "{h:?}");
        // beyond the box (as glass passed through): the far wall
        let h = s.first_hit(o, [1.0, 0.0, 0.0], 3.0 + 1e-4, 100.0).unwrap();
        assert_eq!(h.mesh, 1, "the box's back face");
        assert!((h.t - 4.0).abs() < 1e-9, "{h:?}");
        let h = s.first_hit(o, [1.0, 0.0, 0.0], 4.0 + 1e-4, 100.0).unwrap();
        assert_eq!(h.mesh, 0);
        assert!((h.t - 9.0).abs() < 1e-9, "{h:?}");
        // over the box
        let h = s
            .first_hit([1.0, 5.0, 1.5], [1.0, 0.0, 0.0], 0.0, 100.0)
            .unwrap();
        assert_eq!(h.mesh, 0);
    }

    #[test]
    fn far_coordinates_and_bad_triangles() {
        let (mut v, mut t) = cuboid([0.0, 0.0, 0.0], [4.0, 3.0, 2.5], false);
        for p in &mut v {
            p[0] += 700_000.0;
            p[1] += 5_300_000.0;
        }
        t.push([0, 0, 1]); // degenerate
        t.push([0, 1, 99]); // out of range
        let s = Scene::new(&[(&v, &t)]);
        assert_eq!(s.len(), 12);
        let h = s
            .first_hit([700_001.0, 5_300_001.0, 1.5], [1.0, 0.0, 0.0], 0.0, 100.0)
            .unwrap();
        assert!((h.t - 3.0).abs() < 1e-6, "{h:?}");
        assert!(Scene::new(&[])
            .first_hit([0.0; 3], [1.0, 0.0, 0.0], 0.0, 1.0)
            .is_none());
    }
}
