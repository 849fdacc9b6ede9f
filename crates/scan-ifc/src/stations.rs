//! Where the scanner stands: in every space, at the pole of inaccessibility of its
//! footprint (the inside point farthest from its outline), more stations in big spaces
//! spread as far from each other as the footprint allows; or where a file says.

use crate::{ScanError, ScanOptions, Station};
use spacewise_model::{geom, Model};

/// Grid cells along a footprint's longer side when its inside points are looked for.
const CELLS: f64 = 60.0;
/// At most this many stations in one space.
const MAX_PER_SPACE: usize = 6;

/// Distance from `p` to the segment `a`–`b`.
fn to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let s = if l2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    geom::dist(p, [a[0] + s * dx, a[1] + s * dy])
}

/// Distance from `p` to the outline of `poly`.
fn to_outline(poly: &[[f64; 2]], p: [f64; 2]) -> f64 {
    (0..poly.len())
        .map(|i| to_segment(p, poly[i], poly[(i + 1) % poly.len()]))
        .fold(f64::INFINITY, f64::min)
}

/// The grid points inside `poly`, each with its distance to the outline, in grid order, and
/// the grid's cell.
fn inside(poly: &[[f64; 2]]) -> (Vec<([f64; 2], f64)>, f64) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in poly {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let cell = ((hi[0] - lo[0]).max(hi[1] - lo[1]) / CELLS).max(0.02);
    if !cell.is_finite() {
        return (Vec::new(), cell);
    }
    let (nx, ny) = (
        ((hi[0] - lo[0]) / cell).ceil() as usize,
        ((hi[1] - lo[1]) / cell).ceil() as usize,
    );
    let mut v = Vec::new();
    for j in 0..ny.max(1) {
        for i in 0..nx.max(1) {
            let p = [
                lo[0] + (i as f64 + 0.5) * cell,
                lo[1] + (j as f64 + 0.5) * cell,
            ];
            if geom::contains(poly, p) {
                v.push((p, to_outline(poly, p)));
            }
        }
    }
    (v, cell)
}

/// The stations of a footprint: its pole of inaccessibility first, then (one per
/// `area_per_station` m², at most [`MAX_PER_SPACE`]) each the inside point farthest from
/// the stations before it among those at least half the pole's clearance (up to 0.5 m) from
/// the outline. Empty for a footprint with no inside point.
pub fn footprint_stations(poly: &[[f64; 2]], area_per_station: f64) -> Vec<[f64; 2]> {
    let (cand, cell) = inside(poly);
    let Some(clear) = cand.iter().map(|c| c.1).reduce(f64::max) else {
        return Vec::new();
    };
    // the pole: of the points within half a cell of the greatest clearance (a ridge in a
    // rectangle), the one nearest their mean
    let ridge: Vec<[f64; 2]> = cand
        .iter()
        .filter(|c| c.1 >= clear - cell / 2.0)
        .map(|c| c.0)
        .collect();
    let k = ridge.len() as f64;
    let mean = ridge
        .iter()
        .fold([0.0, 0.0], |m, p| [m[0] + p[0] / k, m[1] + p[1] / k]);
    let pole = ridge
        .iter()
        .copied()
        .fold(None, |b: Option<[f64; 2]>, p| match b {
            Some(b) if geom::dist(b, mean) <= geom::dist(p, mean) => Some(b),
            _ => Some(p),
        })
        .unwrap_or(mean);
    let n = ((geom::area(poly) / area_per_station).ceil() as usize).clamp(1, MAX_PER_SPACE);
    let min_clear = (clear / 2.0).min(0.5);
    let mut chosen = vec![pole];
    while chosen.len() < n {
        let far = cand
            .iter()
            .filter(|c| c.1 >= min_clear)
            .map(|c| {
                let d = chosen
                    .iter()
                    .map(|s| geom::dist(*s, c.0))
                    .fold(f64::INFINITY, f64::min);
                (c.0, d)
            })
            .fold(None, |b: Option<([f64; 2], f64)>, c| match b {
                Some(b) if b.1 >= c.1 => Some(b),
                _ => Some(c),
            });
        match far {
            // a second station closer than 2 m to another sees nothing new
            Some((p, d)) if d >= 2.0 => chosen.push(p),
            _ => break,
        }
    }
    chosen
}

/// The scanner's height over a space's floor: `o.station_height`, or 60 % of a low space.
fn height_in(space_height: f64, o: &ScanOptions) -> f64 {
    if space_height > 0.0 {
        o.station_height.min(0.6 * space_height)
    } else {
        o.station_height
    }
}

