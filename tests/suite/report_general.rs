//! `scalecert report` of general networks (DESIGN.md, "General networks: spec version 2
//! additions"): the words follow the spec and the numbers of the run (no metres on custom
//! states, the equilibrium with what its Krawczyk test proved, the state box with whether
//! the simulation stayed in it, agents' own rows), and an explicit graph is drawn as its
//! weight matrix, whose cells are the spec's weights.

use crate::util::scalecert;
use scalecert::network::Network;
use scalecert::report::figures::adjacency_figure;
use scalecert::report::Width;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The report of `examples/NAME.toml` with `sets` overrides, in a scratch directory;
/// expects `code`.
fn report(name: &str, sets: &[&str], code: i32) -> (tempfile::TempDir, PathBuf) {
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("report");
    let mut args = vec![
        "report".to_string(),
        format!("examples/{name}.toml"),
        "--out".to_string(),
        out.display().to_string(),
    ];
    for s in sets {
        args.push("--set".into());
        args.push((*s).into());
    }
    scalecert().args(&args).assert().code(code);
    (tmp, out)
}

/// The FitzHugh-Nagumo ring (custom agents, n = 2, a state box), made once.
fn fhn() -> &'static Path {
    static DIR: OnceLock<(tempfile::TempDir, PathBuf)> = OnceLock::new();
    &DIR.get_or_init(|| report("fhn-ring", &[], 0)).1
}

/// The weighted formation (hand-position robots, weights from a CSV matrix), made once.
fn weighted() -> &'static Path {
    static DIR: OnceLock<(tempfile::TempDir, PathBuf)> = OnceLock::new();
    &DIR.get_or_init(|| report("weighted", &[], 0)).1
}

fn read(dir: &Path, file: &str) -> String {
    std::fs::read_to_string(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

fn json(dir: &Path, file: &str) -> serde_json::Value {
    serde_json::from_str(&read(dir, file)).expect("JSON")
}

/// The words of the page before the spec (which the user writes as they like), with plain
/// spaces, apostrophes and quotes.
fn prose(html: &str) -> String {
    html[..html.find("id=\"spec\"").expect("the spec section")]
        .replace('\u{a0}', " ")
        .replace("&nbsp;", " ")
        .replace("&#x27;", "'")
        .replace("&quot;", "\"")
}

/// The text of the page's markup without its tags and inline figures.
fn text_only(html: &str) -> String {
    let mut out = String::new();
    let mut depth = 0usize;
    let mut in_svg = 0usize;
    let mut rest = html;
    while let Some(lt) = rest.find('<') {
        if in_svg == 0 && depth == 0 {
            out.push_str(&rest[..lt]);
        }
        let gt = rest[lt..].find('>').map_or(rest.len(), |g| lt + g + 1);
        let tag = &rest[lt..gt];
        if tag.starts_with("<svg") {
            in_svg += 1;
        } else if tag.starts_with("</svg") {
            in_svg = in_svg.saturating_sub(1);
        } else if tag.starts_with("<style") {
            depth += 1;
        } else if tag.starts_with("</style") {
            depth = depth.saturating_sub(1);
        }
        rest = &rest[gt..];
    }
    out.push_str(rest);
    out
}

/// A number as the page prints it, `2.57×10<sup>−14</sup>` or `0.0969`, after `key`.
fn number_after(html: &str, key: &str) -> f64 {
    let at = html
        .find(key)
        .unwrap_or_else(|| panic!("no {key:?} in the page"))
        + key.len();
    let s = &html[at..];
    let end = s
        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '−' || c == '-'))
        .unwrap_or(s.len());
    let mantissa: f64 = s[..end].replace('−', "-").parse().expect("a mantissa");
    match s[end..].strip_prefix("×10<sup>") {
        Some(exp) => {
            let e = &exp[..exp.find("</sup>").expect("a closed exponent")];
            mantissa * 10f64.powi(e.replace('−', "-").parse().expect("an exponent"))
        }
        None => mantissa,
    }
}

