//! `scalecert report` of specs whose links have delays of their own (`topology.delays`,
//! DESIGN.md "General networks"): the figure of the link delays, the model section's words, the
//! table of the links and its LaTeX appear exactly when the links differ; their numbers are
//! the spec's (the count, the smallest, the largest and the link that attains it, computed
//! here from the lists the specs are written from); the delay trade-off marks tau_max as the
//! largest link delay; a spec whose links all have one delay reports as the single-delay spec;
//! the reports are the same byte for byte on every run.

use crate::util::{require_tool, scalecert};
use scalecert::certify::{certify, CertifyOptions};
use scalecert::network::Network;
use scalecert::report::analysis::{Analysis, RECORD_EVERY};
use scalecert::report::link_delays::link_delay_facts;
use scalecert::report::{self, OutputFile, Provenance};
use scalecert::sim::{conclude, simulate, SimOptions, SweepRun};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The links of the five-agent network: (i, j, tau_ij), `None` for the one time-varying link,
/// whose delay is [`VARYING`] with the bound [`VARYING_MAX`].
const FIVE_LINKS: [(usize, usize, Option<f64>); 10] = [
    (0, 1, Some(0.043)),
    (1, 0, Some(0.127)),
    (1, 2, Some(0.275)),
    (2, 1, Some(0.08)),
    (2, 3, None),
    (3, 2, Some(0.19)),
    (3, 4, Some(0.061)),
    (4, 3, Some(0.22)),
    (4, 0, Some(0.034)),
    (0, 4, Some(0.155)),
];
const VARYING: &str = "0.1 + 0.05*sin(t)";
const VARYING_MAX: f64 = 0.15;

/// Five hand-position agents on a ring, each hearing both neighbours (10 links), with the
/// seed's gains; `delays` is the TOML of `topology.delays` (or empty, with `protocol` then
/// carrying `delay`).
fn five_spec(delays: &str, protocol_delay: &str) -> String {
    let edges: Vec<String> = FIVE_LINKS
        .iter()
        .map(|(i, j, _)| format!("[{i}, {j}]"))
        .collect();
    format!(
        r#"name = "Five terminals with link delays"
dimension = 1

[topology]
kind = "edges"
agents = 5
edges = [{}]
{delays}
spacing = 2.0

[agent]
model = "hand-position"

[protocol]
layers = 2
{protocol_delay}
leader_gains = [1.4342, 1.536, 0.4937]
delayed_gains = [0.321, 0.436, 0.213]
coupling = "tanh(0.1*x)"

[[disturbance]]
agent = 0
polynomial = [[0.07], [0.02]]
residual = ["0.05*sin(t)*exp(-0.3*t)"]

[simulation]
horizon = 20.0
leader_velocity = [1.0]
"#,
        edges.join(", ")
    )
}

/// `delays = [...]` of [`FIVE_LINKS`].
fn five_delays() -> String {
    let items: Vec<String> = FIVE_LINKS
        .iter()
        .map(|(_, _, d)| match d {
            Some(v) => format!("{v}"),
            None => format!("{{ expr = \"{VARYING}\", max = {VARYING_MAX} }}"),
        })
        .collect();
    format!("delays = [{}]", items.join(", "))
}

/// `text` written as `name` in a new scratch directory.
fn scratch(name: &str, text: &str) -> (tempfile::TempDir, PathBuf) {
    let tmp = tempfile::tempdir().expect("temp dir");
    let path = tmp.path().join(name);
    std::fs::write(&path, text).expect("write the spec");
    (tmp, path)
}

/// `scalecert report SPEC --out DIR` into `dir`, expecting exit 0.
fn report_into(spec: &Path, dir: &Path) {
    scalecert()
        .args(["report", &spec.display().to_string(), "--out"])
        .arg(dir)
        .assert()
        .code(0);
}

/// The report of the five-agent network with its link delays, made once.
fn five() -> &'static Path {
    static DIR: OnceLock<(tempfile::TempDir, PathBuf)> = OnceLock::new();
    &DIR.get_or_init(|| {
        let (tmp, spec) = scratch("five.toml", &five_spec(&five_delays(), ""));
        let out = tmp.path().join("report");
        report_into(&spec, &out);
        (tmp, out)
    })
    .1
}

