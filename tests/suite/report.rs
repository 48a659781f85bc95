//! `scalecert report`: the committed seed report is what the README's main command writes,
//! byte for byte; the HTML works in a real browser; the PDF has its pages, its text and its
//! fonts; bad output directories are refused; user strings are escaped.

use crate::util::{repo, require_tool, scalecert};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Every file under `dir`, by relative path.
fn files_under(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(base: &Path, dir: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        for e in std::fs::read_dir(dir).expect("readable directory") {
            let p = e.expect("entry").path();
            if p.is_dir() {
                walk(base, &p, out);
            } else {
                let rel = p.strip_prefix(base).expect("under base");
                out.insert(
                    rel.to_string_lossy().replace('\\', "/"),
                    std::fs::read(&p).expect("readable file"),
                );
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// The seed report generated once per test binary, the way the README's main command does
/// (`report examples/seed.toml --out reports/seed`, run from a checkout's root): a copy of the
/// example in a scratch directory, so the recorded command and paths are the same.
fn generated() -> &'static Path {
    static DIR: OnceLock<(tempfile::TempDir, PathBuf)> = OnceLock::new();
    let (_, root) = DIR.get_or_init(|| {
        let tmp = tempfile::tempdir().expect("temp dir");
        let root = tmp.path().to_path_buf();
        std::fs::create_dir_all(root.join("examples")).expect("mkdir");
        std::fs::copy(
            repo().join("examples/seed.toml"),
            root.join("examples/seed.toml"),
        )
        .expect("copy seed");
        scalecert()
            .current_dir(&root)
            .args(["report", "examples/seed.toml", "--out", "reports/seed"])
            .assert()
            .code(0);
        (tmp, root)
    });
    DIR.get()
        .map(|(_, r)| r.as_path())
        .unwrap_or(root.as_path())
}

/// The text of a PDF by poppler's `pdftotext` (`-bbox` among `args` for word boxes): lopdf
/// cannot read the ToUnicode maps Typst writes. `None` only where pdftotext is missing
/// ([`require_tool`]: a failure under SCALECERT_REQUIRE_TOOLS, else an announced skip); a
/// pdftotext that runs and fails on the PDF fails the test (it used to count as missing).
fn pdf_text(pdf: &Path, args: &[&str]) -> Option<String> {
    if !require_tool("pdftotext", "-v", "PDF text check") {
        return None;
    }
    let out = std::process::Command::new("pdftotext")
        .args(args)
        .arg(pdf)
        .arg("-")
        .output()
        .expect("pdftotext runs");
    assert!(
        out.status.success(),
        "pdftotext failed on {}: {}",
        pdf.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    Some(String::from_utf8_lossy(&out.stdout).into())
}

/// The seven figures the seed report draws (each at two widths and in three formats).
const FIGURES: [&str; 7] = [
    "formation",
    "per-circle",
    "per-distance",
    "deviations",
    "bound",
    "landscape",
    "delay",
];

fn seed_report() -> PathBuf {
    generated().join("reports/seed")
}

/// `x` rounded at five decimals to its safe side (`down` for a lower bound), as the report
/// must print the library's rigorous bound of the exact value `x`. `x` comes from the
/// independent reference, which agrees with the library's bounds to 1e-12 relative
/// (certify_reference.rs; lambda_hat and gamma to 4e-12 by the propagation argued there), so
/// both round alike unless a multiple of 1e-5 lies within 1e-11 |x| of `x`: that is asserted,
/// so the expected digits are decided by the reference alone.
fn safe5(x: f64, down: bool) -> String {
    let scaled = x * 1e5;
    let frac = scaled - scaled.floor();
    let tol = 1e-11 * scaled.abs() + 1e-9;
    assert!(
        frac > tol && 1.0 - frac > tol,
        "{x} lies too close to a five-decimal boundary for the reference to decide its digits"
    );
    let k = if down { scaled.floor() } else { scaled.ceil() };
    format!("{:.5}", k / 1e5)
}

/// |a| at six significant digits (the transform's printed precision), rounded to nearest.
fn sig6(a: f64) -> String {
    let decimals = 5 - a.abs().log10().floor() as i32;
    format!("{:.*}", decimals.max(0) as usize, a.abs())
}

/// What the seed report must print for its certificate, derived without the library: the
/// reference (util/reference.rs: full Kronecker blocks, dense eigenvalues and SVD, vertex
/// enumeration) at the transform of the report's certificate.json, lambda_hat by bisection,
/// margin and gamma from their formulas, each rounded to its safe side at five decimals
/// ([`safe5`]); and the transform itself at six significant digits. The transform is the
/// search's choice, not a quantity with a closed form (its optimality is checked against the
/// brute force in certify_reference.rs); only its printing is checked here. In the order
/// sigma_bar, sigma_under, margin, lambda_hat, kappa, gamma, alpha_1, alpha_2.
fn seed_printed_constants() -> &'static [String] {
    static PRINTED: OnceLock<Vec<String>> = OnceLock::new();
    PRINTED.get_or_init(|| {
        use crate::util::reference::{lambda_hat, Model, P, SEED_DELAYED};
        let cert: serde_json::Value = serde_json::from_slice(
            &std::fs::read(seed_report().join("certificate.json")).expect("certificate.json"),
        )
        .expect("JSON");
        let alpha: Vec<f64> = cert["transform"]
            .as_array()
            .expect("a transform")
            .iter()
            .map(|a| a.as_f64().expect("a number"))
            .collect();
        let spec = crate::util::load("examples/seed.toml", &[]);
        let m = Model {
            leader: spec.protocol.leader_gains.clone(),
            instant: vec![0.0; 3],
            delayed: SEED_DELAYED.to_vec(),
            n: 2,
            s_lo: 0.0,
            s_hi: 0.1, // tanh(0.1 x)' = 0.1 sech^2(0.1 x): sup 0.1, inf 0
            p: P::Two,
        };
        assert_eq!(spec.protocol.delayed_gains, SEED_DELAYED);
        assert!(spec.protocol.instant_gains.iter().all(|&b| b == 0.0));
        // The circles family: in-degree 2 (circle 1) and 3, every agent hearing the leader.
        let (sb, su, kappa) = m.constants(&alpha, &[(true, 2), (true, 3)]);
        let lam = lambda_hat(sb, su, spec.protocol.delay.max());
        let mut out = vec![
            safe5(sb, true),
            safe5(su, false),
            safe5(sb - su, true),
            safe5(lam, true),
            safe5(kappa, false),
            safe5(kappa / (sb - su), false),
        ];
        out.extend(alpha.iter().map(|&a| sig6(a)));
        out
    })
}

#[test]
fn readme_main_command_regenerates_the_committed_seed_report_byte_for_byte() {
    let readme = std::fs::read_to_string(repo().join("README.md")).expect("README");
    let first_block = readme
        .split("```sh\n")
        .nth(1)
        .and_then(|b| b.split("\n```").next())
        .expect("README opens with a sh block");
    assert_eq!(
        first_block.trim(),
        "cargo run --release -- report examples/seed.toml --out reports/seed",
        "the README's main command changed; this test regenerates what it writes"
    );
    let fresh = files_under(&seed_report());
    let committed = files_under(&repo().join("reports/seed"));
    let names = |m: &BTreeMap<String, Vec<u8>>| m.keys().cloned().collect::<Vec<_>>();
    assert_eq!(names(&fresh), names(&committed), "the same files");
    for (name, bytes) in &fresh {
        assert!(
            committed[name] == *bytes,
            "reports/seed/{name} differs from a fresh run; regenerate it with the README's main command"
        );
    }
}

#[test]
fn report_directory_has_every_promised_file() {
    let files = files_under(&seed_report());
    for f in [
        "index.html",
        "report.pdf",
        "certificate.json",
        "certificate.tex",
        "simulation.json",
    ] {
        assert!(files.contains_key(f), "missing {f}");
    }
    for id in FIGURES {
        for suffix in ["", "-wide"] {
            for ext in ["svg", "png", "pdf"] {
                let name = format!("figures/{id}{suffix}.{ext}");
                assert!(
                    files.get(&name).is_some_and(|b| b.len() > 500),
                    "missing or empty {name}"
                );
            }
        }
    }
    let cert: serde_json::Value =
        serde_json::from_slice(&files["certificate.json"]).expect("certificate.json parses");
    assert_eq!(cert["certified"], true);
    let tex = String::from_utf8(files["certificate.tex"].clone()).expect("utf-8");
    assert!(
        tex.contains("\\toprule") && tex.contains("\\bottomrule"),
        "{tex}"
    );
    // sigma_bar, a lower bound: the reference's value rounded down at five decimals.
    let sigma_bar = &seed_printed_constants()[0];
    assert!(
        tex.contains(&format!(
            "$\\bar\\sigma$ & lower bound, s$^{{-1}}$ & ${sigma_bar}$"
        )),
        "{tex}"
    );
}

#[test]
fn html_is_self_contained_and_leads_with_the_verdict() {
    let html = std::fs::read_to_string(seed_report().join("index.html")).expect("index.html");
    let verdict = html.find("id=\"verdict\"").expect("verdict section");
    let table = html
        .find("id=\"certificate\"")
        .expect("certificate section");
    assert!(verdict < table, "the verdict comes first");
    assert!(html.contains("Certified for every number of agents"));
    assert_eq!(
        html.matches("<svg").count(),
        2 * FIGURES.len(),
        "seven inline figures at both widths"
    );
    // Prose: no code-style exponent, numbers bound to their units and relations.
    horizon_deviation_is_an_upper_bound(&html);
    let sigma_bar = &seed_printed_constants()[0];
    assert!(
        html.contains(&format!("σ̄\u{a0}=\u{a0}{sigma_bar}\u{a0}&gt;\u{a0}σ̲")),
        "the headline"
    );
    let spec = crate::util::load("examples/seed.toml", &[]);
    assert!(
        html.contains(&format!(
            "over the {}\u{a0}s horizon",
            spec.simulation.horizon
        )),
        "a caption"
    );
    residual_bound_is_safe_and_close(&html);
    let (ties, links) = inner_links_and_ties();
    // What a reader needs (issue items 8 and 12): numbered tables with captions, the terms
    // of (5) defined with the run's values, the class attaining each condition marked (not
    // every row), the tie-break rule, the unused [design] table marked.
    for needle in [
        "<b>Table 1.</b> Certificate constants of Proposition 1.",
        "<b>Table 3.</b>",
        // H_x = 0 exactly: the seed has no [simulation] offsets, so its history is the
        // desired formation itself (asserted below); 0 printed at five decimals.
        "the largest initial error (at most 0.00000&nbsp;m in the simulated run)",
        &format!("{ties} of the {links} links to an inner circle), it hears the one at the smaller angle"),
        "its <code>[design]</code> table is read by <code>scalecert design</code> only",
    ] {
        assert!(html.contains(needle), "missing: {needle}");
    }
    assert!(
        spec.simulation.offsets.is_empty(),
        "H_x = 0 needs no offsets"
    );
    assert_eq!(
        html.matches("num worst\"").count(),
        2,
        "one marked cell per condition"
    );
    let prose = &html[..html.find("id=\"spec\"").expect("the spec section")];
    assert!(
        !prose.contains("exp(") && !prose.contains("tau_max"),
        "fake math"
    );
    for forbidden in [
        "<script",
        "<link",
        "src=\"http",
        "href=\"http",
        "url(http",
        "@import",
    ] {
        assert!(
            !html.contains(forbidden),
            "external or active content: {forbidden}"
        );
    }
    assert!(html.contains("scalecert report examples/seed.toml --out reports/seed"));
    assert!(html.contains("aria-label="), "figures carry alt text");
    // Every data file the report writes is linked from the page.
    for file in [
        "report.pdf",
        "certificate.tex",
        "certificate.json",
        "simulation.json",
        "sweep.json",
    ] {
        assert!(seed_report().join(file).exists(), "{file}");
        assert!(
            html.contains(&format!("href=\"{file}\"")),
            "{file} is not linked"
        );
    }
}

#[test]
fn pdf_has_pages_text_and_embedded_fonts() {
    let bytes = std::fs::read(seed_report().join("report.pdf")).expect("report.pdf");
    let doc = lopdf::Document::load_mem(&bytes).expect("the PDF parses");
    let pages = doc.get_pages();
    assert!((3..=7).contains(&pages.len()), "{} pages", pages.len());
    let pdf = seed_report().join("report.pdf");
    if let Some(text) = pdf_text(&pdf, &[]) {
        let flat: String = text.split_whitespace().collect::<Vec<_>>().join(" ");
        assert!(
            flat.contains("Certified for every number of agents"),
            "verdict text: {flat:.400}"
        );
        // The certificate's numbers, rounded to their safe side (sigma_bar, the margin
        // and lambda_hat down; sigma_under, kappa and gamma up).
        for number in &seed_printed_constants()[..6] {
            assert!(
                flat.contains(number.as_str()),
                "certificate number {number} missing"
            );
        }
    }
    if let Some(bbox) = pdf_text(&pdf, &["-bbox"]) {
        let blank = page_blanks(&bbox);
        assert_eq!(blank.len(), pages.len(), "{blank:?}");
        // No page but the last has a hole; the last ends where the report does, and holds
        // more than a spilled line or two.
        let (last, before) = blank.split_last().expect("pages");
        for (k, b) in before.iter().enumerate() {
            assert!(
                *b <= 0.40,
                "page {} is {:.0}% empty: {blank:?}",
                k + 1,
                b * 100.0
            );
        }
        assert!(*last <= 0.85, "the last page is a spill: {blank:?}");
    }
    let mut fonts = 0;
    for (_, obj) in doc.objects.iter() {
        let Ok(dict) = obj.as_dict() else { continue };
        if dict.get(b"Type").and_then(|t| t.as_name()).ok() != Some(b"FontDescriptor".as_slice()) {
            continue;
        }
        fonts += 1;
        let embedded = [b"FontFile".as_slice(), b"FontFile2", b"FontFile3"]
            .iter()
            .any(|k| dict.has(k));
        let name = dict
            .get(b"FontName")
            .and_then(|n| n.as_name())
            .map(|n| String::from_utf8_lossy(n).to_string())
            .unwrap_or_default();
        assert!(embedded, "font {name} is not embedded");
    }
    assert!(fonts >= 2, "{fonts} font descriptors");
}

/// The blank part of each page below its last line of text, as a fraction of the text area
/// (A4 with the template's 2.4 cm top and bottom margins; the header and the page number
/// sit in the margins and do not count), from `pdftotext -bbox`.
fn page_blanks(bbox: &str) -> Vec<f64> {
    const MARGIN: f64 = 2.4 / 2.54 * 72.0;
    let num = |tag: &str, k: &str| -> f64 {
        let key = format!("{k}=\"");
        let at = tag.find(&key).map(|i| i + key.len()).unwrap_or(0);
        tag[at..]
            .split('"')
            .next()
            .unwrap_or("0")
            .parse()
            .unwrap_or(0.0)
    };
    let mut out = Vec::new();
    for page in bbox.split("<page ").skip(1) {
        let height = num(page, "height");
        let bottom = page
            .split("<word ")
            .skip(1)
            .map(|w| num(w, "yMax"))
            .filter(|&y| y > MARGIN && y < height - MARGIN)
            .fold(MARGIN, f64::max);
        out.push((height - MARGIN - bottom) / (height - 2.0 * MARGIN));
    }
    out
}

#[test]
fn browser_renders_the_html_report() {
    let chromium = ["chromium-browser", "google-chrome"]
        .into_iter()
        .find(|c| {
            std::process::Command::new(c)
                .arg("--version")
                .output()
                .is_ok_and(|o| o.status.success())
        })
        .unwrap_or("chromium");
    if !require_tool(chromium, "--version", "browser test") {
        return;
    }
    // A copy of the report: the harness page written next to it must not show up in the
    // shared report directory, which other tests compare file by file.
    let copy = tempfile::tempdir().expect("temp dir");
    for (name, bytes) in files_under(&seed_report()) {
        let to = copy.path().join(&name);
        std::fs::create_dir_all(to.parent().expect("a parent")).expect("mkdir");
        std::fs::write(to, bytes).expect("copy the report");
    }
    let dir = copy.path().to_path_buf();
    // Nothing is ever written into the generated report (which another test compares file by
    // file) or into the committed reports/seed.
    assert!(!dir.starts_with(repo()) && !dir.starts_with(generated()));
    let run = |url: &str, extra: &[&str]| {
        let profile = tempfile::tempdir().expect("profile dir");
        let out = std::process::Command::new(chromium)
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--disable-background-networking",
                "--no-first-run",
                "--allow-file-access-from-files",
                "--enable-logging=stderr",
                "--v=0",
                "--virtual-time-budget=10000",
            ])
            .arg(format!("--user-data-dir={}", profile.path().display()))
            .args(extra)
            .arg("--dump-dom")
            .arg(url)
            .output()
            .expect("chromium runs");
        (
            String::from_utf8_lossy(&out.stdout).to_string(),
            String::from_utf8_lossy(&out.stderr).to_string(),
        )
    };
    // 1. The page itself: no console messages or uncaught errors.
    let (dom, log) = run(&format!("file://{}", dir.join("index.html").display()), &[]);
    assert!(
        dom.contains("Certified for every number of agents"),
        "verdict in the DOM"
    );
    let console: Vec<&str> = log.lines().filter(|l| l.contains(":CONSOLE")).collect();
    assert!(console.is_empty(), "console output: {console:?}");
    // 2. A harness page measures every figure in the laid-out report.
    let harness = dir.join("harness.html");
    std::fs::write(
        &harness,
        r#"<!DOCTYPE html><html><body><pre id="out">pending</pre>
<iframe id="f" src="index.html" style="width:1200px;height:900px"></iframe>
<iframe id="p" src="index.html" style="width:420px;height:900px"></iframe>
<script>
var results = {};
function measure(d) {
  var figs = Array.prototype.filter.call(d.querySelectorAll('figure .plot'), function (p) {
    return p.getBoundingClientRect().width > 0;
  });
  var sizes = figs.map(function (p) {
    var s = p.querySelector('svg'); var r = s.getBoundingClientRect();
    return [Math.round(r.width), Math.round(r.height)];
  });
  var text = 1e9;
  figs.forEach(function (p) {
    var s = p.querySelector('svg'); var r = s.getBoundingClientRect();
    var scale = r.width / s.viewBox.baseVal.width;
    Array.prototype.forEach.call(s.querySelectorAll('text'), function (t) {
      text = Math.min(text, parseFloat(t.getAttribute('font-size')) * scale);
    });
  });
  var lines = Array.prototype.map.call(d.querySelectorAll('#tab-classes td.label'), function (td) {
    var st = d.defaultView.getComputedStyle(td);
    var inner = td.getBoundingClientRect().height - parseFloat(st.paddingTop) - parseFloat(st.paddingBottom);
    return inner / parseFloat(st.lineHeight);
  });
  var v = d.getElementById('verdict');
  return { sizes: sizes, column: figs.filter(function (p) { return p.classList.contains('column'); }).length,
           text_px: text, scroll: d.documentElement.scrollWidth, width: d.documentElement.clientWidth,
           label_lines: Math.max.apply(null, lines), verdict: v ? v.textContent.trim() : '' };
}
function done(id, doc) {
  results[id] = measure(doc);
  if (results.f && results.p) {
    document.getElementById('out').textContent = 'RESULT ' + JSON.stringify(results) + ' END';
  }
}
['f', 'p'].forEach(function (id) {
  document.getElementById(id).addEventListener('load', function () { done(id, this.contentDocument); });
});
</script></body></html>"#,
    )
    .expect("write harness");
    let (dom, _) = run(&format!("file://{}", harness.display()), &[]);
    let _ = std::fs::remove_file(&harness);
    let json = dom
        .split("RESULT ")
        .nth(1)
        .and_then(|s| s.split(" END").next())
        .expect("the harness reported")
        .replace("&amp;", "&")
        .replace("&lt;", "<")
        .replace("&gt;", ">");
    let all: serde_json::Value = serde_json::from_str(&json).expect("harness JSON");
    // A desktop window: the seven wide figures, text at least 8 pt (10.7 CSS px).
    let v = &all["f"];
    let sizes = v["sizes"].as_array().expect("sizes");
    assert_eq!(sizes.len(), FIGURES.len(), "seven figures laid out: {v}");
    assert_eq!(v["column"], 0, "{v}");
    for s in sizes {
        let (w, h) = (s[0].as_f64().unwrap_or(0.0), s[1].as_f64().unwrap_or(0.0));
        assert!(w > 300.0 && h > 150.0, "figure rendered at {w} x {h}");
    }
    assert!(
        v["verdict"].as_str().unwrap_or("").starts_with("Certified"),
        "{v}"
    );
    // A phone, 420 px: nothing wider than the screen, the column figures with legible
    // text (at least 9 CSS px; the wide figures would shrink it to about 6), and the class
    // labels on at most two lines.
    let p = &all["p"];
    assert_eq!(
        p["column"],
        FIGURES.len(),
        "the column figures on a phone: {p}"
    );
    assert!(
        p["scroll"].as_f64().unwrap() <= p["width"].as_f64().unwrap(),
        "the page scrolls sideways at 420 px: {p}"
    );
    assert!(
        p["text_px"].as_f64().unwrap() >= 9.0,
        "figure text at 420 px: {p}"
    );
    assert!(
        p["label_lines"].as_f64().unwrap() <= 2.2,
        "class labels wrap: {p}"
    );
    assert!(
        v["text_px"].as_f64().unwrap() >= 10.0,
        "figure text at 1200 px: {v}"
    );
}

#[test]
fn refuses_a_directory_that_is_not_a_report_and_leaves_it_alone() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let precious = tmp.path().join("notes.txt");
    std::fs::write(&precious, "keep me").expect("write");
    scalecert()
        .args([
            "report",
            &repo().join("examples/seed.toml").display().to_string(),
            "--out",
        ])
        .arg(tmp.path())
        .assert()
        .code(2)
        .stderr(predicates::str::contains("holds no scalecert report"));
    assert_eq!(
        std::fs::read_to_string(&precious).expect("still there"),
        "keep me"
    );
    assert_eq!(
        std::fs::read_dir(tmp.path()).expect("dir").count(),
        1,
        "nothing written"
    );
}