/// The default stations of a model: in every space ([`footprint_stations`], at
/// `o.station_height` over its floor); a model without spaces gets one per storey at the
/// centre of its walls' extent, labelling no space. Also what was odd, one line each.
pub fn default_stations(model: &Model, o: &ScanOptions) -> (Vec<Station>, Vec<String>) {
    let mut out = Vec::new();
    let mut notes = Vec::new();
    for (k, s) in model.spaces.iter().enumerate() {
        let at = footprint_stations(&s.polygon, o.area_per_station);
        if at.is_empty() {
            notes.push(format!(
                "space {} ({}): its footprint has no inside point: no station",
                s.id, s.source_label
            ));
        }
        let z = s.floor_elevation + height_in(s.height, o);
        out.extend(at.into_iter().map(|p| Station {
            p: [p[0], p[1], z],
            space: Some(k),
        }));
    }
    // a model without spaces: a station at the centre of each storey's walls (a storey
    // without spaces in a model with some is not scanned: no space, no station)
    let storeys: Vec<Option<String>> = if !model.spaces.is_empty() {
        Vec::new()
    } else if model.storeys.is_empty() {
        vec![None]
    } else {
        model.storeys.iter().map(|s| Some(s.name.clone())).collect()
    };
    let mut bare = Vec::new();
    for st in storeys {
        let walls: Vec<_> = model
            .walls
            .iter()
            .filter(|w| st.is_none() || w.storey == st)
            .collect();
        if walls.is_empty() {
            continue;
        }
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        let mut base = f64::INFINITY;
        for w in &walls {
            for p in w.axis {
                for k in 0..2 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
            base = base.min(w.base_elevation);
        }
        let tall = walls.iter().map(|w| w.height).fold(0.0, f64::max);
        out.push(Station {
            p: [
                (lo[0] + hi[0]) / 2.0,
                (lo[1] + hi[1]) / 2.0,
                base + height_in(tall, o),
            ],
            space: None,
        });
        bare.push(st.unwrap_or_else(|| "the model".into()));
    }
    if !bare.is_empty() {
        notes.push(format!(
            "the model has no IfcSpace: a station at the centre of the walls of {}, its points labelling no space",
            bare.join(", ")
        ));
    }
    (out, notes)
}

/// The space (index into `model.spaces`) a station at `p` stands in: its footprint holds
/// `p` in plan and `p` is within its floor and ceiling (0.5 m below its floor allowed);
/// the smallest of several.
pub fn space_at(model: &Model, p: [f64; 3]) -> Option<usize> {
    model
        .spaces
        .iter()
        .enumerate()
        .filter(|(_, s)| {
            geom::contains(&s.polygon, [p[0], p[1]])
                && p[2] >= s.floor_elevation - 0.5
                && (s.height <= 0.0 || p[2] <= s.floor_elevation + s.height)
        })
        .min_by(|a, b| geom::area(&a.1.polygon).total_cmp(&geom::area(&b.1.polygon)))
        .map(|(k, _)| k)
}

/// Stations at the given points (a `--stations` file), each in the space it stands in;
/// a point outside `bounds` (min and max corners, world) by more than 1 m is an error.
pub fn stations_at(
    model: &Model,
    points: &[[f64; 3]],
    bounds: ([f64; 3], [f64; 3]),
) -> Result<Vec<Station>, ScanError> {
    points
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let (lo, hi) = bounds;
            if (0..3).any(|i| !(p[i] >= lo[i] - 1.0 && p[i] <= hi[i] + 1.0)) {
                return Err(ScanError::StationOutside {
                    index: k + 1,
                    at: *p,
                    lo,
                    hi,
                });
            }
            Ok(Station {
                p: *p,
                space: space_at(model, *p),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pole_inside_an_l_and_more_stations_in_big_rooms() {
        // an L: its centroid (2.3, 2.3) lies in the notch's corner region; the pole does not
        let l = [
            [0.0, 0.0],
            [6.0, 0.0],
            [6.0, 2.0],
            [2.0, 2.0],
            [2.0, 6.0],
            [0.0, 6.0],
        ];
        let s = footprint_stations(&l, 100.0);
        assert_eq!(s.len(), 1);
        assert!(geom::contains(&l, s[0]));
        assert!(to_outline(&l, s[0]) > 0.9, "{:?}", s[0]);
        // a hall 20 × 8 m: 160 m² at 40 m² a station is 4, far apart, all inside
        let hall = [[0.0, 0.0], [20.0, 0.0], [20.0, 8.0], [0.0, 8.0]];
        let s = footprint_stations(&hall, 40.0);
        assert_eq!(s.len(), 4, "{s:?}");
        for (i, a) in s.iter().enumerate() {
            assert!(geom::contains(&hall, *a));
            for b in &s[i + 1..] {
                assert!(geom::dist(*a, *b) > 4.0, "{s:?}");
            }
        }
        assert_eq!(footprint_stations(&hall, 40.0), s, "deterministic");
        assert!(footprint_stations(&[], 40.0).is_empty());
    }

    #[test]
    fn a_model_without_spaces_is_scanned_from_its_storeys_walls() {
        let wall = |a: [f64; 2], b: [f64; 2], storey: &str, base: f64| spacewise_model::Wall {
            id: format!("{a:?}"),
            axis: [a, b],
            thickness: 0.2,
            height: 2.5,
            base_elevation: base,
            kind: spacewise_model::WallKind::Exterior,
            spaces: Vec::new(),
            evidence: None,
            storey: Some(storey.into()),
        };
        let mut m = Model::default();
        for (k, (name, z)) in [("Ground", 0.0), ("Upper", 3.0), ("Empty", 6.0)]
            .into_iter()
            .enumerate()
        {
            m.storeys.push(spacewise_model::Storey {
                index: k,
                name: name.into(),
                elevation: z,
                height: 2.5,
            });
        }
        m.walls.push(wall([0.0, 0.0], [8.0, 0.0], "Ground", 0.0));
        m.walls.push(wall([0.0, 0.0], [0.0, 4.0], "Ground", 0.0));
        m.walls.push(wall([0.0, 0.0], [2.0, 2.0], "Upper", 3.0));
        let (st, notes) = default_stations(&m, &ScanOptions::default());
        let at: Vec<[f64; 3]> = st.iter().map(|s| s.p).collect();
        assert_eq!(at, [[4.0, 2.0, 1.5], [1.0, 1.0, 4.5]], "{notes:?}");
        assert!(st.iter().all(|s| s.space.is_none()));
        assert_eq!(notes.len(), 1, "{notes:?}");
        assert!(notes[0].contains("Ground, Upper"), "{notes:?}");
        assert!(default_stations(&Model::default(), &ScanOptions::default())
            .0
            .is_empty());
    }
}
