//! The paper figures: deterministic bytes, the embedded font named in the SVG, the PNG at
//! 300 dpi of the requested width, and ink where the data are. Set SCALECERT_FIGURE_DIR to
//! keep the PNGs for looking at them.

use crate::util::load;
use crate::util::proptest_config;
use proptest::prelude::*;
use scalecert::certify::{certify, evaluate, lambda_lower, CertifyOptions, Mode};
use scalecert::interval::Interval;
use scalecert::network::Network;
use scalecert::report::figures::{
    deviations_coloured, layout_figure, per_distance_figure, shown_runs, string_figure, Colouring,
    MAX_LINES,
};
use scalecert::report::{
    bound_figure, delay_figure, delay_tradeoff, deviations_figure, formation_figure, landscape,
    landscape_figure, per_circle_figure, Figure, FigureError, LandscapeKind, Width,
};
use scalecert::sim::{conclude, simulate, sweep, SimOptions, SweepRun};
use scalecert::spec;

fn seed(sets: &[&str]) -> spec::Spec {
    load("examples/seed.toml", sets)
}

fn check(fig: &Figure, width_px: u32, name: &str) {
    check_ink(fig, width_px, name, 0.5);
}

/// The number in `attr="..."` of an SVG tag.
fn attr(tag: &str, name: &str) -> Option<String> {
    let key = format!(" {name}=\"");
    let at = tag.find(&key)? + key.len();
    Some(tag[at..].split('"').next()?.to_string())
}

/// The SVG as print would have it: a physical size in inches (3.5 in or the page's 7.153 in,
/// a wide one at most 0.75 as tall as wide), coordinates on a grid of at most 1/20 pt (no
/// staircase curves), every text at least 8 pt, every line at least 0.5 pt, and no
/// code-style exponent (`1e-2`, `6.0e-2`) in any text.
fn check_print(svg: &str, name: &str) {
    let root = &svg[..svg.find('>').expect("an <svg> tag")];
    let width = attr(root, "width").expect("width");
    let height = attr(root, "height").expect("height");
    let inches = |v: &str| -> f64 {
        v.strip_suffix("in")
            .unwrap_or_else(|| panic!("{name}: size {v} has no unit"))
            .parse()
            .expect("a number")
    };
    let (w_in, h_in) = (inches(&width), inches(&height));
    assert!(
        (w_in - 3.5).abs() < 1e-9 || (w_in - 515.0 / 72.0).abs() < 1e-4,
        "{name}: width {width}"
    );
    if w_in > 4.0 {
        assert!(h_in <= 0.75 * w_in, "{name}: {width} x {height}");
    }
    let view: Vec<f64> = attr(root, "viewBox")
        .expect("viewBox")
        .split(' ')
        .map(|v| v.parse().expect("a number"))
        .collect();
    let pt_per_unit = 72.0 * w_in / view[2];
    assert!(
        pt_per_unit <= 0.05 * (1.0 + 1e-6),
        "{name}: a unit is {pt_per_unit} pt"
    );
    let mut texts = 0;
    for (k, tag) in svg.split('<').enumerate().skip(1) {
        let opaque = attr(tag, "opacity").is_none_or(|o| o != "0");
        if let Some(size) = attr(tag, "font-size") {
            let pt = size.parse::<f64>().expect("font-size") * pt_per_unit;
            assert!(pt >= 8.0 - 1e-9, "{name}: text {k} at {pt} pt: <{tag}");
            texts += 1;
            let body = tag.split_once('>').map_or("", |(_, b)| b).trim();
            let code_exp = body.char_indices().any(|(i, c)| {
                (c == 'e' || c == 'E')
                    && i > 0
                    && body[..i].ends_with(|d: char| d.is_ascii_digit())
                    && body[i + 1..]
                        .starts_with(|d: char| d.is_ascii_digit() || d == '-' || d == '+')
            });
            assert!(!code_exp, "{name}: code-style exponent in {body:?}");
        }
        if let Some(sw) = attr(tag, "stroke-width") {
            let stroked = attr(tag, "stroke").is_none_or(|s| s != "none");
            let pt = sw.parse::<f64>().expect("stroke-width") * pt_per_unit;
            if stroked && opaque && pt > 0.0 {
                assert!(pt >= 0.5 - 1e-9, "{name}: line {k} at {pt} pt: <{tag}");
            }
        }
    }
    assert!(texts > 0, "{name}: no text");
    check_text_boxes(svg, name);
}

/// The embedded font, read here from the repository (not through the library).
static DEJAVU: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// One text of an SVG: its string and its ink box in SVG units (x0, y0, x1, y1; y down).
#[derive(Debug)]
struct TextBox {
    text: String,
    rotated: bool,
    ink: [f64; 4],
}

