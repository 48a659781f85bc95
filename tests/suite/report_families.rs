//! `scalecert report` for every family (DESIGN.md, "Families of every kind"): the figure
//! `per-distance` plots the sweep's largest deviation at each graph distance, a path is drawn
//! as a string diagram and a ring or grid as its layout, the words follow the topology
//! (vehicles for a platoon, robots only for the seed's circles), and every figure is either
//! drawn or listed with the reason it is not.

use crate::util::{require_tool, scalecert};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Runs `report` on `spec` (a path the binary reads from the repository's root) into a
/// fresh directory; expects exit 0 (certified and the bound holds).
fn report(spec: &Path, out: &Path) {
    scalecert()
        .args([
            "report",
            &spec.display().to_string(),
            "--out",
            &out.display().to_string(),
        ])
        .assert()
        .code(0);
}

/// The report of the platoon example (`examples/platoon.toml`: 20 vehicles, n = 1, the
/// seed's gains), made once per test binary.
fn platoon() -> &'static Path {
    static DIR: OnceLock<(tempfile::TempDir, PathBuf)> = OnceLock::new();
    let (_, out) = DIR.get_or_init(|| example("platoon"));
    out
}

/// The report of an example, made in a scratch directory.
fn example(name: &str) -> (tempfile::TempDir, PathBuf) {
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("report");
    report(Path::new(&format!("examples/{name}.toml")), &out);
    (tmp, out)
}

