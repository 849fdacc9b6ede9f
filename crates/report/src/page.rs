//! The page: the HTML skeleton, with the styles, scripts, three.js, the model and the points
//! inlined as `<script>` blocks that the page's own script reads.
//!
//! Data travel as JSON (`application/json` blocks) and the points as base64 text; three.js's
//! ES modules travel as text and are imported through blob URLs, which works from `file://`
//! without a server. Nothing in the page refers to the network.

use crate::data::{mentions, misfits, pack};
use crate::ReportInput;
use serde::Serialize;

const CSS: &str = include_str!("assets/report.css");
const JS: &str = include_str!("assets/report.js");
const JS_3D: &str = include_str!("assets/view3d.js");
const THREE_CORE: &str = include_str!("../vendor/three/three.core.min.js");
const THREE_MODULE: &str = include_str!("../vendor/three/three.module.min.js");
const THREE_ORBIT: &str = include_str!("../vendor/three/OrbitControls.js");
const THREE_LICENSE: &str = include_str!("../vendor/three/LICENSE");

#[derive(Serialize)]
struct Warning<'a> {
    text: &'a str,
    elements: Vec<String>,
}

#[derive(Serialize)]
struct Meta<'a> {
    title: &'a str,
    generator: String,
    three: &'static str,
    points: crate::data::PackedPoints,
    warnings: Vec<Warning<'a>>,
    /// Serialised in the struct's field order, which the page keeps.
    accuracy: Option<&'a spacewise_eval::Report>,
    misfit: Option<std::collections::BTreeMap<String, crate::Misfit>>,
    doubts: Option<&'a spacewise_eval::check::Doubts>,
}

#[derive(Serialize)]
struct Timing<'a> {
    name: &'a str,
    seconds: f64,
    note: &'a str,
}

/// JSON that is safe inside a `<script>` element: no `<` can close it (`\u003c` is the same
/// character to `JSON.parse`).
fn script_json(json: &str) -> String {
    json.replace('<', "\\u003c")
}

fn escape_html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Appends `<script type="{kind}" id="{id}">{body}</script>`.
fn block(out: &mut String, kind: &str, id: &str, body: &str) {
    out.push_str("<script type=\"");
    out.push_str(kind);
    out.push_str("\" id=\"");
    out.push_str(id);
    out.push_str("\">");
    out.push_str(body);
    out.push_str("</script>\n");
}

pub(crate) fn render(input: &ReportInput) -> String {
    let (points, points_b64) = pack(&input.points);
    let meta = Meta {
        title: &input.title,
        generator: format!("spacewise {}", env!("CARGO_PKG_VERSION")),
        three: crate::THREE_VERSION,
        points,
        warnings: input
            .warnings
            .iter()
            .map(|w| Warning {
                text: w,
                elements: mentions(w, input.model),
            })
            .collect(),
        accuracy: input.reference.map(|r| r.scores),
        misfit: input.reference.map(|r| misfits(r.scores)),
        doubts: input.doubts,
    };
    let timings: Vec<Timing> = input
        .stages
        .iter()
        .map(|s| Timing {
            name: &s.name,
            seconds: s.seconds,
            note: &s.note,
        })
        .collect();
    let title = escape_html(&input.title);
    let mut h = String::with_capacity(
        points_b64.len() + THREE_CORE.len() + THREE_MODULE.len() + THREE_ORBIT.len() + 200_000,
    );
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    h.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    h.push_str(&format!(
        "<title>{title} — spacewise report</title>\n<style>\n{CSS}</style>\n</head>\n<body>\n"
    ));
    h.push_str(&format!(
        "<div class=\"screen\">\n<header><h1><span class=\"brand\">spacewise</span> {title}</h1><div id=\"summary\"></div></header>\n"
    ));
    h.push_str(BODY);
    block(
        &mut h,
        "application/json",
        "sw-model",
        &script_json(&input.model.to_json()),
    );
    if let Some(r) = input.reference {
        block(
            &mut h,
            "application/json",
            "sw-reference",
            &script_json(&r.model.to_json()),
        );
    }
    let meta_json = serde_json::to_string(&meta).unwrap_or_else(|_| "{}".into());
    block(
        &mut h,
        "application/json",
        "sw-meta",
        &script_json(&meta_json),
    );
    // Timings differ from run to run: one line of their own, so that comparing two runs'
    // reports can leave them out.
    let timings_json = serde_json::to_string(&timings).unwrap_or_else(|_| "[]".into());
    block(
        &mut h,
        "application/json",
        "sw-timings",
        &script_json(&timings_json),
    );
    block(&mut h, "text/plain", "sw-points", &points_b64);
    block(&mut h, "text/plain", "three-core", THREE_CORE);
    block(&mut h, "text/plain", "three-module", THREE_MODULE);
    block(&mut h, "text/plain", "three-orbit", THREE_ORBIT);
    block(&mut h, "text/plain", "three-license", THREE_LICENSE);
    block(&mut h, "text/javascript", "sw-app", JS);
    block(&mut h, "module", "sw-3d", JS_3D);
    h.push_str("</body>\n</html>\n");
    h
}