/// The ink box of every `<text>` of an SVG as a renderer lays it out: the embedded font it
/// names (DejaVu Sans or Libertinus Serif) at the element's font-size (the em), advances and kerning from the font's tables, the anchor
/// (`text-anchor`), the baseline shift (`dy` in em or ex, the ex from the font's `x`) and a
/// `rotate(a, x, y)` about the anchor. Ink, not advance: the union of the glyph outlines.
fn text_boxes(svg: &str) -> Vec<TextBox> {
    use ab_glyph::{Font, FontRef, ScaleFont};
    let dejavu = FontRef::try_from_slice(DEJAVU).expect("DejaVu Sans parses");
    let serif = FontRef::try_from_slice(scalecert::report::figures::libertinus())
        .expect("Libertinus Serif parses");
    let doc = roxmltree::Document::parse(svg).expect("well-formed SVG");
    let num = |n: roxmltree::Node, k: &str| -> f64 {
        n.attribute(k).map_or(0.0, |v| v.parse().expect("a number"))
    };
    let mut out = Vec::new();
    for n in doc.descendants().filter(|n| n.has_tag_name("text")) {
        let text: String = n.text().unwrap_or("").trim().to_string();
        if text.is_empty() {
            continue;
        }
        let font = match n.attribute("font-family") {
            Some("DejaVu Sans") => &dejavu,
            Some("Libertinus Serif") => &serif,
            other => panic!("{text:?}: font-family {other:?} is not an embedded font"),
        };
        let upem = f64::from(font.units_per_em().expect("units per em"));
        let x_height = font.outline(font.glyph_id('x')).expect("an x").bounds.max.y as f64 / upem;
        let size = num(n, "font-size");
        let (x, y) = (num(n, "x"), num(n, "y"));
        let scaled = font.as_scaled(size as f32 * font.height_unscaled() / upem as f32);
        let (mut pen, mut prev) = (0.0_f32, None);
        let mut ink = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        for c in text.chars() {
            let id = font.glyph_id(c);
            assert_ne!(id.0, 0, "{text:?}: {c:?} is not in the font");
            if let Some(p) = prev {
                pen += scaled.kern(p, id);
            }
            let glyph = id.with_scale_and_position(scaled.scale(), ab_glyph::point(pen, 0.0));
            if let Some(o) = font.outline_glyph(glyph) {
                let b = o.px_bounds();
                ink[0] = ink[0].min(f64::from(b.min.x));
                ink[1] = ink[1].min(f64::from(b.min.y));
                ink[2] = ink[2].max(f64::from(b.max.x));
                ink[3] = ink[3].max(f64::from(b.max.y));
            }
            pen += scaled.h_advance(id);
            prev = Some(id);
        }
        if !ink[0].is_finite() {
            continue;
        }
        let shift = match n.attribute("text-anchor") {
            Some("middle") => -f64::from(pen) / 2.0,
            Some("end") => -f64::from(pen),
            _ => 0.0,
        };
        let dy = match n.attribute("dy") {
            Some(v) if v.ends_with("em") => v[..v.len() - 2].parse::<f64>().unwrap() * size,
            Some(v) if v.ends_with("ex") => {
                v[..v.len() - 2].parse::<f64>().unwrap() * x_height * size
            }
            Some(v) => v.parse().unwrap(),
            None => 0.0,
        };
        // Relative to the anchor (x, y).
        let rel = [ink[0] + shift, ink[1] + dy, ink[2] + shift, ink[3] + dy];
        let rotated = n
            .attribute("transform")
            .is_some_and(|t| t.starts_with("rotate"));
        let ink = match n.attribute("transform") {
            None => [x + rel[0], y + rel[1], x + rel[2], y + rel[3]],
            Some(t) => {
                let args: Vec<f64> = t
                    .trim_start_matches("rotate(")
                    .trim_end_matches(')')
                    .split(',')
                    .map(|v| v.trim().parse().expect("rotate(a, x, y)"))
                    .collect();
                assert_eq!(args[1..], [x, y], "{t}: rotation about the anchor");
                // (dx, dy) -> (dx cos a - dy sin a, dx sin a + dy cos a).
                let a = args[0].to_radians();
                let (c, s) = (a.cos(), a.sin());
                let corners = [
                    (rel[0], rel[1]),
                    (rel[2], rel[1]),
                    (rel[0], rel[3]),
                    (rel[2], rel[3]),
                ];
                let px: Vec<f64> = corners.iter().map(|(u, v)| x + u * c - v * s).collect();
                let py: Vec<f64> = corners.iter().map(|(u, v)| y + u * s + v * c).collect();
                let lo = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                [lo(&px), lo(&py), hi(&px), hi(&py)]
            }
        };
        out.push(TextBox { text, rotated, ink });
    }
    out
}

/// The gap between two ink boxes (negative when they overlap): the larger of the
/// horizontal and vertical gaps.
fn gap(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    let gx = (b[0] - a[2]).max(a[0] - b[2]);
    let gy = (b[1] - a[3]).max(a[1] - b[3]);
    gx.max(gy)
}