#[test]
fn bad_spec_writes_nothing() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let spec = tmp.path().join("bad.toml");
    std::fs::write(&spec, "name = \"x\"\ndimension = 0\n").expect("write");
    let out = tmp.path().join("out");
    scalecert()
        .args([
            "report",
            &spec.display().to_string(),
            "--out",
            &out.display().to_string(),
        ])
        .assert()
        .code(2)
        .stderr(predicates::str::contains("bad.toml:2"));
    assert!(!out.exists(), "no output directory on bad input");
    assert_eq!(
        std::fs::read_dir(tmp.path()).expect("dir").count(),
        1,
        "no staging left"
    );
}

/// A name full of HTML and Typst syntax, and a spec comment that tries to close the code
/// block: both documents show them literally (HTML-escaped; Typst-escaped or read as a raw
/// file) and the PDF still typesets. The q = 1 path also exercises the skipped figure
/// (no circles) and the slice landscape.
#[test]
fn user_strings_are_escaped_in_html_and_typst() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let src =
        std::fs::read_to_string(repo().join("examples/path-one-layer.toml")).expect("example");
    let name = r#"<b>Tom & "Jerry"</b> #set text(red) $x$ *y* _z_ \ @ref [a] `c` // </code></pre>"#;
    let src = src.replacen(
        "name = \"Path of 20, one layer\"",
        &format!("name = '{name}'\n# </code></pre><script>alert(1)</script>"),
        1,
    );
    let spec = tmp.path().join("odd.toml");
    std::fs::write(&spec, &src).expect("write spec");
    let out = tmp.path().join("out");
    let status = scalecert()
        .args([
            "report",
            &spec.display().to_string(),
            "--out",
            &out.display().to_string(),
        ])
        .output()
        .expect("runs");
    assert!(
        matches!(status.status.code(), Some(0 | 1)),
        "report ran: {}",
        String::from_utf8_lossy(&status.stderr)
    );
    let html = std::fs::read_to_string(out.join("index.html")).expect("index.html");
    assert!(
        html.contains("&lt;b&gt;Tom &amp; &quot;Jerry&quot;&lt;&#x2F;b&gt;")
            || html.contains("&lt;b&gt;Tom &amp; &quot;Jerry&quot;&lt;/b&gt;"),
        "name escaped"
    );
    assert!(
        !html.contains("<b>Tom"),
        "raw markup from the spec leaked into the HTML"
    );
    assert!(
        !html.contains("<script>alert"),
        "the spec's text leaked unescaped"
    );
    assert!(
        html.contains(
            "Not drawn: maximum deviation on each circle (the topology is not a family of circles)."
        ),
        "the skipped per-circle figure is explained"
    );
    let pdf = out.join("report.pdf");
    assert!(
        lopdf::Document::load(&pdf).is_ok(),
        "the PDF typeset and parses"
    );
    if let Some(text) = pdf_text(&pdf, &[]) {
        assert!(
            text.contains("#set text(red) $x$ *y* _z_"),
            "the name is printed literally"
        );
    }
}