#[test]
fn a_custom_report_speaks_of_states_without_metres() {
    let html = read(fhn(), "index.html");
    let words = text_only(&prose(&html));
    // A number followed by the unit m (or mm): none on custom states; the seconds stay.
    let metres: Vec<&str> = words
        .match_indices(" m")
        .filter(|(i, _)| {
            let before = words[..*i].chars().next_back();
            let after = words[i + 2..].chars().next();
            before.is_some_and(|c| c.is_ascii_digit())
                && after.is_none_or(|c| !c.is_alphanumeric() || c == 'm')
        })
        .map(|(i, _)| &words[i.saturating_sub(30)..(i + 4).min(words.len())])
        .collect();
    assert!(metres.is_empty(), "metres on custom states: {metres:?}");
    assert!(
        !words.contains("metres") && !words.contains("m/s"),
        "{words}"
    );
    assert!(words.contains("over 40 s:"), "seconds are still seconds");
    // Nor on the figures' axes, which the formation's carry.
    for fig in ["deviations", "per-distance", "bound"] {
        let svg = read(fhn(), &format!("figures/{fig}.svg"));
        assert!(
            !svg.contains("(m)") && !svg.contains("(mm)"),
            "{fig}: an axis in metres"
        );
        let t = texts(&svg);
        assert!(
            t.iter()
                .any(|t| t.contains("deviation") || t.starts_with("max")),
            "{fig}: {t:?}"
        );
    }
    let formation = read(weighted(), "figures/deviations.svg");
    assert!(
        formation.contains("(m)") || formation.contains("(mm)"),
        "the formation's deviations are in metres"
    );
    // The dynamics with their parameters, the coupling form.
    let page = prose(&html);
    for needle in [
        "<i>f</i><sub>i</sub> = (x1 - x1^3/3 - x2 + I, eps*(x1 + a - b*x2))",
        "with I = 0.5, a = 0.7, b = 0.8 and eps = 0.08 for every agent",
        "The coupling acts on the differences to the neighbours' states",
        "A ring of 20 agents; each hears",
    ] {
        assert!(page.contains(needle), "missing {needle:?}");
    }
    assert!(
        !page.contains("desired positions"),
        "custom states are no positions"
    );
    // No reference trajectory on the layout of custom agents: the graph alone.
    assert!(!read(fhn(), "figures/layout.svg").contains("reference"));
}