/// No two texts of a figure overlap, and the axis titles (the rotated y titles and each
/// x title, the lowest text of its panel's tick row) keep at least 1 pt from every other text,
/// as print needs them.
fn check_text_boxes(svg: &str, name: &str) {
    let boxes = text_boxes(svg);
    let root = roxmltree::Document::parse(svg).expect("SVG");
    let width: f64 = root
        .root_element()
        .attribute("width")
        .unwrap()
        .trim_end_matches("in")
        .parse()
        .unwrap();
    let view_w: f64 = root
        .root_element()
        .attribute("viewBox")
        .unwrap()
        .split(' ')
        .nth(2)
        .unwrap()
        .parse()
        .unwrap();
    let unit_pt = 72.0 * width / view_w;
    let bottom = boxes
        .iter()
        .filter(|b| !b.rotated)
        .map(|b| b.ink[3])
        .fold(f64::NEG_INFINITY, f64::max);
    let title = |b: &TextBox| b.rotated || b.ink[3] == bottom;
    let view_h: f64 = root
        .root_element()
        .attribute("viewBox")
        .unwrap()
        .split(' ')
        .nth(3)
        .unwrap()
        .parse()
        .unwrap();
    for b in &boxes {
        let [x0, y0, x1, y1] = b.ink;
        assert!(
            x0 >= 0.0 && y0 >= 0.0 && x1 <= view_w && y1 <= view_h,
            "{name}: {:?} runs off the figure ({view_w} x {view_h}): {:?}",
            b.text,
            b.ink
        );
    }
    for (i, a) in boxes.iter().enumerate() {
        for b in &boxes[i + 1..] {
            let g = gap(&a.ink, &b.ink) * unit_pt;
            let need = if title(a) || title(b) { 1.0 } else { 0.0 };
            assert!(
                g > need - 1e-9,
                "{name}: {:?} and {:?} are {g:.2} pt apart (at least {need} pt needed): {:?} {:?}",
                a.text,
                b.text,
                a.ink,
                b.ink
            );
        }
    }
}

/// As [`check`], with at most `max_ink` of the pixels inked (a heat map fills most).
fn check_ink(fig: &Figure, width_px: u32, name: &str, max_ink: f64) {
    assert!(
        fig.svg.contains("DejaVu Sans"),
        "the SVG names the embedded font family"
    );
    check_print(&fig.svg, name);
    let img = image::load_from_memory(&fig.png)
        .expect("valid PNG")
        .to_rgb8();
    assert_eq!(img.width(), width_px);
    let inked = img.pixels().filter(|p| p.0 != [255, 255, 255]).count();
    let total = (img.width() * img.height()) as usize;
    assert!(
        inked > total / 200 && (inked as f64) < max_ink * total as f64,
        "{name}: {inked} of {total} pixels inked"
    );
    if let Ok(dir) = std::env::var("SCALECERT_FIGURE_DIR") {
        std::fs::write(format!("{dir}/{name}.png"), &fig.png).unwrap();
        std::fs::write(format!("{dir}/{name}.svg"), &fig.svg).unwrap();
    }
}

#[test]
fn per_circle_and_deviation_figures_render_deterministically() {
    let spec = seed(&["topology.circles=3", "simulation.horizon=40"]);
    let net = Network::build(&spec.topology).unwrap();
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).unwrap();
    let mut opts = SimOptions::from_spec(&spec);
    let ks: Vec<usize> = (1..=6).collect();
    let sw = sweep(&spec, &cert, &ks, &opts, &|| {}).unwrap();
    let f3 = per_circle_figure(&sw, Width::Column).unwrap();
    check(&f3, 1050, "fig3-per-circle");
    assert_eq!(
        f3.png,
        per_circle_figure(&sw, Width::Column).unwrap().png,
        "deterministic"
    );
    let f3d = per_circle_figure(&sw, Width::Double).unwrap();
    check(&f3d, 2145, "fig3-per-circle-double");

    opts.record_every = Some(0.05);
    let sim = simulate(&spec, &net, &cert, &opts, None).unwrap();
    let circles = net.circle_indices().unwrap();
    let f4 = deviations_figure(&sim, circles, &[0], Width::Column).unwrap();
    check(&f4, 1050, "fig4-deviations");
    assert_eq!(
        f4.svg,
        deviations_figure(&sim, circles, &[0], Width::Column)
            .unwrap()
            .svg
    );
}

