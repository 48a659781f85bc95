//! f64, interval and compiled evaluation.

use super::{config, p, strategy};
use crate::expr::Var;
use crate::interval::Interval;
use proptest::prelude::*;

const R: Interval = Interval::ENTIRE;

#[test]
fn one_minus_tanh_squared_over_the_line_is_exactly_zero_to_one() {
    // tanh(R) = [-1, 1] (clamped), its sqr is [0, 1], and 1 - [0, 1] = [0, 1] exactly.
    let e = p("1 - tanh(0.1*x)^2");
    assert_eq!(e.eval_interval(R, R), Ok(Interval::new(0.0, 1.0)));
}

#[test]
fn coupling_slope_encloses_to_zero_to_a_tenth() {
    // d/dx tanh(0.1 x) = (1 - tanh(0.1 x)^2) * 0.1: [0, 1] times the enclosure
    // [prev(0.1), 0.1] of the decimal 1/10 (the double 0.1 lies above 1/10).
    let d = p("tanh(0.1*x)").derivative(Var::X);
    assert_eq!(d.eval_interval(R, R), Ok(Interval::new(0.0, 0.1)));
}

#[test]
fn literals_enclose_the_decimal() {
    let at = |src: &str| p(src).eval_interval(R, R).expect("constant");
    // 0.1 -> 0.1000000000000000055 > 1/10; 0.3 -> 0.2999999999999999889 < 3/10.
    assert_eq!(at("0.1"), Interval::new(0.1f64.next_down(), 0.1));
    assert_eq!(at("0.3"), Interval::new(0.3, 0.3f64.next_up()));
    assert_eq!(at("0.5"), Interval::point(0.5));
    assert_eq!(
        at("pi"),
        Interval::new(std::f64::consts::PI, std::f64::consts::PI.next_up())
    );
}

#[test]
fn domain_errors_name_the_function() {
    let unit = Interval::new(-1.0, 1.0);
    let cases = [
        ("log(x)", "log of an argument that may be <= 0"),
        ("sqrt(x)", "sqrt of an argument that may be < 0"),
        ("1/x", "division by an argument that may be 0"),
        (
            "tan(x + 1)",
            "tan of an argument that may contain a pole pi/2 + k pi",
        ),
        (
            "x^0.5",
            "power of an argument that may be negative to a non-integer exponent",
        ),
        (
            "x^-1",
            "negative integer power of an argument that may be 0",
        ),
        (
            "(x + 1)^(x - 1)",
            "power of an argument that may be 0 to an exponent that may be <= 0",
        ),
    ];
    for (src, message) in cases {
        let err = p(src).eval_interval(unit, unit).expect_err(src);
        assert_eq!(err.message, message, "{src}");
    }
}

#[test]
fn even_powers_are_sharp() {
    // x^2 over [-3, 2] is [0, 9], not the [-6, 9] of x*x; x^4 is [0, 81].
    let x = Interval::new(-3.0, 2.0);
    assert_eq!(p("x^2").eval_interval(x, x), Ok(Interval::new(0.0, 9.0)));
    assert_eq!(p("x^4").eval_interval(x, x), Ok(Interval::new(0.0, 81.0)));
    assert_eq!(p("x^3").eval_interval(x, x), Ok(Interval::new(-27.0, 8.0)));
}

/// A box [c - w, c + w] and a point in it at fraction s.
fn boxed(c: f64, w: f64, s: f64) -> (Interval, f64) {
    let b = Interval::new(c - w, c + w);
    (b, (b.lo() + s * (b.hi() - b.lo())).clamp(b.lo(), b.hi()))
}

proptest! {
    #![proptest_config(config(1000))]

    /// Every operation of `eval` is correctly rounded, so its value at a point of the box lies
    /// in the interval enclosure over the box (whenever the enclosure exists and the value is
    /// finite).
    #[test]
    fn interval_evaluation_encloses_point_values(e in strategy::expr(), cx in -4.0..4.0f64, wx in 0.0..2.0f64, sx in 0.0..1.0f64, ct in -4.0..4.0f64, wt in 0.0..2.0f64, st in 0.0..1.0f64) {
        let (bx, x) = boxed(cx, wx, sx);
        let (bt, t) = boxed(ct, wt, st);
        let v = e.eval(x, t);
        if let (Ok(enc), true) = (e.eval_interval(bx, bt), v.is_finite()) {
            prop_assert!(enc.contains(v), "{e} at ({x}, {t}) = {v:e} outside {enc}");
        }
        // The point box itself must hold the value too.
        if let (Ok(enc), true) = (e.eval_interval(Interval::point(x), Interval::point(t)), v.is_finite()) {
            prop_assert!(enc.contains(v), "{e} at ({x}, {t}) = {v:e} outside point enclosure {enc}");
        }
    }

    /// Same for derivatives (they exercise `sqr`, division and the chain rule).
    #[test]
    fn interval_evaluation_encloses_derivative_values(e in strategy::expr(), cx in -4.0..4.0f64, wx in 0.0..1.0f64, sx in 0.0..1.0f64, t in -4.0..4.0f64) {
        let d = e.derivative(Var::X);
        let (bx, x) = boxed(cx, wx, sx);
        let v = d.eval(x, t);
        if let (Ok(enc), true) = (d.eval_interval(bx, Interval::point(t)), v.is_finite()) {
            prop_assert!(enc.contains(v), "{d} at ({x}, {t}) = {v:e} outside {enc}");
        }
    }

    /// The compiled program performs the same operations in the same order: bit-identical.
    #[test]
    fn compiled_matches_eval_bit_for_bit(e in strategy::expr(), x in -10.0..10.0f64, t in -10.0..10.0f64) {
        for e in [e.derivative(Var::X), e] {
            let c = e.compile();
            let (a, b) = (e.eval(x, t), c.eval(x, t));
            prop_assert!(a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()), "{e}: {a} vs {b}");
        }
    }
}

#[test]
fn compiled_deep_programs_use_the_heap_stack() {
    // Right-nested sums need one stack slot per level: 150 > 64 inline slots.
    let src = format!("{}x{}", "(1 + ".repeat(150), ")".repeat(150));
    let e = p(&src);
    assert_eq!(e.compile().eval(0.5, 0.0), e.eval(0.5, 0.0));
    assert_eq!(e.eval(0.5, 0.0), 150.5);
}

#[test]
fn depends_on_sees_through_functions() {
    assert!(p("sin(t)*2").depends_on(Var::T));
    assert!(!p("sin(t)*2").depends_on(Var::X));
    assert!(!p("pi + 0.1").depends_on(Var::X));
}