/// One rounding per quantity everywhere (issue: gamma was 21.781 in the delay figure, 21.782
/// in a caption, 21.78115 in the table): every occurrence of a constant's leading digits in
/// the page, the LaTeX table, the figures and the PDF's text continues as the one rounding
/// the certificate table prints.
#[test]
fn every_rendering_prints_a_constant_alike() {
    let dir = seed_report();
    let mut texts: Vec<(String, String)> = ["index.html", "certificate.tex"]
        .iter()
        .map(|f| {
            (
                f.to_string(),
                std::fs::read_to_string(dir.join(f)).expect(f),
            )
        })
        .collect();
    for entry in std::fs::read_dir(dir.join("figures")).expect("figures") {
        let p = entry.expect("entry").path();
        if p.extension().is_some_and(|e| e == "svg") {
            texts.push((
                p.display().to_string(),
                std::fs::read_to_string(&p).unwrap(),
            ));
        }
    }
    if let Some(text) = pdf_text(&dir.join("report.pdf"), &[]) {
        texts.push(("report.pdf".into(), text));
    }
    // (leading digits, the one printed value): sigma_bar, sigma_under, the margin,
    // lambda_hat, kappa, gamma (five decimals on their safe side) and the transform.
    // The leading digits are the first four significant ones of the printed value.
    let constants: Vec<(String, &str)> = seed_printed_constants()
        .iter()
        .map(|full| {
            let mut significant = 0;
            let lead: String = full
                .chars()
                .take_while(|c| {
                    if c.is_ascii_digit() && (significant > 0 || *c != '0') {
                        significant += 1;
                    }
                    significant <= 4
                })
                .collect();
            (lead, full.as_str())
        })
        .collect();
    assert_eq!(constants.len(), 8);
    let mut seen = [0usize; 8];
    for (name, text) in &texts {
        for (k, (lead, full)) in constants.iter().enumerate() {
            for (at, _) in text.match_indices(lead.as_str()) {
                let before = text[..at].chars().next_back();
                if before.is_some_and(|c| c.is_ascii_digit() || c == '.') {
                    continue;
                }
                // The number: digits, and a point only where a digit follows it.
                let b = text.as_bytes();
                let mut end = at;
                while end < b.len()
                    && (b[end].is_ascii_digit()
                        || (b[end] == b'.' && b.get(end + 1).is_some_and(u8::is_ascii_digit)))
                {
                    end += 1;
                }
                assert_eq!(
                    &text[at..end],
                    *full,
                    "{name}: {lead}... printed as {}",
                    &text[at..end]
                );
                seen[k] += 1;
            }
        }
    }
    // Each is printed in the page, the LaTeX table and the PDF at least.
    assert!(seen.iter().all(|&n| n >= 3), "{seen:?}");
}

