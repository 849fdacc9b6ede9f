//! A top view of a model, like the thesis's Figure 4.3: the points lightly, rooms filled and
//! tagged with their labels and areas, walls drawn with their thickness and ids, cut at 1 m as
//! architects draw plans: doors as gaps with their leaf and swing arc, windows as a thin double
//! line across the gap.

use spacewise_cloud::{Class, PointCloud, Points};
use spacewise_model::{Model, Space};
use std::collections::BTreeMap;
use std::fmt::Write;

const FILLS: [&str; 8] = [
    "#cfe8ff", "#ffe4c4", "#d8f5d0", "#f7d6e6", "#fff3b0", "#e0d8ff", "#d0f0f0", "#f0e0d0",
];

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Height above a wall's base at which the plan cuts it (m): doors and windows show as gaps.
const PLAN_CUT: f64 = 1.0;

/// Whether a door's leaf swings to the wall's left (the side of `n`): the side with a space of
/// the door there (`spaces`: the model's spaces by id; a door naming none looks in them all).
fn door_side(
    m: &Model,
    spaces: &BTreeMap<&str, Vec<&Space>>,
    o: &spacewise_model::Opening,
    centre: [f64; 2],
    n: [f64; 2],
) -> bool {
    let nl = n[0].hypot(n[1]).max(1e-9);
    let probe = |side: f64| {
        let d = nl + 0.3;
        [
            centre[0] + n[0] / nl * d * side,
            centre[1] + n[1] / nl * d * side,
        ]
    };
    let inside = |p: [f64; 2]| {
        if o.spaces.is_empty() {
            m.spaces
                .iter()
                .any(|s| spacewise_model::geom::contains(&s.polygon, p))
        } else {
            o.spaces
                .iter()
                .filter_map(|id| spaces.get(id.as_str()))
                .flatten()
                .any(|s| spacewise_model::geom::contains(&s.polygon, p))
        }
    };
    inside(probe(1.0)) || !inside(probe(-1.0))
}

/// The SVG document; `cloud` (optional) is drawn thinned to at most `max_points` points.
///
/// ```
/// let svg = spacewise_export::svg::plan(&spacewise_model::Model::default(), None, 0);
/// assert!(svg.starts_with("<svg"));
/// ```
///
/// A model of several storeys gets a page per storey, side by side from the lowest, each
/// titled with its storey's name and elevation and drawn over the points of its storey.
pub fn plan(model: &Model, cloud: Option<&PointCloud>, max_points: usize) -> String {
    plan_of(model, cloud.map(PointCloud::view), max_points)
}

/// [`plan`] of borrowed points (a cloud's columns wherever they live).
pub fn plan_of(model: &Model, cloud: Option<Points<'_>>, max_points: usize) -> String {
    let clean = crate::sanitize::sanitize(model);
    let model = &clean.model;
    if model.storeys.len() <= 1 {
        return page(model, cloud, max_points, &|_| true).0;
    }
    let n = model.storeys.len();
    let mut pages = Vec::new();
    for (k, st) in model.storeys.iter().enumerate() {
        let part = model.storey_part(&st.name);
        let lo = if k == 0 {
            f64::NEG_INFINITY
        } else {
            st.elevation - 0.1
        };
        let hi = model
            .storeys
            .get(k + 1)
            .map_or(f64::INFINITY, |s| s.elevation - 0.1);
        let keep = move |z: f64| z >= lo && z < hi;
        let (doc, w, h) = page(&part, cloud, max_points / n, &keep);
        let title = format!("{} ({:+.2} m)", st.name, st.elevation);
        pages.push((doc, w, h, title));
    }
    let gap = 40.0;
    let top = 44.0;
    let width: f64 = pages.iter().map(|p| p.1).sum::<f64>() + gap * (n - 1) as f64;
    let height = pages.iter().map(|p| p.2).fold(0.0, f64::max) + top;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.1} {height:.1}" font-family="sans-serif">"##
    );
    s.push_str("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
    let mut x = 0.0;
    for (doc, w, _, title) in &pages {
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="30" font-size="24" font-weight="bold">{}</text>"##,
            x + 10.0,
            esc(title)
        );
        s.push_str(&doc.replacen(
            r##"<svg xmlns="http://www.w3.org/2000/svg" "##,
            &format!(r##"<svg x="{x:.1}" y="{top:.1}" "##),
            1,
        ));
        x += w + gap;
    }
    s.push_str("</svg>\n");
    s
}