#[test]
fn the_equilibrium_sentence_carries_the_numbers_of_the_run() {
    let html = read(fhn(), "index.html");
    let page = prose(&html);
    let eq = &json(fhn(), "certificate.json")["equilibrium"];
    assert_eq!(eq["verified"], true, "{eq}");
    let radius = eq["radius"].as_f64().expect("a radius");
    let error = eq["error"].as_f64().expect("an error");
    let steps = eq["newton_steps"].as_u64().expect("steps");
    let sweeps = eq["fixed_point_sweeps"].as_u64().expect("sweeps");
    // The FHN ring takes one fixed-point sweep, then Newton.
    assert_eq!(sweeps, 1, "{eq}");
    assert!(
        page.contains(&format!(
            "computed by fixed-point sweeps (1 sweep) and then Newton's method ({steps} steps) and verified by the Krawczyk test"
        )),
        "{page}"
    );
    // The radius printed is a lower bound of the proven one within 3 digits, the error an
    // upper bound within 2: both on their safe side.
    let r = number_after(&page, "exactly one equilibrium lies within ");
    assert!(r <= radius && r >= radius * (1.0 - 1e-2), "{r} vs {radius}");
    let e = number_after(&page, "of the computed x*, and it lies within ");
    assert!(e >= error && e <= error * 1.1, "{e} vs {error}");
    // x* itself, every agent's the same on the ring: its first agent's components.
    let x: Vec<f64> = eq["x"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let v = number_after(&page, "Every agent's <i>x</i><sub>i</sub>* is (");
    assert!((v - x[0]).abs() <= 5e-4 * x[0].abs(), "{v} vs {}", x[0]);
}

#[test]
fn the_state_box_sentence_follows_the_simulation() {
    let html = read(fhn(), "index.html");
    let page = prose(&html);
    assert_eq!(json(fhn(), "simulation.json")["stayed_in_state_box"], true);
    assert!(page.contains("The certificate is local (state_box = 1)"));
    assert!(page.contains("The simulation stayed inside the box at every sample."));
    assert!(page.contains("<dt>State box</dt><dd>stayed inside"));
    assert!(page.contains(
        "The certificate is local: it holds while every agent stays within the state box"
    ));
    // A box the disturbed agent leaves (its peak deviation is about 0.1): the words say so.
    let (_tmp, small) = report("fhn-ring", &["agent.state_box=0.05"], 0);
    let sim = json(&small, "simulation.json");
    assert_eq!(
        sim["stayed_in_state_box"], false,
        "{}",
        sim["stayed_in_state_box"]
    );
    let page = prose(&read(&small, "index.html"));
    assert!(
        page.contains("The simulation LEFT the box"),
        "no word of leaving"
    );
    assert!(!page.contains("stayed inside"));
    assert!(page.contains("<dt>State box</dt><dd>LEFT the box [−0.05, 0.05]"));
}

#[test]
fn a_general_networks_rows_are_its_agents_own() {
    let page = prose(&read(weighted(), "index.html"));
    assert!(page.contains("C2 and C3 per agent: in a general network every row is an agent's own"));
    assert!(!page.contains("per agent class"));
    let classes = &json(weighted(), "certificate.json")["classes"];
    let first = classes[0]["first_agent"].as_u64().expect("a first agent");
    assert!(
        page.contains(&format!(
            "<td class=\"label\">like agent {first} (in-degree"
        )),
        "rows named by their agent"
    );
    assert!(page.contains("Checked again agent by agent, on each of the 30 agents' own rows"));
    assert!(!page.contains("rows of Lemma 1"));
    // Where the weights came from, and their range as the CSV gives them.
    assert!(page.contains("from the N × N matrix in weighted-w.csv"));
    let csv = std::fs::read_to_string("examples/weighted-w.csv").expect("the CSV");
    let w: Vec<f64> = csv
        .split([',', '\n'])
        .filter(|s| !s.trim().is_empty())
        .map(|s| s.trim().parse().expect("a number"))
        .filter(|&x: &f64| x != 0.0)
        .collect();
    let (lo, hi) = w
        .iter()
        .fold((f64::MAX, f64::MIN), |(l, h), &x| (l.min(x), h.max(x)));
    assert!(
        page.contains(&format!("{} links, weights from {lo} to {hi}.", w.len())),
        "the weights' count and range"
    );
}

/// Every text of an SVG, trimmed.
fn texts(svg: &str) -> Vec<String> {
    roxmltree::Document::parse(svg)
        .expect("well-formed SVG")
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect()
}

/// The frame of the matrix (the first unfilled black rectangle) and the filled cells inside
/// it, as (row, column, fill) with the cell size from the frame and `agents`.
fn cells_of(svg: &str, agents: usize) -> Vec<(usize, usize, (u8, u8, u8))> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed SVG");
    let num = |n: roxmltree::Node, k: &str| -> f64 { n.attribute(k).unwrap().parse().unwrap() };
    let rects: Vec<roxmltree::Node> = doc
        .descendants()
        .filter(|n| n.has_tag_name("rect"))
        .collect();
    let frame = rects
        .iter()
        .find(|r| r.attribute("fill") == Some("none") && r.attribute("stroke") == Some("#000000"))
        .expect("the matrix frame");
    let (x0, y0, side) = (num(*frame, "x"), num(*frame, "y"), num(*frame, "width"));
    assert!(
        (num(*frame, "height") - side).abs() < 1e-9,
        "a square matrix"
    );
    let cell = side / agents as f64;
    let hex = |s: &str| {
        let v = |k: usize| u8::from_str_radix(&s[k..k + 2], 16).unwrap();
        (v(1), v(3), v(5))
    };
    rects
        .iter()
        .filter(|r| r.attribute("stroke") == Some("none"))
        .filter(|r| {
            let (x, y) = (num(**r, "x"), num(**r, "y"));
            x >= x0 && y >= y0 && x < x0 + side && y < y0 + side
        })
        .map(|r| {
            let cx = num(*r, "x") + num(*r, "width") / 2.0;
            let cy = num(*r, "y") + num(*r, "height") / 2.0;
            let (row, col) = (((cy - y0) / cell) as usize, ((cx - x0) / cell) as usize);
            (row, col, hex(r.attribute("fill").unwrap()))
        })
        .collect()
}