/// The report names the spec it was made from by its SHA-256, as `sha256sum` computes it.
#[test]
fn the_report_names_the_spec_by_its_sha256() {
    let out = std::process::Command::new("sha256sum")
        .arg(repo().join("examples/seed.toml"))
        .output()
        .expect("sha256sum (coreutils) runs");
    let text = String::from_utf8_lossy(&out.stdout);
    let digest = text.split_whitespace().next().expect("a digest");
    assert_eq!(digest.len(), 64);
    let html = std::fs::read_to_string(seed_report().join("index.html")).expect("index.html");
    assert!(html.contains(&format!("content=\"{digest}\"")), "{digest}");
    assert!(html.contains(&format!(">{digest}</code>")), "{digest}");
}

/// The figure PDFs and `certificate.tex` go into a paper as they are: a two-column page with
/// IEEE's measures (7.16 in of text, 3.5 in columns) includes every figure at its natural size
/// (the column ones in a column, the wide ones across the page) and inputs the table, and
/// `pdflatex` compiles it without a warning, an overfull box or a missing font, every font of
/// the result embedded. CI installs TeX Live's LaTeX base from Debian and requires this test;
/// the product itself never needs TeX.
#[test]
fn pdflatex_includes_the_figures_and_the_table_without_warnings() {
    if !require_tool("pdflatex", "-v", "LaTeX test") {
        return;
    }
    let work = tempfile::tempdir().expect("temp dir");
    let report = seed_report();
    std::fs::copy(
        report.join("certificate.tex"),
        work.path().join("certificate.tex"),
    )
    .expect("copy the table");
    let mut body = String::new();
    for id in FIGURES {
        for (file, env) in [
            (id.to_string(), "figure"),
            (format!("{id}-wide"), "figure*"),
        ] {
            std::fs::copy(
                report.join(format!("figures/{file}.pdf")),
                work.path().join(format!("{file}.pdf")),
            )
            .expect("copy a figure");
            body.push_str(&format!(
                "\\begin{{{env}}}[t]\\centering\\includegraphics{{{file}.pdf}}\\caption{{{id}}}\\end{{{env}}}\n"
            ));
        }
        body.push_str("\\clearpage\n");
    }
    let paper = format!(
        "\\documentclass[10pt,twocolumn]{{article}}\n\
         \\usepackage[paperwidth=8.5in,paperheight=11in,textwidth=7.16in,textheight=9.5in,columnsep=0.16in]{{geometry}}\n\
         \\usepackage{{graphicx}}\n\\usepackage{{booktabs}}\n\
         \\begin{{document}}\n\\input{{certificate.tex}}\n{body}\\end{{document}}\n"
    );
    std::fs::write(work.path().join("paper.tex"), paper).expect("write paper.tex");
    // Twice, as a paper is compiled: the table's label settles on the second run.
    for _ in 0..2 {
        let out = std::process::Command::new("pdflatex")
            .current_dir(work.path())
            .args(["-interaction=nonstopmode", "-halt-on-error", "paper.tex"])
            .output()
            .expect("pdflatex runs");
        let log = std::fs::read_to_string(work.path().join("paper.log")).unwrap_or_default();
        assert!(out.status.success(), "pdflatex failed:\n{log}");
    }
    let log = std::fs::read_to_string(work.path().join("paper.log")).expect("paper.log");
    for bad in ["Warning", "Overfull", "Underfull", "Missing character"] {
        let lines: Vec<&str> = log.lines().filter(|l| l.contains(bad)).collect();
        assert!(lines.is_empty(), "{bad} in the log: {lines:?}");
    }
    if require_tool("pdffonts", "-v", "LaTeX test's font check") {
        let fonts = std::process::Command::new("pdffonts")
            .arg(work.path().join("paper.pdf"))
            .output()
            .expect("pdffonts runs");
        let text = String::from_utf8_lossy(&fonts.stdout);
        let rows: Vec<&str> = text.lines().skip(2).collect();
        assert!(!rows.is_empty(), "{text}");
        for row in rows {
            let cols: Vec<&str> = row.split_whitespace().collect();
            // name type [encoding] emb sub uni object ID: "emb" is the fifth column from the end.
            assert_eq!(cols[cols.len() - 5], "yes", "not embedded: {row}");
        }
    }
}

