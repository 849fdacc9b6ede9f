//! A top view of a model, like the thesis's Figure 4.3: the points lightly, rooms filled and
//! tagged with their labels and areas, walls drawn with their thickness and ids.

use spacewise_cloud::{Class, PointCloud};
use spacewise_model::Model;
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

/// The SVG document; `cloud` (optional) is drawn thinned to at most `max_points` points.
///
/// ```
/// let svg = spacewise_export::svg::plan(&spacewise_model::Model::default(), None, 0);
/// assert!(svg.starts_with("<svg"));
/// ```
pub fn plan(model: &Model, cloud: Option<&PointCloud>, max_points: usize) -> String {
    let clean = crate::sanitize::sanitize(model);
    let model = &clean.model;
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
        let pts: Vec<String> = sp
            .polygon
            .iter()
            .map(|p| {
                let (x, y) = tx(*p);
                format!("{x:.1},{y:.1}")
            })
            .collect();
        let _ = writeln!(
            s,
            r##"<polygon points="{}" fill="{}" stroke="#7090b0" stroke-width="1"/>"##,
            pts.join(" "),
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
            if !(c.x[i].is_finite() && c.y[i].is_finite()) {
                continue;
            }
            let (x, y) = tx([c.x[i], c.y[i]]);
            let _ = writeln!(
                s,
                r##"<circle cx="{x:.1}" cy="{y:.1}" r="0.8" fill="{colour}"/>"##
            );
        }
        s.push_str("</g>\n");
    }
    for wall in &model.walls {
        let (p, q) = (wall.axis[0], wall.axis[1]);
        let len = spacewise_model::geom::dist(p, q).max(1e-9);
        let n = [
            -(q[1] - p[1]) / len * wall.thickness / 2.0,
            (q[0] - p[0]) / len * wall.thickness / 2.0,
        ];
        let corners = [
            [p[0] + n[0], p[1] + n[1]],
            [q[0] + n[0], q[1] + n[1]],
            [q[0] - n[0], q[1] - n[1]],
            [p[0] - n[0], p[1] - n[1]],
        ];
        let pts: Vec<String> = corners
            .iter()
            .map(|c| {
                let (x, y) = tx(*c);
                format!("{x:.1},{y:.1}")
            })
            .collect();
        let fill = if wall.kind == spacewise_model::WallKind::Exterior {
            "#505050"
        } else {
            "#909090"
        };
        let _ = writeln!(
            s,
            r##"<polygon points="{}" fill="{fill}" fill-opacity="0.85"><title>{} t={:.2} h={:.2}</title></polygon>"##,
            pts.join(" "),
            esc(&wall.id),
            wall.thickness,
            wall.height
        );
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
    s
}