#[test]
fn the_adjacency_figure_of_an_edge_list_has_one_cell_per_weight() {
    let html = read(weighted(), "index.html");
    for f in [
        "adjacency.svg",
        "adjacency-wide.svg",
        "adjacency.png",
        "adjacency.pdf",
    ] {
        assert!(weighted().join("figures").join(f).exists(), "{f}");
    }
    assert!(html.contains("<figure id=\"fig-adjacency\">"));
    assert!(prose(&html).contains(
        "<b>Figure 2. Weight matrix of the network.</b> The 30 × 30 matrix of the 90 links"
    ));
    let csv = std::fs::read_to_string("examples/weighted-w.csv").expect("the CSV");
    let matrix: Vec<Vec<f64>> = csv
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split(',').map(|v| v.trim().parse().unwrap()).collect())
        .collect();
    for name in ["adjacency.svg", "adjacency-wide.svg"] {
        let cells = cells_of(&read(weighted(), &format!("figures/{name}")), 30);
        let mut drawn: Vec<(usize, usize)> = cells.iter().map(|c| (c.0, c.1)).collect();
        drawn.sort_unstable();
        let mut want: Vec<(usize, usize)> = (0..30)
            .flat_map(|i| (0..30).map(move |j| (i, j)))
            .filter(|&(i, j)| matrix[i][j] != 0.0)
            .collect();
        want.sort_unstable();
        assert_eq!(
            drawn, want,
            "{name}: the cells are the nonzero w_ij, row i hears column j"
        );
        // A larger weight is never drawn lighter (the sum of the channels falls with it).
        let shade = |c: (u8, u8, u8)| u32::from(c.0) + u32::from(c.1) + u32::from(c.2);
        for a in &cells {
            for b in &cells {
                if matrix[a.0][a.1] > matrix[b.0][b.1] {
                    assert!(shade(a.2) <= shade(b.2), "{name}: {a:?} lighter than {b:?}");
                }
            }
        }
    }
    // The weights of the spec's own edges (no layout of agents on a circle for custom states).
    let hop = report("hopfield-chain", &[], 0);
    assert!(
        !hop.1.join("figures/layout.svg").exists(),
        "the matrix replaces the circle"
    );
    let cells = cells_of(&read(&hop.1, "figures/adjacency.svg"), 50);
    assert_eq!(cells.len(), 97);
    assert!(
        cells.iter().all(|&(i, j, _)| i == j + 1 || i == j + 2),
        "i hears i-1 and i-2"
    );
}

#[test]
fn negative_weights_are_drawn_red_and_positive_ones_blue() {
    let src = r#"
name = "signed"
dimension = 1
[topology]
kind = "edges"
agents = 5
edges = [[1, 0], [2, 1], [3, 2], [4, 3], [0, 4]]
weights = [1.0, -2.0, 0.5, -0.5, 2.0]
leader = "all"
[agent]
model = "custom"
dynamics = ["-4*x1"]
desired = "zero"
[protocol]
layers = 0
delay = 0.1
leader_gains = [1.0]
delayed_gains = [0.1]
coupling = "tanh(x)"
coupling_form = "neighbour"
"#;
    let spec = scalecert::spec::parse(src, "signed.toml", &[]).expect("a spec");
    let net = Network::build(&spec.topology).expect("a network");
    let fig = adjacency_figure(&net, &[0], Width::Column).expect("drawn");
    let cells = cells_of(&fig.svg, 5);
    assert_eq!(cells.len(), 5, "{cells:?}");
    let weight = |i: usize, j: usize| match (i, j) {
        (1, 0) => 1.0,
        (2, 1) => -2.0,
        (3, 2) => 0.5,
        (4, 3) => -0.5,
        (0, 4) => 2.0,
        _ => panic!("no link {i} <- {j}"),
    };
    for &(i, j, (r, _, b)) in &cells {
        let w = weight(i, j);
        assert!(
            if w < 0.0 { r > b } else { b > r },
            "w_{i}{j} = {w} drawn as ({r}, _, {b})"
        );
    }
    // The colour bar spans the weights symmetrically, -2 to 2, and labels both ends.
    let t = texts(&fig.svg);
    assert!(
        t.iter().any(|t| t == "−2") && t.iter().any(|t| t == "2"),
        "the bar's ends: {t:?}"
    );
    // Five agents: every row and column labelled.
    for k in 0..5 {
        let n = t.iter().filter(|t| **t == k.to_string()).count();
        assert!(n >= 2, "label {k}: {t:?}");
    }
}

#[test]
fn the_seed_keeps_the_formations_words() {
    // reports/seed is checked byte for byte against a fresh run in report.rs; here, that it
    // says none of the general network's words.
    let page = prose(&std::fs::read_to_string("reports/seed/index.html").expect("seed"));
    assert!(page.contains("C2 and C3 per agent class"));
    assert!(page.contains("(rows of Lemma 1)"));
    assert!(page.contains(" m (agent "));
    for absent in ["fig-adjacency", "equilibrium", "state box", "like agent"] {
        assert!(!page.contains(absent), "{absent}");
    }
}
