//! What the page is given beside the model: the thinned points (packed and base64-encoded), the
//! elements each warning names, and each model wall's misfit against a reference.

use serde::Serialize;
use spacewise_cloud::{Class, PointCloud};
use spacewise_model::Model;
use std::collections::BTreeMap;

/// An evenly thinned set of points with their classes, in world coordinates.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Points {
    pub xyz: Vec<[f64; 3]>,
    pub class: Vec<Class>,
    /// How many points the thinned set was taken from.
    pub total: usize,
}

impl Points {
    /// `max` points of `cloud` (all of them when it has fewer), evenly spaced through its order:
    /// point ⌊k·n/max⌋ for k = 0, 1, … (readers keep a file's order, so a scan stays evenly
    /// covered).
    ///
    /// ```
    /// use spacewise_cloud::{Class, PointCloud};
    /// let mut c = PointCloud::default();
    /// for i in 0..10 {
    ///     c.push([i as f64, 0.0, 0.0], Class::Wall, spacewise_cloud::NO_SPACE);
    /// }
    /// let p = spacewise_report::Points::thinned(&c, 4);
    /// assert_eq!(p.xyz.len(), 4);
    /// assert_eq!(p.xyz[1], [2.0, 0.0, 0.0]);
    /// assert_eq!(spacewise_report::Points::thinned(&c, 20).xyz.len(), 10);
    /// assert_eq!(p.total, 10);
    /// ```
    pub fn thinned(cloud: &PointCloud, max: usize) -> Points {
        let n = cloud.len();
        let idx: Vec<usize> = if n <= max {
            (0..n).collect()
        } else {
            // Point `k * n / max` for k in 0..max, stepped to without a division per point
            // (in 128 bits that was most of the thinning's cost): the quotient grows by
            // `n / max`, and by one more whenever the remainder passes `max`.
            let (step, rem) = (n / max, n % max);
            let (mut at, mut r) = (0usize, 0usize);
            (0..max)
                .map(|_| {
                    let i = at;
                    at += step;
                    r += rem;
                    if r >= max {
                        r -= max;
                        at += 1;
                    }
                    i
                })
                .collect()
        };
        Points {
            xyz: idx
                .iter()
                .map(|&i| [cloud.x[i], cloud.y[i], cloud.z[i]])
                .collect(),
            class: idx.iter().map(|&i| cloud.class[i]).collect(),
            total: n,
        }
    }

    /// No points.
    pub fn is_empty(&self) -> bool {
        self.xyz.is_empty()
    }
}

/// The points as the page reads them: coordinates quantised to 16 bits over their bounding box.
#[derive(Debug, Serialize)]
pub(crate) struct PackedPoints {
    pub count: usize,
    pub total: usize,
    /// World coordinates of quantum 0 on each axis.
    pub origin: [f64; 3],
    /// Metres per quantum on each axis.
    pub scale: [f64; 3],
    /// Class names, indexed by the class byte of each point.
    pub classes: Vec<&'static str>,
}

/// Packs points as base64 of `x: u16[n]`, `y: u16[n]`, `z: u16[n]`, `class: u8[n]`
/// (little endian). Quantising to 16 bits over a 100 m storey keeps 1.5 mm, finer than the
/// scanner's noise, at 7 bytes a point.
pub(crate) fn pack(points: &Points) -> (PackedPoints, String) {
    let n = points.xyz.len().min(points.class.len());
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in &points.xyz[..n] {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    if n == 0 {
        lo = [0.0; 3];
        hi = [0.0; 3];
    }
    let scale = [0, 1, 2].map(|k| ((hi[k] - lo[k]) / 65535.0).max(1e-4));
    let mut bytes = vec![0u8; n * 7];
    let (coords, classes) = bytes.split_at_mut(n * 6);
    for (k, column) in coords.chunks_exact_mut(n.max(1) * 2).enumerate() {
        for (b, p) in column.chunks_exact_mut(2).zip(&points.xyz[..n]) {
            let q = quantum((p[k] - lo[k]) / scale[k]);
            b.copy_from_slice(&q.to_le_bytes());
        }
    }
    for (b, c) in classes.iter_mut().zip(&points.class[..n]) {
        *b = class_index(*c);
    }
    let meta = PackedPoints {
        count: n,
        total: points.total.max(n),
        origin: lo,
        scale,
        classes: Class::ALL.iter().map(|c| c.name()).collect(),
    };
    (meta, base64(&bytes))
}

/// `v.round().clamp(0.0, 65535.0) as u16`, without the call to `round` the target's baseline
/// makes of it (no rounding instruction before SSE4.1): for `0 <= v < 65536` the whole part
/// and the fraction are exact, and a fraction of one half or more rounds up.
fn quantum(v: f64) -> u16 {
    if (0.0..65535.0).contains(&v) {
        let i = v as u32;
        (i + u32::from(v - i as f64 >= 0.5)) as u16
    } else {
        v.round().clamp(0.0, 65535.0) as u16
    }
}

fn class_index(c: Class) -> u8 {
    Class::ALL.iter().position(|k| *k == c).unwrap_or(0) as u8
}

/// Standard base64 with padding (RFC 4648), for the points embedded in the page.
pub(crate) fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = vec![b'='; bytes.len().div_ceil(3) * 4];
    for (c, o) in bytes.chunks(3).zip(out.chunks_exact_mut(4)) {
        let v = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        // The first `c.len() + 1` characters; the rest stay padding.
        for (k, ch) in o.iter_mut().enumerate().take(c.len() + 1) {
            *ch = A[(v >> (18 - 6 * k) & 63) as usize];
        }
    }
    // Only characters of the alphabet and '=': ASCII.
    String::from_utf8(out).unwrap_or_default()
}