fn read(dir: &Path, file: &str) -> String {
    std::fs::read_to_string(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// `id` is drawn: SVG, PNG and PDF at both widths, and the page shows it.
fn assert_drawn(dir: &Path, html: &str, id: &str) {
    for suffix in ["", "-wide"] {
        for ext in ["svg", "png", "pdf"] {
            let f = dir.join(format!("figures/{id}{suffix}.{ext}"));
            assert!(
                std::fs::metadata(&f).is_ok_and(|m| m.len() > 500),
                "missing or empty {}",
                f.display()
            );
        }
    }
    let at = html
        .find(&format!("<figure id=\"fig-{id}\">"))
        .unwrap_or_else(|| panic!("no figure {id} on the page"));
    let end = at + html[at..].find("</figure>").expect("a closed figure");
    assert!(html[at..end].contains("<svg"), "figure {id} is not inlined");
}

/// `id` is listed as not drawn, and why.
fn assert_skipped(dir: &Path, html: &str, id: &str, note: &str) {
    assert!(
        !dir.join(format!("figures/{id}.svg")).exists(),
        "{id} is drawn"
    );
    let at = html
        .find(&format!("<figure id=\"fig-{id}\">"))
        .unwrap_or_else(|| panic!("figure {id} silently dropped"));
    let end = at + html[at..].find("</figure>").expect("a closed figure");
    let body = html[at..end].replace('\u{a0}', " ").replace("&#x27;", "'");
    assert!(body.contains(note), "figure {id}: {body}");
}

/// The report's figures, in page order.
fn figure_ids(html: &str) -> Vec<String> {
    html.split("<figure id=\"fig-")
        .skip(1)
        .map(|s| s.split('"').next().expect("an id").to_string())
        .collect()
}

/// The text of a PDF by poppler's `pdftotext`; `None` where it is missing (an announced
/// skip, a failure under SCALECERT_REQUIRE_TOOLS).
fn pdf_text(pdf: &Path) -> Option<String> {
    if !require_tool("pdftotext", "-v", "PDF text check") {
        return None;
    }
    let out = std::process::Command::new("pdftotext")
        .arg(pdf)
        .arg("-")
        .output()
        .expect("pdftotext runs");
    assert!(out.status.success(), "pdftotext failed");
    Some(String::from_utf8_lossy(&out.stdout).into())
}

/// The words of the page a reader sees, without the spec's own text (which a user writes as
/// they like), with plain spaces and apostrophes.
fn prose(html: &str) -> String {
    html[..html.find("id=\"spec\"").expect("the spec section")]
        .replace('\u{a0}', " ")
        .replace("&nbsp;", " ")
        .replace("&#x27;", "'")
}

#[test]
fn a_platoon_report_speaks_of_vehicles_and_draws_the_string_and_the_deviation_along_it() {
    let dir = platoon();
    let html = read(dir, "index.html");
    assert_drawn(dir, &html, "string");
    assert_drawn(dir, &html, "per-distance");
    assert_eq!(
        figure_ids(&html),
        [
            "string",
            "per-circle",
            "per-distance",
            "deviations",
            "bound",
            "landscape",
            "delay"
        ],
        "every figure drawn or listed, in order"
    );
    assert_skipped(
        dir,
        &html,
        "per-circle",
        "Not drawn: maximum deviation on each circle (the topology is not a family of circles).",
    );
    let words = prose(&html);
    for needle in [
        "scalecert report · 20 vehicles ·",
        "<b>Figure 1. String diagram of the platoon.</b> The 20 vehicles of the path",
        "In black, the disturbed vehicle (vehicle 0).",
        "<b>Figure 2. Maximum deviation along the string.</b>",
        "over the simulations with 2 to 20 vehicles (log scale)",
        "not amplified along the string, to the integrator's resolution",
        "Deviation of every vehicle over time",
        "coloured by graph distance from the disturbance",
        "Sweep</dt><dd>2 to 20 vehicles:",
        "A platoon: a path of 20 vehicles 8 m apart on a line",
    ] {
        assert!(words.contains(needle), "missing: {needle}");
    }
    let lower = words.to_lowercase();
    assert!(!lower.contains("robot"), "a platoon has no robots");
    assert!(!lower.contains("coloured by circle"), "nor circles");
    assert!(
        !lower.contains("compare fig."),
        "the seed's figures show circles"
    );
    if let Some(text) = pdf_text(&dir.join("report.pdf")) {
        let text = text.to_lowercase();
        let body = &text[..text.find("spec, as given").expect("the spec section")];
        assert!(body.contains("string diagram of the platoon"), "{body}");
        assert!(body.contains("maximum deviation along the string"));
        assert!(body.contains("vehicles"));
        assert!(!body.contains("robot") && !body.contains("coloured by circle"));
    }
}

#[test]
fn the_path_example_report_names_agents_and_draws_the_string_diagram() {
    let (_tmp, dir) = example("path-one-layer");
    let html = read(&dir, "index.html");
    assert_drawn(&dir, &html, "string");
    assert_drawn(&dir, &html, "per-distance");
    let words = prose(&html);
    assert!(words.contains("<b>Figure 1. String diagram of the path.</b> The 20 agents"));
    assert!(words.contains("Deviation of every agent over time"));
    let lower = words.to_lowercase();
    assert!(!lower.contains("robot") && !lower.contains("vehicle"));
    assert!(!lower.contains("coloured by circle"));
}

/// The plotted markers of the per-distance figure's SVG, left to right: (cx, cy, filled),
/// below its legend (two 12 pt rows under a 5 pt margin: 29 pt, 580 units of 1/20 pt).
fn markers(svg: &str) -> Vec<(f64, f64, bool)> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed SVG");
    let num = |n: roxmltree::Node, k: &str| -> f64 {
        n.attribute(k)
            .and_then(|v| v.parse().ok())
            .expect("a number")
    };
    let mut out: Vec<(f64, f64, bool)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("circle"))
        .map(|n| {
            (
                num(n, "cx"),
                num(n, "cy"),
                n.attribute("fill") != Some("none"),
            )
        })
        .filter(|m| m.1 > 580.0)
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// The y of 10^k on the figure's log axis, from its decade labels: each "10" is drawn at
/// the decade's height, right after its exponent, both right-aligned to the axis (the x
/// axis' tick labels are centred).
fn decades(svg: &str) -> Vec<(f64, f64)> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed SVG");
    let texts: Vec<(String, f64)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text") && n.attribute("text-anchor") == Some("end"))
        .map(|n| {
            (
                n.text().unwrap_or("").trim().to_string(),
                n.attribute("y").and_then(|v| v.parse().ok()).expect("y"),
            )
        })
        .collect();
    texts
        .windows(2)
        .filter(|w| w[1].0 == "10")
        .map(|w| {
            let k: f64 = w[0]
                .0
                .replace('\u{2212}', "-")
                .parse()
                .expect("an exponent");
            (k, w[1].1)
        })
        .collect()
}