/// Both widths: 3.5 in and 7.16 in at 300 dpi (252 pt and 515 pt, truncated to whole points,
/// times 300/72, truncated: 1050 and 2145 px), deterministic bytes.
fn check_both(make: &dyn Fn(Width) -> Figure, name: &str, max_ink: f64) {
    let col = make(Width::Column);
    check_ink(&col, 1050, name, max_ink);
    let again = make(Width::Column);
    assert_eq!(col.png, again.png, "{name}: PNG deterministic");
    assert_eq!(col.svg, again.svg, "{name}: SVG deterministic");
    check_ink(
        &make(Width::Double),
        2145,
        &format!("{name}-double"),
        max_ink,
    );
}

#[test]
fn formation_figure_draws_the_seed_formation_and_other_families() {
    let spec = seed(&["topology.circles=3"]);
    let net = Network::build(&spec.topology).unwrap();
    let v = &spec.simulation.leader_velocity;
    check_both(
        &|w| formation_figure(&net, v, spec.simulation.horizon, &[0], w).unwrap(),
        "fig2-formation",
        0.5,
    );
    let seed = std::fs::read_to_string("examples/seed.toml").unwrap();
    for (kind, name) in [
        ("kind = \"ring\"\nagents = 12", "formation-ring"),
        ("kind = \"grid\"\nrows = 3\ncols = 4", "formation-grid"),
        ("kind = \"path\"\nagents = 6", "formation-path"),
    ] {
        let src = seed
            .replacen("kind = \"circles\"", kind, 1)
            .replacen("circles = 10 ", "", 1);
        let sp = spec::parse(&src, "family.toml", &[]).unwrap();
        let net = Network::build(&sp.topology).unwrap();
        let f = formation_figure(&net, &[0.04, 0.0], 40.0, &[], Width::Column).unwrap();
        check(&f, 1050, name);
    }
}

#[test]
fn formation_figure_refuses_other_dimensions_with_a_message() {
    let spec = seed(&["topology.circles=2"]);
    let net = Network::build(&spec.topology).unwrap();
    match formation_figure(&net, &[0.04, 0.0, 0.0], 80.0, &[], Width::Column) {
        Err(FigureError::Data(m)) => assert_eq!(
            m,
            "the formation figure is drawn for planar formations only (dimension 2), this one has dimension 3"
        ),
        other => panic!("expected a data error, got {other:?}"),
    }
}

#[test]
fn bound_figure_and_the_recorded_p_norm_deviation() {
    let spec = seed(&["topology.circles=3", "simulation.horizon=40"]);
    let net = Network::build(&spec.topology).unwrap();
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).unwrap();
    let mut opts = SimOptions::from_spec(&spec);
    opts.record_every = Some(0.1);
    let sim = simulate(&spec, &net, &cert, &opts, None).unwrap();
    let tr = sim.trajectory.as_ref().unwrap();
    assert_eq!(tr.max_norm.len(), tr.times.len());
    // p = 2: max_norm is the row maximum of the |x_i - x_i*|_2 columns, computed the same
    // way on the same state, so equal to rounding.
    let terms = &sim.eq5.as_ref().unwrap().terms;
    for (r, &t) in tr.times.iter().enumerate() {
        let row = &tr.deviations[r * sim.agents..(r + 1) * sim.agents];
        let m = row.iter().fold(0.0_f64, |a, &b| a.max(b));
        assert!(
            (tr.max_norm[r] - m).abs() <= 1e-15 * m.max(1e-300),
            "t = {t}"
        );
        assert!(tr.max_norm[r] <= terms.at(t), "(5) at t = {t}");
    }
    check_both(&|w| bound_figure(&sim, w).unwrap(), "bound5", 0.5);

    opts.record_every = None;
    opts.horizon = 1.0;
    let short = simulate(&spec, &net, &cert, &opts, None).unwrap();
    match bound_figure(&short, Width::Column) {
        Err(FigureError::Data(m)) => assert_eq!(m, "the simulation recorded no trajectory"),
        other => panic!("expected a data error, got {other:?}"),
    }
}

#[test]
fn bound_figure_max_norm_is_the_inf_norm_for_p_inf() {
    // Independent of the 2-norm columns: |v|_inf <= |v|_2 <= sqrt(2) |v|_inf for n = 2.
    let spec = seed(&[
        "topology.circles=2",
        "simulation.horizon=10",
        "certificate.norm=\"inf\"",
    ]);
    let net = Network::build(&spec.topology).unwrap();
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).unwrap();
    let mut opts = SimOptions::from_spec(&spec);
    opts.record_every = Some(0.5);
    let sim = simulate(&spec, &net, &cert, &opts, None).unwrap();
    let tr = sim.trajectory.as_ref().unwrap();
    for r in 0..tr.times.len() {
        let row = &tr.deviations[r * sim.agents..(r + 1) * sim.agents];
        let m2 = row.iter().fold(0.0_f64, |a, &b| a.max(b));
        let mi = tr.max_norm[r];
        assert!(mi <= m2 * (1.0 + 1e-14) && m2 <= mi * 2f64.sqrt() * (1.0 + 1e-14));
    }
}