/// The ids of the model's elements a warning names, in the model's order (spaces, walls,
/// openings): ids as written (`W3`, `S2`, `O1`), and spaces by their input label after
/// "space", "spaces", "room", "rooms" or a colon (`spaces 1 (91.0 %), 4 (88.2 %) have`,
/// `space Room 2:`).
///
/// ```
/// use spacewise_model::{Label, Model, Space};
/// let mut m = Model::default();
/// for (id, l) in [("S1", 1), ("S2", 4), ("S3", 14)] {
///     m.spaces.push(Space::new(id, Label::Int(l), vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]], 0.0, 2.5));
/// }
/// let w = "reliability below 95 %: spaces 1 (91.0 %), 4 (88.2 %) have fewer of their labelled points inside their boxes";
/// assert_eq!(spacewise_report::mentions(w, &m), ["S1", "S2"]);
/// assert_eq!(spacewise_report::mentions("S3 and W9 overlap", &m), ["S3"]);
/// ```
pub fn mentions(warning: &str, model: &Model) -> Vec<String> {
    let words: Vec<&str> = warning
        .split(|c: char| !c.is_alphanumeric() && c != '_' && c != '-')
        .filter(|w| !w.is_empty())
        .collect();
    let named = |id: &str| words.contains(&id);
    // Lists of labels: what follows a keyword, item by item (", " or " and " between them).
    let mut lists: Vec<&str> = Vec::new();
    let lower = warning.to_lowercase();
    for key in ["space ", "spaces ", "room ", "rooms ", ": "] {
        let mut from = 0;
        while let Some(k) = lower[from..].find(key) {
            let start = from + k + key.len();
            // Only where the keyword starts a word.
            let before = lower[..from + k].chars().next_back();
            if before.is_none_or(|c| !c.is_alphanumeric()) || key == ": " {
                lists.push(&warning[start..]);
            }
            from = start;
        }
    }
    let label_named = |label: &str| {
        lists.iter().any(|list| {
            list.split(", ")
                .flat_map(|item| item.split(" and "))
                .any(|item| {
                    item.strip_prefix(label).is_some_and(|rest| {
                        rest.chars().next().is_none_or(|c| !c.is_alphanumeric())
                    })
                })
        })
    };
    let mut out = Vec::new();
    for s in &model.spaces {
        if named(&s.id) || label_named(&s.source_label.to_string()) {
            out.push(s.id.clone());
        }
    }
    let ids = model
        .walls
        .iter()
        .map(|w| &w.id)
        .chain(model.openings.iter().map(|o| &o.id));
    out.extend(ids.filter(|id| named(id)).cloned());
    out
}

/// How far one model wall is from the reference wall it was matched to.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Misfit {
    /// The reference wall's id.
    pub reference: String,
    /// |Δ| length, thickness and height (m) of the match (a wall split into pieces shares one).
    pub length: f64,
    pub thickness: f64,
    pub height: f64,
    /// The largest of the three: what the plan colours.
    pub worst: f64,
}