/// "below V&nbsp;m at the horizon": V is the run's final deviation plus its allowance,
/// rounded up at two significant digits (README: allowances "below v" at 2 rounded up), read
/// from the report's simulation.json, and it covers the true final deviation, taken from the
/// same model at a 10^4 times tighter tolerance (util::examples::seed_simulations).
fn horizon_deviation_is_an_upper_bound(html: &str) {
    let before = html
        .split("&nbsp;m at the horizon")
        .next()
        .filter(|b| b.len() < html.len())
        .expect("the deviation at the horizon");
    let printed = before.rsplit("below ").next().expect("below V");
    // "3.8×10<sup>−9</sup>": mantissa and exponent (the minus is U+2212).
    let (mantissa, exponent) = printed.split_once("×10<sup>").expect("V×10^E");
    let exponent = exponent.trim_end_matches("</sup>").replace('−', "-");
    let v: f64 = format!("{mantissa}e{exponent}").parse().expect("a number");
    assert_eq!(mantissa.len(), 3, "two significant digits: {printed}");
    let sim: serde_json::Value = serde_json::from_slice(
        &std::fs::read(seed_report().join("simulation.json")).expect("simulation.json"),
    )
    .expect("JSON");
    let d = sim["final_deviation"].as_f64().unwrap();
    let a = sim["final_deviation_resolution"].as_f64().unwrap();
    assert_eq!(sim["final_deviation_resolved"], false, "printed as a bound");
    // Rounded up at two digits: at least d + a and less than one unit of the second digit
    // above it (a relative 10% at most).
    assert!(v >= d + a && v <= (d + a) * 1.1, "{v:e} vs {d:e} + {a:e}");
    let (_, reference) = crate::util::examples::seed_simulations();
    assert!(
        v >= reference.final_deviation,
        "below {v:e} does not cover the true {:e}",
        reference.final_deviation
    );
}