#[test]
fn landscape_of_the_seed_shows_the_certified_island_around_the_optimum() {
    let spec = seed(&[]);
    let net = Network::build(&spec.topology).unwrap();
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).unwrap();
    assert!(cert.certified());
    let l = landscape(&spec, &net, &cert)
        .unwrap()
        .expect("q = 2 has a map");
    let (p, _) = scalecert::certify::problem(&spec, &net, cert.norm).unwrap();
    let approx = |a: &[f64]| {
        let iv: Vec<Interval> = a.iter().map(|&x| Interval::point(x)).collect();
        evaluate(&p, &iv, Mode::Approx).unwrap().margin()
    };
    let LandscapeKind::Map {
        alpha1,
        alpha2,
        margin,
    } = &l.kind
    else {
        panic!("q = 2 gives a map");
    };
    assert_eq!((alpha1.len(), alpha2.len()), (161, 161));
    // The window holds the optimum.
    for k in 0..2 {
        assert!(l.axes[k].0 < cert.transform[k] && cert.transform[k] < l.axes[k].1);
    }
    // Grid values are the Approx margin at their nodes (same evaluation, so equal; kappa,
    // skipped on the grid, does not enter the margin).
    for &(r, c) in &[(0, 0), (80, 80), (17, 133), (160, 160)] {
        let m = approx(&[alpha1[c], alpha2[r]]);
        assert!(
            (margin[r * 161 + c] - m).abs() <= 1e-14 * (1.0 + m.abs()),
            "node {r}, {c}"
        );
    }
    // The node nearest the optimum is certified, and so is the optimum itself.
    let near = |a: &[f64], x: f64| {
        (0..a.len())
            .min_by(|&i, &j| (a[i] - x).abs().total_cmp(&(a[j] - x).abs()))
            .unwrap()
    };
    let (c, r) = (
        near(alpha1, cert.transform[0]),
        near(alpha2, cert.transform[1]),
    );
    assert!(margin[r * 161 + c] > 0.0);
    assert!((l.optimum_margin - approx(&cert.transform)).abs() <= 1e-14);
    // The rigorous margin is a lower bound of the true one; the float estimate differs from
    // the true margin by rounding only (eigenvalues of 6 x 6 matrices, ~1e-15 relative), the
    // rigorous one by its verified-eigenvalue slack (under 1e-12 relative here, as
    // certify_reference.rs checks against the independent reference): agree to 1e-11, ten
    // times that (it was 1e-9).
    assert!(cert.margin <= l.optimum_margin + 1e-12);
    assert!(
        l.optimum_margin - cert.margin < 1e-11,
        "{} vs {}",
        l.optimum_margin,
        cert.margin
    );
    // The window is padded beyond the island: its border is not certified.
    assert!(margin[0] <= 0.0 && margin[161 * 161 - 1] <= 0.0);
    check_both(&|w| landscape_figure(&l, w).unwrap(), "landscape", 1.0);
}

#[test]
fn landscape_slices_for_one_layer_and_none_for_plain_delays() {
    let one = seed(&[
        "protocol.layers=1",
        "protocol.leader_gains=[1.4342, 1.536]",
        "protocol.delayed_gains=[0.321, 0.436]",
        "disturbance=[]",
    ]);
    let net = Network::build(&one.topology).unwrap();
    let cert = certify(&one, &net, &CertifyOptions::from_spec(&one)).unwrap();
    let l = landscape(&one, &net, &cert)
        .unwrap()
        .expect("q = 1 has slices");
    let LandscapeKind::Slices(sl) = &l.kind else {
        panic!("q = 1 gives slices");
    };
    assert_eq!(sl.len(), 1);
    assert!(sl[0].alpha.windows(2).all(|w| w[0] < w[1]));
    check_both(&|w| landscape_figure(&l, w).unwrap(), "landscape-q1", 0.5);

    let zero = seed(&[
        "protocol.layers=0",
        "protocol.leader_gains=[1.4342]",
        "protocol.delayed_gains=[0.321]",
        "disturbance=[]",
    ]);
    let net = Network::build(&zero.topology).unwrap();
    let cert = certify(&zero, &net, &CertifyOptions::from_spec(&zero)).unwrap();
    assert!(landscape(&zero, &net, &cert).unwrap().is_none());
}