/// Each matched model wall's misfit, by model wall id; walls absent from the map matched no
/// reference wall.
///
/// ```
/// use spacewise_eval::{Report, WallMatch};
/// let mut r: Report = spacewise_eval::evaluate(&Default::default(), &Default::default(), &Default::default());
/// r.walls.push(WallMatch { reference: "W7".into(), model: vec!["W1".into(), "W2".into()],
///     length_error: 0.02, thickness_error: 0.05, height_error: 0.0 });
/// let m = spacewise_report::misfits(&r);
/// assert_eq!(m["W2"].reference, "W7");
/// assert_eq!(m["W1"].worst, 0.05);
/// ```
pub fn misfits(scores: &spacewise_eval::Report) -> BTreeMap<String, Misfit> {
    let mut out = BTreeMap::new();
    for m in &scores.walls {
        for id in &m.model {
            out.insert(
                id.clone(),
                Misfit {
                    reference: m.reference.clone(),
                    length: m.length_error,
                    thickness: m.thickness_error,
                    height: m.height_error,
                    worst: m.length_error.max(m.thickness_error).max(m.height_error),
                },
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use spacewise_model::{Label, Space, Wall};

    #[test]
    fn base64_matches_rfc_4648_vectors() {
        for (i, o) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(i.as_bytes()), o, "{i:?}");
        }
        assert_eq!(base64(&[0xff, 0xfe, 0xfd]), "//79");
    }

    #[test]
    fn points_pack_to_seven_bytes_and_back_within_a_quantum() {
        let p = Points {
            xyz: vec![
                [690_000.0, 5_330_000.0, 480.0],
                [690_042.5, 5_330_017.25, 483.1],
                [690_010.0, 5_330_003.0, 481.0],
            ],
            class: vec![Class::Wall, Class::Floor, Class::Clutter],
            total: 30,
        };
        let (meta, b64) = pack(&p);
        assert_eq!(meta.count, 3);
        assert_eq!(meta.total, 30);
        assert_eq!(b64.len(), (3 * 7usize).div_ceil(3) * 4);
        assert_eq!(meta.origin, [690_000.0, 5_330_000.0, 480.0]);
        assert!(
            meta.scale[0] < 0.001,
            "42.5 m over 16 bits: {:?}",
            meta.scale
        );
        // Decode the second point's x by hand: bytes 2..4 of the x block.
        let bytes = decode64(&b64);
        let qx = u16::from_le_bytes([bytes[2], bytes[3]]) as f64;
        assert!((meta.origin[0] + qx * meta.scale[0] - 690_042.5).abs() <= meta.scale[0]);
        let classes = &bytes[18..21];
        assert_eq!(meta.classes[classes[1] as usize], "floor");
        assert_eq!(meta.classes[classes[2] as usize], "clutter");
    }

    fn decode64(s: &str) -> Vec<u8> {
        const A: &str = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        let v: Vec<u32> = s
            .bytes()
            .filter(|&b| b != b'=')
            .map(|b| A.find(b as char).unwrap() as u32)
            .collect();
        let mut out = Vec::new();
        for c in v.chunks(4) {
            let mut n = 0;
            for (k, x) in c.iter().enumerate() {
                n |= x << (18 - 6 * k);
            }
            out.extend_from_slice(&n.to_be_bytes()[1..c.len()]);
        }
        out
    }

    #[test]
    fn quanta_are_rounded_as_round_does() {
        for v in [
            0.0,
            0.49999999999999994,
            0.5,
            1.5,
            2.5,
            3.4999,
            65534.5,
            65534.49,
            65535.0,
            70000.0,
            -0.4,
            -3.0,
            1e-300,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            assert_eq!(quantum(v), v.round().clamp(0.0, 65535.0) as u16, "{v}");
        }
        for k in 0..100_000 {
            let v = k as f64 * 0.6553 + 0.000_1 * (k % 7) as f64;
            assert_eq!(quantum(v), v.round().clamp(0.0, 65535.0) as u16, "{v}");
        }
    }

    #[test]
    fn thinning_keeps_the_points_k_n_over_max() {
        let mut c = PointCloud::default();
        for i in 0..1000 {
            c.push([i as f64, 0.0, 0.0], Class::Wall, spacewise_cloud::NO_SPACE);
        }
        for max in [1, 3, 7, 333, 999, 1000, 5000] {
            let got: Vec<f64> = Points::thinned(&c, max).xyz.iter().map(|p| p[0]).collect();
            let want: Vec<f64> = if max >= 1000 {
                (0..1000).map(|i| i as f64).collect()
            } else {
                (0..max).map(|k| (k * 1000 / max) as f64).collect()
            };
            assert_eq!(got, want, "max {max}");
        }
    }

    #[test]
    fn no_points_pack_to_nothing() {
        let (meta, b64) = pack(&Points::default());
        assert_eq!((meta.count, b64.as_str()), (0, ""));
    }

    fn model() -> Model {
        let mut m = Model::default();
        for (id, l) in [
            ("S1", Label::Int(1)),
            ("S2", Label::Int(12)),
            ("S3", Label::Text("Room 2".into())),
        ] {
            m.spaces.push(Space::new(
                id,
                l,
                vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]],
                0.0,
                2.5,
            ));
        }
        m.walls.push(Wall {
            id: "W3".into(),
            axis: [[0.0, 0.0], [1.0, 0.0]],
            thickness: 0.2,
            height: 2.5,
            base_elevation: 0.0,
            kind: Default::default(),
            spaces: vec![],
            evidence: None,
            storey: None,
        });
        m
    }

    #[test]
    fn warnings_name_spaces_by_label_and_elements_by_id() {
        let m = model();
        assert_eq!(
            mentions("space 12: no ceiling or wall points above the room", &m),
            ["S2"]
        );
        assert_eq!(
            mentions(
                "spaces of the cloud missing from the adjacency matrix: 1, 12",
                &m
            ),
            ["S1", "S2"]
        );
        assert_eq!(
            mentions("space Room 2 has only 3 labelled points", &m),
            ["S3"]
        );
        assert_eq!(mentions("W3 is assumed 0.30 m thick", &m), ["W3"]);
        // A number that is not after a keyword, or a label that only starts one, names nothing.
        assert!(mentions("reliability below 95 %", &m).is_empty());
        assert!(mentions("space 123 is left out", &m).is_empty());
        assert!(mentions("W31 and subspace 1", &m).is_empty());
    }
}