/// "the largest residual disturbance (at most W&nbsp;m/s)": the seed's only residual is
/// w_0(t) = (0.05, 0.06) sin(t) e^{-0.3 t}, whose 2-norm peaks where tan t = 1/0.3, at
/// |(0.05, 0.06)| sin(t*) e^{-0.3 t*} = 0.0509654... The printed W must be at least that
/// (rigour), and the enclosure is taken on 4096 pieces of [0, 80 s] of width h = 80/4096,
/// where the interval product overshoots each component's sup by at most
/// h sup(|sin'| e + |sin| |e'|) <= 1.3 h of its amplitude: W <= exact + 1.3 h |(0.05, 0.06)|
/// plus the upward rounding to five decimals.
fn residual_bound_is_safe_and_close(html: &str) {
    let printed = html
        .split("the largest residual disturbance (at most ")
        .nth(1)
        .and_then(|r| r.split("&nbsp;m/s)").next())
        .expect("W printed");
    let w: f64 = printed.parse().expect("a number");
    let amplitude = (0.05f64 * 0.05 + 0.06 * 0.06).sqrt();
    let t_star = (1.0f64 / 0.3).atan();
    let exact = amplitude * t_star.sin() * (-0.3 * t_star).exp();
    let h = 80.0 / 4096.0;
    assert!(w >= exact, "W {w} below the exact sup {exact}");
    assert!(
        w <= exact + 1.3 * h * amplitude + 1e-5,
        "W {w} looser than the enclosure's argued overshoot over {exact}"
    );
}

