//! Inputs the fuzz targets in `fuzz/` stopped on, replayed with what they must give. Each
//! entry says what the fuzzer found; the laws are those of the targets.

use scalecert::expr::{parse, Var};
use scalecert::interval::Interval;
use scalecert::spec::{self, Override};

/// spec target: a `--set` whose key is a line of prose (`KEY=VALUE` splits at the first `=`).
/// The diagnostic is about the override, names `--set` rather than the file, and shows a
/// window of the 130-character key rather than all of it. (The target had required the file
/// name in every diagnostic; the finding was the target's, the clipped header is new.)
#[test]
fn an_override_whose_key_is_prose_is_named_and_clipped() {
    let set = "# Three integral layers reject disturbances polynomial up to degree 1 (qader gains \
               place the layer dynemics' poles at -0.6 (a = coefficients of (s + 0.6)^4);";
    let ov: Override = set.parse().expect("KEY=VALUE splits at the first =");
    let source = std::fs::read_to_string("examples/three-layers.toml").unwrap();
    let d = spec::parse(&source, "three-layers.toml", &[ov]).unwrap_err();
    let msg = d.render("three-layers.toml", &source);
    let first = msg.lines().next().unwrap();
    assert!(
        first.starts_with("error: --set # Three integral layers reject"),
        "{first}"
    );
    assert!(first.contains("…: `# Three integral layers"), "{first}");
    assert!(first.ends_with("is not a dotted field path"), "{first}");
    assert!(msg.contains(" --> --set:1:1 ("), "{msg}");
    assert!(msg.contains("help: write KEY as names joined by dots, e.g. protocol.delay"));
    assert!(!msg.contains("three-layers.toml:"), "{msg}");
}

/// expr target: `55555554623486984978^-x^42` on x in [-0.875, 0.75] has the enclosure
/// [0.846.., 1], sharp at 1 (x^42 is exactly 0 at x = 0), while the point x = -0.0625 gets
/// [1 - 2^-53, 1 + 2^-52]: not contained in the box's enclosure, though both hold the exact
/// values. The target's law was too strong (inclusion of the point enclosure); the law kept
/// is that both contain the exact value, so they meet.
#[test]
fn a_power_sharp_at_one_on_a_box_and_its_point_enclosure_both_hold_the_exact_value() {
    let e = parse("55555554623486984978^-x^42", &[Var::X, Var::T]).unwrap();
    let (x, w, t) = (-0.0625, 0.8125, 3.25);
    let wide = e
        .eval_interval(Interval::new(x - w, x + w), Interval::new(t, t + w))
        .unwrap();
    let point = e
        .eval_interval(Interval::point(x), Interval::point(t))
        .unwrap();
    // The exact range on the box: a^(-s) for s = x^42 in [0, 0.875^42], a = 5.5e19.
    let a: f64 = 55555554623486984978.0;
    let low = a.powf(-(0.875f64.powi(42)));
    // `low` is within 1e-14 of the exact infimum; the enclosure may not exceed it.
    assert!(
        wide.lo() <= low * (1.0 + 1e-12) && wide.hi() >= 1.0,
        "{wide:?} vs {low}"
    );
    // At the point the exact value is 1 - 6.2e-50: below 1, above 1 - 2^-53.
    assert!(point.lo() < 1.0 && point.hi() >= 1.0, "{point:?}");
    assert!(wide.lo() <= point.hi() && point.lo() <= wide.hi());
}