fn read(dir: &Path, file: &str) -> String {
    std::fs::read_to_string(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// The page's words before the spec, with plain spaces and apostrophes.
fn prose(html: &str) -> String {
    html[..html.find("id=\"spec\"").expect("the spec section")]
        .replace('\u{a0}', " ")
        .replace("&nbsp;", " ")
        .replace("&#x27;", "'")
}

/// `text` without its tags.
fn untagged(text: &str) -> String {
    let mut out = String::new();
    let mut inside = false;
    for c in text.chars() {
        match c {
            '<' => inside = true,
            '>' => inside = false,
            c if !inside => out.push(c),
            _ => {}
        }
    }
    out
}

/// The model section's item on the link delays, without its tags.
fn delay_sentence(html: &str) -> String {
    let page = prose(html);
    let at = page
        .find("Each link has its own delay")
        .expect("the link delays' sentence");
    untagged(&page[at..at + page[at..].find("</li>").expect("its end")])
}

/// Every text of an SVG, in document order, trimmed.
fn texts(svg: &str) -> Vec<String> {
    roxmltree::Document::parse(svg)
        .expect("well-formed SVG")
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect()
}

/// The number as the spec writes it.
fn written(x: f64) -> String {
    format!("{x}")
}

#[test]
fn the_words_carry_the_specs_numbers() {
    let html = read(five(), "index.html");
    let words = delay_sentence(&html);
    // The spec's own numbers: ten links, all distinct, the varying one counted by its bound.
    let bounds: Vec<f64> = FIVE_LINKS
        .iter()
        .map(|(_, _, d)| d.unwrap_or(VARYING_MAX))
        .collect();
    let lo = bounds.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = bounds.iter().copied().fold(0.0, f64::max);
    let (i, j, _) = FIVE_LINKS[bounds.iter().position(|&b| b == hi).expect("a largest")];
    for needle in [
        "given per edge in topology.delays, in the order of the edges".to_string(),
        format!(
            "{} links, {} distinct delays, from {} s to {} s, one of them time-varying (counted by its bound)",
            FIVE_LINKS.len(),
            FIVE_LINKS.len(),
            written(lo),
            written(hi)
        ),
        format!(
            "The largest, τmax = {} s, is the delay of link {i} ← {j} (agent {i} hears agent {j})",
            written(hi)
        ),
        "C1–C3 do not involve the delays; the rate λ̂ of the bound (5) is computed with τmax"
            .to_string(),
        "(drawn in Fig. 2; Table 4 lists the links)".to_string(),
    ] {
        assert!(words.contains(&needle), "{needle:?} not in {words:?}");
    }
    // tau_max as the certificate uses it, in the summary and in certificate.json.
    let cert: serde_json::Value = serde_json::from_str(&read(five(), "certificate.json")).unwrap();
    assert_eq!(cert["tau_max"].as_f64(), Some(hi));
    let page = prose(&html);
    assert!(page.contains(&format!("τ<sub>max</sub> = {} s", written(hi))));
    // The custom coupling sentence is not in a hand-position report; the rows' note and the
    // largest certified delay speak of the links.
    assert!(
        page.contains("convergence rate of (5) at <i>τ</i><sub>max</sub>, the largest link delay")
    );
    assert!(page.contains("unbounded: C1–C3 do not involve the link delays"));
}

#[test]
fn ties_at_tau_max_are_counted_and_the_first_named() {
    // Links 1 <- 2 and 4 <- 3 share the largest delay: the words count them and name the first
    // in the spec's order.
    let delays = five_delays().replace("0.22", "0.275");
    let (_tmp, path) = scratch("ties.toml", &five_spec(&delays, ""));
    let source = std::fs::read_to_string(&path).unwrap();
    let spec = scalecert::spec::parse(&source, &path.display().to_string(), &[]).expect("spec");
    let net = Network::build(&spec.topology).expect("network");
    let facts = link_delay_facts(&spec, &net).expect("link delays");
    assert_eq!(facts.attaining, vec![2, 7]);
    assert_eq!(facts.distinct, 9);
    let words = facts.words(Some(2));
    assert!(
        words.contains(
            "The largest, τ_max = 0.275 s, is the delay of 2 links, the first link 1 ← 2 (agent 1 hears agent 2)."
        ),
        "{words}"
    );
    assert!(words.contains("10 links, 9 distinct delays, from 0.034 s to 0.275 s"));
    // Without the figure the words point at the table alone.
    assert!(facts.words(None).ends_with("(Table 4 lists the links)."));
}

#[test]
fn the_bars_are_the_links_from_the_largest_down_with_tau_max_in_red() {
    for name in ["link-delays.svg", "link-delays-wide.svg"] {
        let svg = read(five(), &format!("figures/{name}"));
        let t = texts(&svg);
        // The labels i ← j, top to bottom: the links sorted by their bounds, largest first.
        let mut sorted: Vec<(usize, usize, f64)> = FIVE_LINKS
            .iter()
            .map(|&(i, j, d)| (i, j, d.unwrap_or(VARYING_MAX)))
            .collect();
        sorted.sort_by(|a, b| b.2.total_cmp(&a.2));
        let labels: Vec<&String> = t.iter().filter(|s| s.contains(" ← ")).collect();
        let want: Vec<String> = sorted
            .iter()
            .map(|(i, j, _)| format!("{i} ← {j}"))
            .collect();
        assert_eq!(labels, want.iter().collect::<Vec<_>>(), "{name}");
        // Each bar's value at its end, the varying one as its bound.
        for (_, _, b) in &sorted {
            let v = written(*b);
            assert!(
                t.iter().any(|s| *s == v || *s == format!("≤ {v}")),
                "{name}: no value {v} in {t:?}"
            );
        }
        assert!(t.iter().any(|s| s == &format!("≤ {VARYING_MAX}")), "{name}");
        // One red bar, the longest; the legend names tau_max with its subscript.
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let width = |n: &roxmltree::Node| -> f64 { n.attribute("width").unwrap().parse().unwrap() };
        let rects: Vec<roxmltree::Node> = doc
            .descendants()
            .filter(|n| n.has_tag_name("rect"))
            .collect();
        let red: Vec<&roxmltree::Node> = rects
            .iter()
            .filter(|r| r.attribute("fill") == Some("#D62728") && width(r) > 100.0)
            .collect();
        assert_eq!(red.len(), 1, "{name}: one bar at tau_max");
        let blue_max = rects
            .iter()
            .filter(|r| r.attribute("fill") == Some("#1F77B4"))
            .map(width)
            .fold(0.0, f64::max);
        assert!(
            width(red[0]) > blue_max,
            "{name}: the red bar is the longest"
        );
        assert!(t.iter().any(|s| s == "max"), "{name}: τ with max below it");
        assert!(
            t.iter().any(|s| s == "link delay (s)"),
            "{name}: the axis in seconds"
        );
    }
}

#[test]
fn a_small_network_lists_its_links_in_a_table_and_in_latex() {
    let html = read(five(), "index.html");
    let table = &html[html
        .find("<table id=\"tab-link-delays\">")
        .expect("Table 4")..];
    let table = &table[..table.find("</table>").unwrap()];
    let rows: Vec<&str> = table.split("<tr>").skip(2).collect();
    assert_eq!(rows.len(), FIVE_LINKS.len());
    for (row, &(i, j, d)) in rows.iter().zip(&FIVE_LINKS) {
        let row = row.replace('\u{a0}', " ");
        assert!(row.contains(&format!("<td>{i} ← {j}</td>")), "{row}");
        match d {
            Some(v) => assert!(row.contains(&format!(">{}</td>", written(v))), "{row}"),
            None => {
                assert!(row.contains(&format!(">≤ {VARYING_MAX}</td>")), "{row}");
                assert!(row.contains(&format!("<code>{VARYING}</code>")), "{row}");
            }
        }
        // In bold (class worst) exactly the link at tau_max.
        assert_eq!(row.contains("worst"), d == Some(0.275), "{row}");
    }
    assert!(prose(&html).contains("<b>Table 4.</b> The delay of each link"));
    assert!(html.contains("<a href=\"link-delays.tex\">link-delays.tex</a>"));
    let tex = read(five(), "link-delays.tex");
    assert!(tex.contains("\\label{tab:scalecert-link-delays}"));
    assert!(tex.contains("$1 \\leftarrow 2$ & \\boldmath\\textbf{$0.275$} \\\\"));
    assert!(tex.contains("$2 \\leftarrow 3$ & \\texttt{0.1 + 0.05*sin(t)} $\\le 0.15$ \\\\"));
    assert_eq!(tex.matches("\\leftarrow").count(), FIVE_LINKS.len() + 1);
}

#[test]
fn the_delay_tradeoff_marks_the_largest_link_delay() {
    let html = read(five(), "index.html");
    let t = texts(&read(five(), "figures/delay.svg"));
    assert!(t.iter().any(|s| s == "largest link delay (s)"), "{t:?}");
    assert!(!t.iter().any(|s| s == "delay τ (s)"));
    let page = untagged(&prose(&html));
    assert!(page.contains("to 0.28305 1/s at the spec's largest link delay τmax = 0.275 s"));
    assert!(page.contains("The spec's τmax is the delay of link 1 ← 2 (agent 1 hears agent 2)."));
    // The seed's single delay keeps its words.
    let seed = untagged(&prose(
        &std::fs::read_to_string("reports/seed/index.html").expect("seed"),
    ));
    assert!(seed.contains("at the spec's τ = 0.33 s"));
    assert!(!seed.contains("link delay"));
}

#[test]
fn links_with_one_delay_report_as_the_single_delay_spec() {
    // Ten links all at 0.2 s collapse to protocol.delay = 0.2: the same report as the spec
    // that says so, but for the spec's own text (shown, hashed and named in the report).
    let same = format!("delays = [{}]", vec!["0.2"; FIVE_LINKS.len()].join(", "));
    let (tmp, links) = scratch("links.toml", &five_spec(&same, ""));
    let single = tmp.path().join("single.toml");
    std::fs::write(&single, five_spec("", "delay = 0.2")).unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    report_into(&links, &a);
    report_into(&single, &b);
    let files = |d: &Path| -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(d.join("figures"))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    assert_eq!(files(&a), files(&b));
    assert!(!files(&a).iter().any(|f| f.starts_with("link-delays")));
    for f in files(&a) {
        let (x, y) = (
            std::fs::read(a.join("figures").join(&f)).unwrap(),
            std::fs::read(b.join("figures").join(&f)).unwrap(),
        );
        assert!(x == y, "figures/{f} differs");
    }
    for f in ["certificate.json", "certificate.tex", "simulation.json"] {
        assert_eq!(read(&a, f), read(&b, f), "{f}");
    }
    assert!(!a.join("link-delays.tex").exists());
    let body = |d: &Path| {
        let html = read(d, "index.html");
        html[html.find("<main>").unwrap()..html.find("id=\"spec\"").unwrap()].to_string()
    };
    assert_eq!(body(&a), body(&b));
    for absent in [
        "link-delays",
        "Each link has its own delay",
        "tab-link-delays",
        "τ_ij",
    ] {
        assert!(!body(&a).contains(absent), "{absent}");
    }
}

/// Every file under `dir` (relative path, bytes), in order.
fn contents(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(p) = stack.pop() {
        for e in std::fs::read_dir(&p).unwrap() {
            let e = e.unwrap().path();
            if e.is_dir() {
                stack.push(e);
            } else {
                let bytes = std::fs::read(&e).unwrap();
                out.push((e.strip_prefix(dir).unwrap().to_path_buf(), bytes));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn link_delay_reports_are_the_same_on_every_run() {
    // The same command twice (the page and the PDF print it, so the same output directory).
    let (tmp, spec) = scratch("five.toml", &five_spec(&five_delays(), ""));
    let out = tmp.path().join("report");
    report_into(&spec, &out);
    let first = contents(&out);
    report_into(&spec, &out);
    let second = contents(&out);
    assert_eq!(first.len(), second.len());
    assert!(first
        .iter()
        .any(|(p, _)| p.ends_with("figures/link-delays.svg")));
    for ((p, x), (q, y)) in first.iter().zip(&second) {
        assert_eq!(p, q);
        assert!(x == y, "{} differs between two runs", p.display());
    }
    // In memory, the ring's whole report twice alike.
    let ring = ring_analysis();
    let (x, y) = (render(ring), render(ring));
    assert_eq!(x.len(), y.len());
    for (a, b) in x.iter().zip(&y) {
        assert!(a == b, "{} differs between two renderings", a.path);
    }
}

/// A ring of 100 robots whose 200 links take their delays from a CSV matrix: all distinct,
/// 0.02 s + 1 ms per link in the order of the matrix, except the largest, [`RING_MAX`] on the
/// link [`RING_ARGMAX`].
const RING_AGENTS: usize = 100;
const RING_MAX: f64 = 0.3;
const RING_ARGMAX: (usize, usize) = (37, 38);

/// The analysis of the ring's own network, without the sweep over the family's sizes: the
/// delays are a matrix for these 100 robots, and the other sizes of the family have none
/// (the report's sweep does not simulate them yet), so this is what `analyse` computes for
/// the spec's network.
fn ring_analysis() -> &'static (Analysis, Provenance) {
    static RING: OnceLock<(tempfile::TempDir, (Analysis, Provenance))> = OnceLock::new();
    &RING
        .get_or_init(|| {
            let tmp = tempfile::tempdir().unwrap();
            let mut csv = String::new();
            let mut k = 0;
            for i in 0..RING_AGENTS {
                let row: Vec<String> = (0..RING_AGENTS)
                    .map(|j| {
                        let hears = j == (i + 1) % RING_AGENTS || (j + 1) % RING_AGENTS == i;
                        if !hears {
                            return "0".to_string();
                        }
                        k += 1;
                        if (i, j) == RING_ARGMAX {
                            written(RING_MAX)
                        } else {
                            format!("{:.3}", 0.02 + 0.001 * k as f64)
                        }
                    })
                    .collect();
                csv.push_str(&row.join(","));
                csv.push('\n');
            }
            std::fs::write(tmp.path().join("tau.csv"), csv).unwrap();
            let source = format!(
                r#"name = "Ring of {RING_AGENTS} with link delays"
dimension = 2
[topology]
kind = "ring"
agents = {RING_AGENTS}
spacing = 0.5
delays = {{ csv = "tau.csv" }}
[protocol]
layers = 2
leader_gains = [1.4342, 1.536, 0.4937]
delayed_gains = [0.321, 0.436, 0.213]
coupling = "tanh(0.1*x)"
[[disturbance]]
agent = 0
residual = ["0.05*sin(t)*exp(-0.3*t)", "0.06*sin(t)*exp(-0.3*t)"]
[simulation]
horizon = 10.0
leader_velocity = [0.04, 0.0]
"#
            );
            let path = tmp.path().join("ring.toml");
            std::fs::write(&path, &source).unwrap();
            let spec = scalecert::spec::parse(&source, &path.display().to_string(), &[])
                .expect("the ring parses");
            let net = Network::build(&spec.topology).expect("network");
            let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).expect("cert");
            let mut opts = SimOptions::from_spec(&spec);
            opts.record_every = Some(RECORD_EVERY);
            let sim = simulate(&spec, &net, &cert, &opts, None).expect("simulation");
            let single = conclude(None, vec![SweepRun::new(&spec, &net, &sim)]);
            let landscape = report::landscape(&spec, &net, &cert).expect("landscape");
            let delay = report::delay_tradeoff(&cert).ok();
            let link_delays = link_delay_facts(&spec, &net);
            let a = Analysis {
                spec,
                net,
                cert,
                sim,
                sweep: None,
                no_sweep: Some("the delays are given for these 100 agents only".into()),
                family_sizes: 0,
                single,
                landscape,
                delay,
                link_delays,
            };
            let prov = Provenance {
                spec_source: source,
                spec_path: "ring.toml".into(),
                command: "scalecert report ring.toml --out ring".into(),
            };
            (tmp, (a, prov))
        })
        .1
}

fn render(ring: &(Analysis, Provenance)) -> Vec<OutputFile> {
    report::render(&ring.0, &ring.1).expect("the ring renders")
}

fn file<'a>(files: &'a [OutputFile], path: &str) -> Option<&'a OutputFile> {
    files.iter().find(|f| f.path == path)
}

#[test]
fn many_links_are_drawn_as_their_cumulative_count_and_not_listed() {
    let ring = ring_analysis();
    let files = render(ring);
    let html = String::from_utf8(file(&files, "index.html").unwrap().bytes.clone()).unwrap();
    let words = delay_sentence(&html);
    let links = 2 * RING_AGENTS;
    let (i, j) = RING_ARGMAX;
    for needle in [
        "from the N × N matrix in tau.csv (row i, column j: the delay with which agent i hears agent j)".to_string(),
        // 0.021 s is the first link's (k = 1); the matrix holds no smaller one.
        format!("{links} links, {links} distinct delays, from 0.021 s to {} s.", written(RING_MAX)),
        format!("is the delay of link {i} ← {j} (agent {i} hears agent {j})"),
        "(drawn in Fig. 2)".to_string(),
    ] {
        assert!(words.contains(&needle), "{needle:?} not in {words:?}");
    }
    assert!(!words.contains("Table 4") && !words.contains("time-varying"));
    assert!(!html.contains("tab-link-delays"));
    assert!(file(&files, "link-delays.tex").is_none());
    // The figure: the count against the delay, the dot at tau_max named by its link; no bars.
    for name in ["figures/link-delays.svg", "figures/link-delays-wide.svg"] {
        let svg = String::from_utf8(file(&files, name).expect(name).bytes.clone()).unwrap();
        let t = texts(&svg);
        assert!(
            t.iter().any(|s| s == "links with delay ≤ τ"),
            "{name}: {t:?}"
        );
        assert!(t.iter().any(|s| s == "delay τ (s)"), "{name}");
        assert!(
            t.iter().any(|s| s == &format!("link {i} ← {j}")),
            "{name}: {t:?}"
        );
        assert!(
            t.iter().any(|s| s == &links.to_string()),
            "{name}: the count's axis reaches every link"
        );
        assert_eq!(t.iter().filter(|s| s.contains(" ← ")).count(), 1, "{name}");
    }
    let cap = untagged(&prose(&html));
    assert!(cap.contains(&format!(
        "How many of the {links} links have a delay τij of at most τ"
    )));
    // The family's words stay the ring's.
    assert!(cap.contains(&format!(
        "A ring of {RING_AGENTS} agents 0.5 m apart on a circle"
    )));
}

/// The figures of the link delays and `link-delays.tex` go into a two-column paper as they
/// are, as the seed's do (report.rs): pdflatex compiles them without a warning or an overfull
/// box.
#[test]
fn pdflatex_takes_the_link_delay_table_and_figures() {
    if !require_tool("pdflatex", "-v", "LaTeX test of the link delays") {
        return;
    }
    let work = tempfile::tempdir().unwrap();
    std::fs::copy(
        five().join("link-delays.tex"),
        work.path().join("link-delays.tex"),
    )
    .unwrap();
    for f in ["link-delays.pdf", "link-delays-wide.pdf"] {
        std::fs::copy(five().join("figures").join(f), work.path().join(f)).unwrap();
    }
    let paper = "\\documentclass[10pt,twocolumn]{article}\n\
         \\usepackage[paperwidth=8.5in,paperheight=11in,textwidth=7.16in,textheight=9.5in,columnsep=0.16in]{geometry}\n\
         \\usepackage{graphicx}\n\\usepackage{booktabs}\n\\begin{document}\n\\input{link-delays.tex}\n\
         \\begin{figure}[t]\\centering\\includegraphics{link-delays.pdf}\\caption{c}\\end{figure}\n\
         \\begin{figure*}[t]\\centering\\includegraphics{link-delays-wide.pdf}\\caption{w}\\end{figure*}\n\
         \\end{document}\n";
    std::fs::write(work.path().join("paper.tex"), paper).unwrap();
    for _ in 0..2 {
        let out = std::process::Command::new("pdflatex")
            .current_dir(work.path())
            .args(["-interaction=nonstopmode", "-halt-on-error", "paper.tex"])
            .output()
            .expect("pdflatex runs");
        let log = std::fs::read_to_string(work.path().join("paper.log")).unwrap_or_default();
        assert!(out.status.success(), "pdflatex failed:\n{log}");
    }
    let log = std::fs::read_to_string(work.path().join("paper.log")).unwrap();
    for bad in ["Warning", "Overfull", "Underfull", "Missing character"] {
        let lines: Vec<&str> = log.lines().filter(|l| l.contains(bad)).collect();
        assert!(lines.is_empty(), "{bad} in the log: {lines:?}");
    }
}
