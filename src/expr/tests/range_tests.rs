//! Tight ranges against closed forms, the tails of R, budgets, and definedness.

use super::{config, p};
use crate::expr::{RangeError, Tolerance, Var};
use crate::interval::Interval;
use proptest::prelude::*;

const R: Interval = Interval::ENTIRE;

/// The enclosure of the x-derivative of `src` over x in `x`.
fn slopes(src: &str, x: Interval) -> Interval {
    p(src)
        .derivative(Var::X)
        .tight_range(x, Interval::ZERO, Tolerance::default())
        .unwrap_or_else(|e| panic!("{src}: {e}"))
        .enclosure
}

/// The enclosure holds [lo, hi] and exceeds it by at most 1e-9 on each side: the issue's
/// tolerance (the default stops at 1e-12 absolute or 1e-10 relative, far inside it). `lo`
/// and `hi` are closed forms computed in f64, a few ulps from the real numbers: the
/// containment is checked up to 1e-15 relative.
fn assert_tight(enc: Interval, lo: f64, hi: f64, what: &str) {
    let ulps = |v: f64| 1e-15 * v.abs().max(1e-300);
    assert!(
        enc.lo() <= lo + ulps(lo) && enc.lo() >= lo - 1e-9,
        "{what}: lo {:e} vs true {lo:e}",
        enc.lo()
    );
    assert!(
        enc.hi() >= hi - ulps(hi) && enc.hi() <= hi + 1e-9,
        "{what}: hi {:e} vs true {hi:e}",
        enc.hi()
    );
}

#[test]
fn saturating_couplings_have_slopes_zero_to_a_tenth_over_r() {
    // Each slope takes every value in (0, 0.1] (the saturation: {0, 0.1} and, as a
    // generalised derivative, [0, 0.1] at the corners); the closure is [0, 0.1]. 0.1 is the
    // real number: the double 0.1 lies above it, so hi >= 0.1 (the double) is required.
    for src in [
        "0.1*x/(1+abs(0.1*x))",
        "0.1*x/sqrt(1+(0.1*x)^2)",
        "0.1*atan(x)",
        "max(-1, min(1, 0.1*x))",
        "tanh(0.1*x)",
    ] {
        assert_tight(slopes(src, R), 0.0, 0.1, src);
    }
}

#[test]
fn rational_saturation_slopes_with_and_without_a_box() {
    // d/dx x/(1+|x|) = 1/(1+|x|)^2: (0, 1] over R, [1/36, 1] on [-5, 5].
    assert_tight(slopes("x/(1+abs(x))", R), 0.0, 1.0, "over R");
    let s = slopes("x/(1+abs(x))", Interval::symmetric(5.0));
    assert_tight(s, 1.0 / 36.0, 1.0, "on [-5, 5]");
    // d/dx 0.1 x / sqrt(1+x^2) = 0.1 (1+x^2)^(-3/2): [0.1 / 26^1.5, 0.1] on [-5, 5].
    let lo = 0.1 / 26f64.powf(1.5);
    let s = slopes("0.1*x/sqrt(1+x^2)", Interval::symmetric(5.0));
    assert!((7.5e-4..7.6e-4).contains(&lo));
    assert_tight(s, lo, 0.1, "0.1 x / sqrt(1+x^2) on [-5, 5]");
}

#[test]
fn saturation_slope_on_a_box_inside_the_linear_part_is_the_gain() {
    let s = slopes("max(-1, min(1, 0.1*x))", Interval::symmetric(5.0));
    assert_tight(s, 0.1, 0.1, "linear part");
}

#[test]
fn dependency_is_removed_by_subdivision() {
    // x (1 - x) on [0, 1]: plain interval evaluation gives [0, 1]; the range is [0, 1/4].
    let e = p("x*(1-x)");
    let r = e
        .tight_range(
            Interval::new(0.0, 1.0),
            Interval::ZERO,
            Tolerance::default(),
        )
        .unwrap();
    assert!(
        e.eval_interval(Interval::new(0.0, 1.0), Interval::ZERO)
            .unwrap()
            .hi()
            >= 1.0
    );
    assert_tight(r.enclosure, 0.0, 0.25, "x(1-x)");
    assert_eq!(r.tight, (true, true));
}