#[test]
fn delay_tradeoff_of_the_seed() {
    let spec = seed(&[]);
    let net = Network::build(&spec.topology).unwrap();
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).unwrap();
    let d = delay_tradeoff(&cert).unwrap();
    let (sb, su) = (cert.sigma_bar, cert.sigma_under);
    assert!((d.lambda_spec - cert.lambda_hat.unwrap()).abs() <= 1e-15);
    assert!((d.lambda_zero - (sb - su)).abs() <= 1e-15 * sb);
    assert!(d.largest_certified_delay.is_none());
    assert!((d.taus[0] - 1e-3).abs() < 1e-15);
    // The grid's last delay is 100 tau_max up to the rounding of its construction (a few
    // ulps of 33 s, ~1e-14).
    assert!((d.taus.last().unwrap() - 100.0 * cert.tau_max).abs() < 1e-12);
    assert!(d.lambda_hat.windows(2).all(|w| w[1] <= w[0]), "decreasing");
    // Each value is a lower bound of the root of g(l) = l - sb + su e^{l tau}: g < 0 there,
    // and g > 0 a relative 1e-11 above: lambda_lower steps down from the float root by eps,
    // 2 eps, 4 eps, ... of it until the interval g is negative, and that interval is a few
    // ulps of g's terms wide with g' >= 1, so it stops within ~1e-14 relative of the root
    // (1e-11 leaves a factor of a thousand; it was 1e-9).
    let g = |l: f64, tau: f64| l - sb + su * (l * tau).exp();
    for (&tau, &l) in d.taus.iter().zip(&d.lambda_hat) {
        assert!(g(l, tau) <= 0.0, "tau = {tau}");
        assert!(g(l * (1.0 + 1e-11) + 1e-300, tau) > 0.0, "tau = {tau}");
    }
    // tau_half from the closed form: lambda_hat there is half of lambda_hat(0).
    let th = d.tau_half.unwrap();
    let half = lambda_lower(sb, su, th).unwrap();
    // tau_half is a closed form evaluated in floating point: lambda_hat there is half of
    // sb - su to the bracketing's 1e-11 (above) and that rounding.
    assert!((half - 0.5 * (sb - su)).abs() < 1e-11 * sb, "{half}");
    assert!(d
        .caption()
        .starts_with("The certificate holds for every delay"));
    check_both(&|w| delay_figure(&d, w).unwrap(), "delay-tradeoff", 0.5);
}

#[test]
fn delay_tradeoff_needs_a_certificate() {
    let spec = seed(&["protocol.delayed_gains=[3.0, 3.0, 3.0]"]);
    let net = Network::build(&spec.topology).unwrap();
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).unwrap();
    assert!(!cert.certified());
    let e = delay_tradeoff(&cert).unwrap_err();
    assert_eq!(
        FigureError::from(e).to_string(),
        "the formation is not certified (sigma_bar <= sigma_under), so there is no convergence rate lambda_hat to trade against the delay"
    );
}

proptest! {
    #![proptest_config(proptest_config(64))]
    /// Remark 5: lambda_hat decreases as the delay grows, for any sigma_bar > sigma_under.
    #[test]
    fn lambda_hat_decreases_with_the_delay(
        su in 0.0f64..2.0, gap in 1e-3f64..2.0, t1 in 0.0f64..5.0, dt in 0.0f64..5.0,
    ) {
        let sb = su + gap;
        let a = lambda_lower(sb, su, t1).unwrap();
        let b = lambda_lower(sb, su, t1 + dt).unwrap();
        // Both are lower bounds within a few ulps of the roots; allow that slack.
        prop_assert!(b <= a * (1.0 + 1e-12) + 1e-300);
    }
}

/// The text-box check sees what a reader sees: an axis title drawn over a tick label
/// overlaps, the same title 2 pt lower does not, and a title rotated about its anchor
/// takes the height of its string.
#[test]
fn text_boxes_find_a_title_on_a_tick_label() {
    let svg = |title_y: f64, rotate: bool| {
        format!(
            r#"<svg width="3.5in" height="2in" viewBox="0 0 5040 2880" xmlns="http://www.w3.org/2000/svg">
<text x="1000" y="1000" dy="0.76em" text-anchor="middle" font-family="DejaVu Sans" font-size="160">40</text>
<text x="1000" y="{title_y}" dy="0.76em" text-anchor="middle" font-family="DejaVu Sans" font-size="160"{}>t (s)</text>
</svg>"#,
            if rotate {
                r#" transform="rotate(270, 1000, 2000)""#
            } else {
                ""
            }
        )
    };
    let b = text_boxes(&svg(1100.0, false));
    assert_eq!(b.len(), 2);
    assert!(gap(&b[0].ink, &b[1].ink) < 0.0, "{b:?}");
    // The digits' ink is 0.73 em tall (DejaVu Sans): 116.6 units; a title 200 units lower
    // clears them by about 200 - 116.6 - 0 (the title's top is its cap height below y).
    let b = text_boxes(&svg(1200.0, false));
    let g = gap(&b[0].ink, &b[1].ink);
    assert!(g > 60.0 && g < 100.0, "{g}: {b:?}");
    // Rotated by 270 degrees about (1000, 2000): the string runs upwards from the anchor.
    let b = text_boxes(&svg(2000.0, true));
    let [x0, y0, x1, y1] = b[1].ink;
    assert!(x1 - x0 < 200.0 && y1 - y0 > 300.0, "{:?}", b[1]);
}