/// The page's fixed markup; the script fills it.
const BODY: &str = r#"<main>
<section id="viewer">
  <div class="toolbar">
    <div class="tabs" role="tablist">
      <button id="tab-plan" class="tab on" role="tab">Plan</button>
      <button id="tab-3d" class="tab" role="tab">3D</button>
    </div>
    <div id="layers"></div>
    <div class="zoom">
      <button id="zoom-in" title="Zoom in">+</button>
      <button id="zoom-out" title="Zoom out">−</button>
      <button id="zoom-fit" title="Fit the storey">Fit</button>
    </div>
  </div>
  <div id="plan" class="view">
    <svg id="plan-under" xmlns="http://www.w3.org/2000/svg"></svg>
    <canvas id="plan-points"></canvas>
    <svg id="plan-svg" xmlns="http://www.w3.org/2000/svg"></svg>
    <div id="scalebar"><div></div><span></span></div>
    <div id="cursor"></div>
    <div id="legend"></div>
    <div id="tooltip" hidden></div>
  </div>
  <div id="view3d" class="view" hidden><div id="view3d-msg">Loading the 3D view…</div></div>
</section>
<aside>
  <section id="inspector"></section>
  <section id="warnings"></section>
</aside>
</main>
</div>
<div id="tables"></div>
<footer id="footer"></footer>
"#;

#[cfg(test)]
mod tests {
    use super::*;
    use spacewise_model::{Label, Model, Space};

    #[test]
    fn data_cannot_close_its_script_element() {
        let mut m = Model::default();
        m.spaces.push(Space::new(
            "S1",
            Label::Text("</script><script>alert(1)</script>".into()),
            vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]],
            0.0,
            2.5,
        ));
        let mut r = ReportInput::new("<b>lab & co</b>", &m);
        r.warnings.push("space </script> is odd".into());
        let page = render(&r);
        assert_eq!(
            page.matches("</script>").count(),
            page.matches("<script").count()
        );
        assert!(page.contains("&lt;b&gt;lab &amp; co&lt;/b&gt;"));
        let start = page.find("id=\"sw-model\">").unwrap() + "id=\"sw-model\">".len();
        let end = start + page[start..].find("</script>").unwrap();
        let back = Model::from_json(&page[start..end]).unwrap();
        assert_eq!(back.spaces[0].source_label, m.spaces[0].source_label);
    }

    #[test]
    fn vendored_three_cannot_close_its_script_element() {
        for src in [THREE_CORE, THREE_MODULE, THREE_ORBIT] {
            assert!(!src.to_ascii_lowercase().contains("</script"));
            assert!(!src.contains("<!--"));
        }
        assert!(THREE_LICENSE.starts_with("The MIT License"));
        assert!(THREE_CORE.contains("SPDX-License-Identifier: MIT"));
    }
}