#[test]
fn ranges_in_two_variables() {
    // sin(x) cos(t) on [0, 3]^2: sin in [0, 1] (max at pi/2), cos in [cos 3, 1]; the range is
    // [cos(3), 1] (x = pi/2, t = 3 and x = pi/2, t = 0).
    let b = Interval::new(0.0, 3.0);
    let r = p("sin(x)*cos(t)")
        .tight_range(b, b, Tolerance::default())
        .unwrap();
    assert_tight(r.enclosure, 3f64.cos(), 1.0, "sin(x) cos(t)");
    // x/(1+|x|) + exp(-t) over R x [0, inf): (-1, 2), the sup approached at x -> inf, t = 0.
    let r = p("x/(1+abs(x)) + exp(-t)")
        .tight_range(R, Interval::new(0.0, f64::INFINITY), Tolerance::default())
        .unwrap();
    assert_tight(r.enclosure, -1.0, 2.0, "two tails");
}

#[test]
fn unbounded_slopes_are_infinite_and_bounded_boxes_are_tight() {
    let s = p("x^3")
        .derivative(Var::X)
        .tight_range(R, Interval::ZERO, Tolerance::default())
        .unwrap();
    assert_eq!(s.enclosure.hi(), f64::INFINITY);
    assert_tight(
        slopes("x^3", Interval::symmetric(2.0)),
        0.0,
        12.0,
        "3x^2 on [-2, 2]",
    );
    // exp has no proof of divergence from the tail evaluation; the search stops when the
    // tail box can no longer be split and reports the enclosure reached (infinite).
    let s = p("exp(x)")
        .tight_range(R, Interval::ZERO, Tolerance::default())
        .unwrap();
    assert_eq!(s.enclosure.hi(), f64::INFINITY);
    assert!(s.enclosure.lo() <= 0.0 && s.enclosure.lo() >= -1e-12);
}

#[test]
fn an_exhausted_budget_gives_a_sound_loose_enclosure_marked_as_such() {
    let tol = Tolerance {
        budget: 4,
        ..Tolerance::default()
    };
    let r = p("x*(1-x)")
        .tight_range(Interval::new(0.0, 1.0), Interval::ZERO, tol)
        .unwrap();
    assert!(r.enclosure.encloses(Interval::new(0.0, 0.25)));
    assert!(r.enclosure.hi() > 0.25 + 1e-3, "{}", r.enclosure);
    assert!(!r.tight.1);
}