/// The figures of the committed seed report (which `report.rs` regenerates byte for byte),
/// at both widths, as print needs them.
#[test]
fn the_seed_report_figures_are_fit_for_print() {
    let dir = std::path::Path::new("reports/seed/figures");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).expect("reports/seed/figures") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "svg") {
            let svg = std::fs::read_to_string(&path).expect("SVG");
            check_print(&svg, &path.display().to_string());
            n += 1;
        }
    }
    assert_eq!(n, 14, "seven figures at two widths");
}

/// `[report] font = "serif"`: the figures name Libertinus Serif (no other family), carry
/// every glyph they print in it, and are as fit for print as the sans ones; the PNG is drawn
/// in it too (its pixels differ from the sans PNG's).
#[test]
fn serif_figures_are_set_in_libertinus() {
    use scalecert::report::figures::{with_font, FigureFont};
    let spec = seed(&["topology.circles=3"]);
    let net = Network::build(&spec.topology).unwrap();
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).unwrap();
    let d = delay_tradeoff(&cert).unwrap();
    let v = &spec.simulation.leader_velocity;
    for w in [Width::Column, Width::Double] {
        let sans = delay_figure(&d, w).unwrap();
        let serif = with_font(FigureFont::Serif, || delay_figure(&d, w).unwrap());
        assert!(serif.svg.contains("font-family=\"Libertinus Serif\""));
        assert!(!serif.svg.contains("DejaVu"), "one family");
        check_print(&serif.svg, "delay-serif");
        assert_ne!(serif.png, sans.png);
        let f = with_font(FigureFont::Serif, || {
            formation_figure(&net, v, spec.simulation.horizon, &[0], w).unwrap()
        });
        check_print(&f.svg, "formation-serif");
    }
    // The choice does not outlive the call.
    assert!(delay_figure(&d, Width::Column)
        .unwrap()
        .svg
        .contains("DejaVu Sans"));
}

/// A spec of the seed's protocol on another family: `kind` replaces the circles.
fn family(kind: &str, sets: &[&str]) -> spec::Spec {
    let seed = std::fs::read_to_string("examples/seed.toml").unwrap();
    let src = seed
        .replacen("kind = \"circles\"", kind, 1)
        .replacen("circles = 10 ", "", 1);
    let ov: Vec<spec::Override> = sets.iter().map(|s| s.parse().unwrap()).collect();
    spec::parse(&src, "family.toml", &ov).unwrap()
}

/// The deviation along the graph: a sweep's lines (at most MAX_LINES, the smallest and the
/// largest of the runs reaching beyond distance 0 among them), a single simulation on its
/// own, both fit for print at both widths; nothing to plot is a data error.
#[test]
fn per_distance_figure_draws_a_sweep_and_a_single_simulation() {
    let spec = family("kind = \"path\"\nagents = 9", &["simulation.horizon=40"]);
    let net = Network::build(&spec.topology).unwrap();
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).unwrap();
    let opts = SimOptions::from_spec(&spec);
    let sizes: Vec<usize> = (1..=9).collect();
    let sw = sweep(&spec, &cert, &sizes, &opts, &|| {}).unwrap();
    let shown: Vec<usize> = shown_runs(&sw).iter().map(|&r| sw.runs[r].size).collect();
    assert_eq!(shown.len(), MAX_LINES);
    assert_eq!((shown[0], shown[MAX_LINES - 1]), (2, 9), "{shown:?}");
    check_both(
        &|w| per_distance_figure(&sw, "agents", w).unwrap(),
        "per-distance-path",
        0.5,
    );
    let svg = per_distance_figure(&sw, "agents", Width::Column)
        .unwrap()
        .svg;
    let texts: Vec<String> = text_boxes(&svg).into_iter().map(|b| b.text).collect();
    assert!(
        texts.iter().any(|t| t == "agents"),
        "the key's title: {texts:?}"
    );
    let sim = simulate(&spec, &net, &cert, &opts, None).unwrap();
    let single = conclude(None, vec![SweepRun::new(&spec, &net, &sim)]);
    assert!(shown_runs(&single).is_empty(), "no lines for one run");
    check_both(
        &|w| per_distance_figure(&single, "agents", w).unwrap(),
        "per-distance-single",
        0.5,
    );
    // A string that amplifies spans less than two decades: one decade label would be no
    // scale, so 1, 2 and 5 times the powers of ten are labelled.
    let mut run = SweepRun::new(&spec, &net, &sim);
    run.max_deviation_per_distance = vec![0.067, 0.18, 0.25, 0.31, 0.32, 0.26, 0.07];
    run.resolution = Some(1e-6);
    let amplifying = conclude(None, vec![run]);
    check_both(
        &|w| per_distance_figure(&amplifying, "vehicles", w).unwrap(),
        "per-distance-narrow",
        0.5,
    );
    let svg = per_distance_figure(&amplifying, "vehicles", Width::Column)
        .unwrap()
        .svg;
    let texts: Vec<String> = text_boxes(&svg).into_iter().map(|b| b.text).collect();
    for label in ["0.05", "0.1", "0.2", "0.5"] {
        assert!(texts.iter().any(|t| t == label), "{label}: {texts:?}");
    }
    let mut quiet = spec.clone();
    quiet.disturbances.clear();
    let calm = simulate(&quiet, &net, &cert, &opts, None).unwrap();
    let none = conclude(None, vec![SweepRun::new(&quiet, &net, &calm)]);
    match per_distance_figure(&none, "agents", Width::Column) {
        Err(FigureError::Data(m)) => assert_eq!(
            m,
            "no distance from the disturbance has a positive maximum deviation to plot"
        ),
        other => panic!("expected a data error, got {:?}", other.map(|f| f.size)),
    }
}