/// `v` to a tenth (as `{:.1}` writes it but for the rounding of ties and of values a rounding
/// away from one), from its whole number of tenths: a point's circle is written tens of
/// thousands of times, and formatting a float to a precision was most of the plan's cost.
fn push_tenths(s: &mut String, v: f64) {
    if !v.is_finite() {
        let _ = write!(s, "{v:.1}");
        return;
    }
    let q = (v * 10.0).round() as i64;
    if q < 0 {
        s.push('-');
    }
    let a = q.unsigned_abs();
    let _ = write!(s, "{}.{}", a / 10, a % 10);
}

/// One storey's plan: the document, its width and height; points whose height `keep` refuses
/// are not drawn.
fn page(
    model: &Model,
    cloud: Option<Points<'_>>,
    max_points: usize,
    keep: &dyn Fn(f64) -> bool,
) -> (String, f64, f64) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    let mut grow = |p: [f64; 2]| {
        lo = [lo[0].min(p[0]), lo[1].min(p[1])];
        hi = [hi[0].max(p[0]), hi[1].max(p[1])];
    };
    model
        .spaces
        .iter()
        .flat_map(|s| s.polygon.iter())
        .for_each(|p| grow(*p));
    model
        .walls
        .iter()
        .flat_map(|w| w.axis.iter())
        .for_each(|p| grow(*p));
    if !lo[0].is_finite() {
        lo = [0.0, 0.0];
        hi = [1.0, 1.0];
    }
    let margin = 1.0;
    let (w, h) = (hi[0] - lo[0] + 2.0 * margin, hi[1] - lo[1] + 2.0 * margin);
    let scale = 1400.0 / w.max(h);
    let tx = |p: [f64; 2]| {
        (
            (p[0] - lo[0] + margin) * scale,
            (hi[1] - p[1] + margin) * scale,
        )
    };
    // A polygon's `points` attribute.
    let points = |pts: &[[f64; 2]]| -> String {
        let v: Vec<String> = pts
            .iter()
            .map(|p| {
                let (x, y) = tx(*p);
                format!("{x:.1},{y:.1}")
            })
            .collect();
        v.join(" ")
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{:.0}" viewBox="0 0 {:.1} {:.1}" font-family="sans-serif">"##,
        w * scale,
        h * scale,
        w * scale,
        h * scale
    );
    s.push_str("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
    for (k, sp) in model.spaces.iter().enumerate() {
        let _ = writeln!(
            s,
            r##"<polygon points="{}" fill="{}" stroke="#7090b0" stroke-width="1"/>"##,
            points(&sp.polygon),
            FILLS[k % FILLS.len()]
        );
    }
    if let Some(c) = cloud {
        let step = (c.len() / max_points.max(1)).max(1);
        s.push_str("<g fill-opacity=\"0.35\">\n");
        for i in (0..c.len()).step_by(step).take(max_points) {
            let colour = match c.class[i] {
                Class::Wall => "#303030",
                Class::Floor | Class::Ceiling => continue,
                _ => "#a06020",
            };
            // The points the model was made from: within the plan's margin of its walls and
            // rooms (the pipeline drops strays far off, and a point beyond it would be drawn
            // at a coordinate no viewer shows, or at infinity).
            let (px, py) = (c.x[i], c.y[i]);
            let inside = px >= lo[0] - margin
                && px <= hi[0] + margin
                && py >= lo[1] - margin
                && py <= hi[1] + margin;
            if !(inside && keep(c.z[i])) {
                continue;
            }
            let (x, y) = tx([c.x[i], c.y[i]]);
            s.push_str("<circle cx=\"");
            push_tenths(&mut s, x);
            s.push_str("\" cy=\"");
            push_tenths(&mut s, y);
            let _ = writeln!(s, r##"" r="0.8" fill="{colour}"/>"##);
        }
        s.push_str("</g>\n");
    }
    let openings = model.openings_by_wall();
    let mut spaces: BTreeMap<&str, Vec<&Space>> = BTreeMap::new();
    for sp in &model.spaces {
        spaces.entry(sp.id.as_str()).or_default().push(sp);
    }
    // Columns and pilasters, cut as the walls are (beneath them where they meet).
    for c in &model.columns {
        let _ = writeln!(
            s,
            r##"<polygon points="{}" fill="#303030" fill-opacity="0.85"><title>{} {} h={:.2}</title></polygon>"##,
            points(&c.polygon),
            esc(&c.id),
            if c.wall.is_some() {
                "pilaster"
            } else {
                "column"
            },
            c.height
        );
    }
    for wall in &model.walls {
        let own = openings.get(wall.id.as_str()).map_or(&[][..], |v| &v[..]);
        let (p, q) = (wall.axis[0], wall.axis[1]);
        let len = spacewise_model::geom::dist(p, q).max(1e-9);
        let u = [(q[0] - p[0]) / len, (q[1] - p[1]) / len];
        let n = [-u[1] * wall.thickness / 2.0, u[0] * wall.thickness / 2.0];
        let at = |a: f64, side: f64| [p[0] + u[0] * a + n[0] * side, p[1] + u[1] * a + n[1] * side];
        let fill = if wall.kind == spacewise_model::WallKind::Exterior {
            "#505050"
        } else {
            "#909090"
        };
        // The wall cut at 1 m above its base, as a plan is drawn: doors and windows are gaps.
        for [a0, a1, z0, z1] in wall.pieces(own) {
            if z0 > PLAN_CUT || z1 < PLAN_CUT {
                continue;
            }
            let _ = writeln!(
                s,
                r##"<polygon points="{}" fill="{fill}" fill-opacity="0.85"><title>{} t={:.2} h={:.2}</title></polygon>"##,
                points(&[at(a0, 1.0), at(a1, 1.0), at(a1, -1.0), at(a0, -1.0)]),
                esc(&wall.id),
                wall.thickness,
                wall.height
            );
        }
        for &o in own {
            let (a0, a1) = (
                (o.offset - o.width / 2.0).max(0.0),
                (o.offset + o.width / 2.0).min(len),
            );
            let title = format!(
                "<title>{} {} {:.2} x {:.2} m, sill {:.2}</title>",
                esc(&o.id),
                match o.kind {
                    spacewise_model::OpeningKind::Door => "door",
                    spacewise_model::OpeningKind::Window => "window",
                },
                o.width,
                o.height,
                o.sill
            );
            match o.kind {
                spacewise_model::OpeningKind::Window => {
                    // A thin double line across the gap (the glazing), and the jambs.
                    for side in [-0.25, 0.25] {
                        let (x0, y0) = tx(at(a0, side));
                        let (x1, y1) = tx(at(a1, side));
                        let _ = writeln!(
                            s,
                            r##"<line x1="{x0:.1}" y1="{y0:.1}" x2="{x1:.1}" y2="{y1:.1}" stroke="#2060c0" stroke-width="1.2">{title}</line>"##
                        );
                    }
                }
                spacewise_model::OpeningKind::Door => {
                    // The leaf, open at 90°, hinged at the opening's start on the side of a
                    // space, and its swing arc.
                    let side = if door_side(model, &spaces, o, at(o.offset, 0.0), n) {
                        1.0
                    } else {
                        -1.0
                    };
                    let hinge = at(a0, side);
                    let nn = [n[0] * side, n[1] * side];
                    let nl = (nn[0].hypot(nn[1])).max(1e-9);
                    let w = a1 - a0;
                    let tip = [hinge[0] + nn[0] / nl * w, hinge[1] + nn[1] / nl * w];
                    let end = at(a1, side);
                    let (hx, hy) = tx(hinge);
                    let (tx_, ty) = tx(tip);
                    let (ex, ey) = tx(end);
                    let r = w * scale;
                    // Sweep from the leaf's tip to the far jamb, turning with the wall.
                    let cross = (tip[0] - hinge[0]) * (end[1] - hinge[1])
                        - (tip[1] - hinge[1]) * (end[0] - hinge[0]);
                    // The plan's y axis points down, which flips the turn.
                    let sweep = if cross > 0.0 { 0 } else { 1 };
                    let _ = writeln!(
                        s,
                        r##"<g fill="none" stroke="#a03000" stroke-width="1.2">{title}<line x1="{hx:.1}" y1="{hy:.1}" x2="{tx_:.1}" y2="{ty:.1}"/><path d="M {tx_:.1} {ty:.1} A {r:.1} {r:.1} 0 0 {sweep} {ex:.1} {ey:.1}" stroke-dasharray="3 2"/></g>"##
                    );
                }
            }
        }
        let (mx, my) = tx([(p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0]);
        let _ = writeln!(
            s,
            r##"<text x="{mx:.1}" y="{:.1}" font-size="11" fill="#b00000" text-anchor="middle">{}</text>"##,
            my - 4.0,
            esc(&wall.id)
        );
    }
    for sp in &model.spaces {
        let n = sp.polygon.len().max(1) as f64;
        let c = sp
            .polygon
            .iter()
            .fold([0.0, 0.0], |a, p| [a[0] + p[0] / n, a[1] + p[1] / n]);
        let (x, y) = tx(c);
        let _ = writeln!(
            s,
            r##"<text x="{x:.1}" y="{y:.1}" font-size="14" text-anchor="middle">{} ({})</text>"##,
            esc(&sp.source_label.to_string()),
            esc(&sp.id)
        );
        let _ = writeln!(
            s,
            r##"<text x="{x:.1}" y="{:.1}" font-size="12" text-anchor="middle">{:.2} m²</text>"##,
            y + 15.0,
            sp.area
        );
    }
    s.push_str("</svg>\n");
    (s, w * scale, h * scale)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plan_draws_only_the_points_the_model_was_made_from() {
        // A room's wall points, and strays a damaged file holds: far off, beyond f64's range
        // once scaled, not a number.
        let m = spacewise_model::Model {
            spaces: vec![Space::new(
                "S1",
                spacewise_model::Label::parse("1"),
                vec![[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]],
                0.0,
                2.5,
            )],
            ..Default::default()
        };
        let mut c = PointCloud::default();
        for (x, y) in [
            (0.0, 1.0),
            (4.0, 2.0),
            (2.0, 3.0),
            (1e9, 2.0),
            (1e300, 1.0),
            (f64::NAN, 1.0),
            (1.0, f64::INFINITY),
        ] {
            c.x.push(x);
            c.y.push(y);
            c.z.push(1.0);
            c.class.push(Class::Wall);
            c.space.push(spacewise_cloud::NO_SPACE);
        }
        let svg = plan(&m, Some(&c), 100);
        assert_eq!(svg.matches("<circle").count(), 3, "{svg}");
        let lower = svg.to_lowercase();
        assert!(!lower.contains("inf") && !lower.contains("nan"), "{svg}");
    }

    #[test]
    fn tenths_are_written_as_with_one_decimal() {
        for v in [
            0.0,
            0.04,
            0.06,
            1.0,
            12.34,
            1399.96,
            703.26,
            -0.26,
            -3.0,
            1e7 + 0.3,
        ] {
            let mut s = String::new();
            push_tenths(&mut s, v);
            assert_eq!(s, format!("{v:.1}"), "{v}");
        }
    }
}