/// The figure plots the sweep's numbers: at each distance d, a dot at `per_distance_max[d]`
/// where the integrator resolves it (its allowance within 1%), else an open marker at
/// `per_distance_max[d] + per_distance_resolution[d]`; read back from the SVG through its
/// own decade labels to within 1.5 units of 1/20 pt (0.5% of a value at this axis' 340 units
/// a decade; the single run's maximum at distance 0 differs from the sweep's by 1.6%).
#[test]
fn the_per_distance_figure_plots_the_sweeps_per_distance_max() {
    let dir = platoon();
    let sweep: serde_json::Value =
        serde_json::from_str(&read(dir, "sweep.json")).expect("sweep.json");
    let nums = |k: &str| -> Vec<f64> {
        sweep[k]
            .as_array()
            .unwrap_or_else(|| panic!("{k}"))
            .iter()
            .map(|v| v.as_f64().expect("a number"))
            .collect()
    };
    let (max, res) = (nums("per_distance_max"), nums("per_distance_resolution"));
    assert_eq!(max.len(), 20, "a path of 20 disturbed at one end");
    for file in ["figures/per-distance.svg", "figures/per-distance-wide.svg"] {
        let svg = read(dir, file);
        let marks = markers(&svg);
        assert_eq!(marks.len(), max.len(), "{file}: one marker per distance");
        let labels = decades(&svg);
        assert!(labels.len() >= 2, "{file}: {labels:?}");
        // y is affine in log10: y = a + b k through the labels.
        let (k0, y0) = labels[0];
        let (k1, y1) = labels[labels.len() - 1];
        let b = (y1 - y0) / (k1 - k0);
        assert!(b < 0.0, "{file}: larger values higher up");
        for &(k, y) in &labels {
            assert!((y - (y0 + b * (k - k0))).abs() <= 1.0, "{file}: {labels:?}");
        }
        let step = (marks[max.len() - 1].0 - marks[0].0) / (max.len() - 1) as f64;
        for (d, &(cx, cy, filled)) in marks.iter().enumerate() {
            assert!(
                (cx - (marks[0].0 + d as f64 * step)).abs() <= 1.5,
                "{file}: distance {d} at x = {cx}"
            );
            let resolved = res[d] <= 0.01 * max[d];
            assert_eq!(filled, resolved, "{file}: distance {d}");
            let value = if resolved { max[d] } else { max[d] + res[d] };
            let want = y0 + b * (value.log10() - k0);
            assert!(
                (cy - want).abs() <= 1.5,
                "{file}: distance {d}: y = {cy}, {value} is at {want}"
            );
        }
    }
}

#[test]
fn ring_and_grid_reports_draw_their_layout_and_list_every_figure() {
    let (_ring_tmp, ring) = example("ring");
    let html = read(&ring, "index.html");
    assert_drawn(&ring, &html, "layout");
    assert_drawn(&ring, &html, "per-distance");
    let words = prose(&html);
    for needle in [
        "<b>Figure 1. Layout and reference trajectory.</b> The desired positions of the 50 agents of the ring",
        "Sweep</dt><dd>20 of the 48 sizes from 3 to 50 agents, evenly spread: 3, 5, 8,",
        "Maximum deviation around the ring",
    ] {
        assert!(words.contains(needle), "ring: missing {needle}");
    }
    assert!(!words.to_lowercase().contains("robot"));
    let sweep: serde_json::Value =
        serde_json::from_str(&read(&ring, "sweep.json")).expect("sweep.json");
    assert_eq!(sweep["agents"].as_array().map(Vec::len), Some(20));

    // The grid example disturbs no agent: the figures of a deviation are listed, with why.
    let (_grid_tmp, grid) = example("grid");
    let html = read(&grid, "index.html");
    assert_drawn(&grid, &html, "layout");
    assert_eq!(
        figure_ids(&html),
        [
            "layout",
            "per-circle",
            "per-distance",
            "deviations",
            "bound",
            "landscape",
            "delay"
        ]
    );
    assert_skipped(
        &grid,
        &html,
        "per-distance",
        "(no agent is disturbed, so no agent has a distance from a disturbance).",
    );
    assert_skipped(
        &grid,
        &html,
        "deviations",
        "(no deviation exceeds the integrator's resolution, so there is nothing to draw).",
    );
    assert!(prose(&html).contains("Sweep</dt><dd>sides 2 to 10:"));
}