/// A platoon's string diagram: every vehicle at the double width, a long path shortened
/// with its disturbed vehicle kept, fit for print; a graph that is no path is refused.
#[test]
fn string_figure_draws_a_platoon_and_shortens_a_long_path() {
    for (agents, disturbed, name) in [(20, 0, "string-20"), (300, 150, "string-300")] {
        let spec = family(&format!("kind = \"path\"\nagents = {agents}"), &[]);
        let net = Network::build(&spec.topology).unwrap();
        check_both(
            &|w| string_figure(&net, &[disturbed], "vehicle", w).unwrap(),
            name,
            0.5,
        );
        let wide = string_figure(&net, &[disturbed], "vehicle", Width::Double).unwrap();
        let texts: Vec<String> = text_boxes(&wide.svg).into_iter().map(|b| b.text).collect();
        let labelled = |i: usize| texts.iter().any(|t| *t == i.to_string());
        assert!(labelled(agents - 1), "{name}: the last vehicle labelled");
        assert!(labelled(disturbed), "{name}: the disturbed one labelled");
        assert_eq!(texts.iter().any(|t| t == "…"), agents > 30, "{name}");
    }
    let ring = family("kind = \"ring\"\nagents = 5", &[]);
    let net = Network::build(&ring.topology).unwrap();
    match string_figure(&net, &[0], "agent", Width::Column) {
        Err(FigureError::Data(m)) => assert_eq!(
            m,
            "a string diagram links neighbours in index order only; agent 0 hears agent 4"
        ),
        other => panic!("expected a data error, got {:?}", other.map(|f| f.size)),
    }
}

/// Without a planar reference (n != 2) the layout is the graph alone: no axes, no leader.
#[test]
fn layout_figure_without_a_planar_reference_draws_the_graph_alone() {
    let spec = family("kind = \"ring\"\nagents = 12", &[]);
    let net = Network::build(&spec.topology).unwrap();
    check_both(
        &|w| layout_figure(&net, Some((&[0.5][..], 60.0)), &[0], w).unwrap(),
        "layout-ring-n1",
        0.5,
    );
    let texts =
        |f: &Figure| -> Vec<String> { text_boxes(&f.svg).into_iter().map(|b| b.text).collect() };
    let alone = texts(&layout_figure(&net, None, &[0], Width::Column).unwrap());
    assert_eq!(alone, ["disturbed"], "the key alone");
    let planar =
        texts(&layout_figure(&net, Some((&[0.04, 0.0][..], 80.0)), &[0], Width::Column).unwrap());
    assert!(planar.iter().any(|t| t == "x (m)") && planar.iter().any(|t| t == "leader"));
}

/// Outside the circles, the deviations are coloured by distance from the disturbance, keyed
/// up to the farthest distance the log panel shows.
#[test]
fn deviations_of_a_ring_are_coloured_by_distance() {
    let spec = family("kind = \"ring\"\nagents = 16", &["simulation.horizon=40"]);
    let net = Network::build(&spec.topology).unwrap();
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).unwrap();
    let mut opts = SimOptions::from_spec(&spec);
    opts.record_every = Some(0.1);
    let sim = simulate(&spec, &net, &cert, &opts, None).unwrap();
    let d = scalecert::network::distances_from(net.graph(), &[0]);
    check_both(
        &|w| deviations_coloured(&sim, Colouring::Distance(&d), &[0], w).unwrap(),
        "deviations-ring",
        0.5,
    );
    let svg = deviations_coloured(&sim, Colouring::Distance(&d), &[0], Width::Column)
        .unwrap()
        .svg;
    let texts: Vec<String> = text_boxes(&svg).into_iter().map(|b| b.text).collect();
    assert!(texts.iter().any(|t| t == "distance"), "{texts:?}");
    assert!(!texts.iter().any(|t| t == "circle"), "{texts:?}");
}