#[test]
fn definedness_is_decided_on_the_expression_as_written() {
    let defined = |src: &str, x: Interval| p(src).prove_defined(x, Interval::ZERO, 4000);
    for src in [
        "1/(1+x^2)",
        "x/(1+abs(x))",
        "tanh(x) + 0*sqrt(x^2)",
        "log(1+x^2)",
    ] {
        assert_eq!(defined(src, R), Ok(()), "{src}");
    }
    // sqrt(x - x + 1): plain evaluation on a wide box sees x - x as possibly negative.
    assert_eq!(
        defined("sqrt(x - x + 1)", Interval::symmetric(10.0)),
        Ok(())
    );
    match defined("0.1*tanh(x) + 0*sqrt(x)", R) {
        Err(RangeError::Undefined { at, message }) => {
            assert!(at[0] < 0.0, "{at:?}");
            assert_eq!(message, "sqrt of an argument that may be < 0");
        }
        other => panic!("{other:?}"),
    }
    match defined("x + 0*log(x+1)", R) {
        Err(RangeError::Undefined { at, message }) => {
            assert!(at[0] <= -1.0, "{at:?}");
            assert_eq!(message, "log of an argument that may be <= 0");
        }
        other => panic!("{other:?}"),
    }
    // On a box where it is defined, it is.
    assert_eq!(defined("x + 0*log(x+1)", Interval::new(-0.5, 3.0)), Ok(()));
    match p("1/0*sin(t)").prove_defined(Interval::ZERO, Interval::new(0.0, f64::INFINITY), 4000) {
        Err(RangeError::Undefined { message, .. }) => {
            assert_eq!(message, "division by an argument that may be 0");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn min_and_max_parse_print_and_evaluate() {
    let e = p("max(-1, min(1, 0.1*x))");
    assert_eq!(e.to_string(), "max(-1, min(1, 0.1*x))");
    assert_eq!(p(&e.to_string()), e);
    assert!((e.eval(30.0, 0.0) - 1.0).abs() < 1e-15);
    assert!((e.eval(-30.0, 0.0) + 1.0).abs() < 1e-15);
    assert!((e.eval(3.0, 0.0) - 0.3).abs() < 1e-15);
    let enc = e
        .eval_interval(Interval::new(-30.0, 5.0), Interval::ZERO)
        .unwrap();
    assert!(enc.lo() == -1.0 && enc.hi() >= 0.5 && enc.hi() < 0.5 + 1e-15);
    // Generalised derivative: 0.1 inside, 0 outside, [0, 0.1] at a corner.
    let d = e.derivative(Var::X);
    assert!((d.eval(3.0, 0.0) - 0.1).abs() < 1e-15);
    assert!(d.eval(30.0, 0.0).abs() < 1e-300);
    let corner = d
        .eval_interval(Interval::point(10.0), Interval::ZERO)
        .unwrap();
    assert!(corner.lo() <= 0.0 && corner.hi() >= 0.1, "{corner}");
}

/// The slope range of a random member of three families with closed-form ranges on
/// [-b, b]: k x/(1+|k x|) -> [k/(1+kb)^2, k]; k atan(m x) -> [k m/(1+m^2 b^2), k m];
/// c max(-1, min(1, k x)) -> [0, c k] when k b > 1, else [c k, c k].
fn family(which: u8, k: f64, m: f64, b: f64) -> (String, f64, f64) {
    match which {
        0 => (
            format!("{k}*x/(1+abs({k}*x))"),
            k / (1.0 + k * b).powi(2),
            k,
        ),
        1 => (
            format!("{k}*atan({m}*x)"),
            k * m / (1.0 + m * m * b * b),
            k * m,
        ),
        _ => {
            let lo = if k * b > 1.0 { 0.0 } else { m * k };
            (format!("{m}*max(-1, min(1, {k}*x))"), lo, m * k)
        }
    }
}

proptest! {
    #![proptest_config(config(48))]

    /// The enclosure holds the point slopes and is within 1e-9 (plus the closed form's own
    /// rounding, 1e-13 relative) of the true range.
    #[test]
    fn slope_enclosures_are_tight_for_random_saturations(
        which in 0u8..3, k in 0.01..5.0f64, m in 0.1..3.0f64, b in 0.1..20.0f64,
        samples in prop::collection::vec(-1.0..1.0f64, 8)
    ) {
        let (src, lo, hi) = family(which, k, m, b);
        let s = slopes(&src, Interval::symmetric(b));
        let d = p(&src).derivative(Var::X);
        for u in samples {
            let v = d.eval(u * b, 0.0);
            prop_assert!(s.contains(v), "{src}: slope {v} at {} outside {s}", u * b);
        }
        let slack = 1e-13 * hi.abs();
        prop_assert!(s.lo() <= lo + slack && s.lo() >= lo - 1e-9 - slack, "{src}: {s} vs [{lo}, {hi}]");
        prop_assert!(s.hi() >= hi - slack && s.hi() <= hi + 1e-9 + slack, "{src}: {s} vs [{lo}, {hi}]");
    }
}

#[test]
fn a_flat_sum_of_five_thousand_terms_parses_evaluates_and_differentiates() {
    // Built balanced: depth ~ log2(5000), so the recursive walks of the test thread's stack
    // (2 MiB) are safe; the value is the same real number as the left-to-right chain.
    let src = vec!["x"; 5000].join(" + ");
    let e = p(&src);
    assert!((e.eval(0.5, 0.0) - 2500.0).abs() < 1e-9);
    let d = e.derivative(Var::X);
    let enc = d.eval_interval(R, Interval::ZERO).unwrap();
    assert!(enc.is_point() && enc.contains(5000.0), "{enc}");
    assert_eq!(p(&e.to_string()), e, "display parses back to the same tree");
    assert!((e.compile().eval(0.5, 0.0) - 2500.0).abs() < 1e-9);
    // Signs survive the balancing: x - x + x - x ... (5001 terms) is x.
    let mut mixed = String::from("x");
    for i in 0..5000 {
        mixed.push_str(if i % 2 == 0 { " - x" } else { " + x" });
    }
    let e = p(&mixed);
    assert!((e.eval(0.75, 0.0) - 0.75).abs() < 1e-12);
    let enc = e
        .derivative(Var::X)
        .eval_interval(R, Interval::ZERO)
        .unwrap();
    assert!(enc.is_point() && enc.contains(1.0), "{enc}");
    // Real nesting is still limited.
    let deep = format!("{}x{}", "sin(".repeat(300), ")".repeat(300));
    assert!(crate::expr::parse(&deep, &[Var::X]).is_err());
}