/// The seed's circles by the report's own description (circle k: 4k robots at radius 0.4 k,
/// robot j at angle 90 deg + 90 deg j / k), in plain geometry: (ties, links), where every
/// robot of circles 2..=10 links to its nearest robot of the circle inside, and a tie is two
/// of them equally near (to 1e-9 m, far above the rounding of these distances, ~1e-15 m, and
/// far below the gap to the next distance, which is at least ~1e-3 m here).
fn inner_links_and_ties() -> (usize, usize) {
    let robot = |k: usize, j: usize| {
        let angle = (90.0 + 90.0 * j as f64 / k as f64).to_radians();
        (0.4 * k as f64 * angle.cos(), 0.4 * k as f64 * angle.sin())
    };
    let (mut ties, mut links) = (0, 0);
    for k in 2..=10 {
        for j in 0..4 * k {
            let (x, y) = robot(k, j);
            let mut d: Vec<f64> = (0..4 * (k - 1))
                .map(|i| {
                    let (u, v) = robot(k - 1, i);
                    (x - u).hypot(y - v)
                })
                .collect();
            d.sort_by(f64::total_cmp);
            links += 1;
            if d[1] - d[0] <= 1e-9 {
                ties += 1;
            } else {
                assert!(d[1] - d[0] > 1e-6, "circle {k} robot {j}: a near tie");
            }
        }
    }
    (ties, links)
}
