//! Symbolic derivatives: closed forms, simplification and finite differences.

use super::{config, p};
use crate::expr::Var;
use proptest::prelude::*;

#[test]
fn closed_forms_print_simplified() {
    let cases = [
        ("x^2", "2*x"),
        ("x^3", "3*x^2"),
        ("3*x + 2", "3"),
        ("sin(x)", "cos(x)"),
        ("cos(x)", "-sin(x)"),
        ("exp(2*x)", "exp(2*x)*2"),
        ("log(x)", "1/x"),
        ("tanh(x)", "1 - tanh(x)^2"),
        ("tanh(0.1*x)", "(1 - tanh(0.1*x)^2)*0.1"),
        ("atan(x)", "1/(1 + x^2)"),
        ("x*t", "t"),
        ("t", "0"),
        ("-x", "-1"),
        ("x - x", "0"),
        ("pi*x", "pi"),
        ("2^x", "2^x*log(2)"),
    ];
    for (src, want) in cases {
        assert_eq!(p(src).derivative(Var::X).to_string(), want, "d/dx {src}");
    }
    assert_eq!(p("x*t^2").derivative(Var::T).to_string(), "x*(2*t)");
}

#[test]
fn derivatives_match_closed_forms_at_points() {
    // (expression, hand-derived derivative) pairs, compared at several points in f64: both
    // sides round each operation, so agreement within 1e-13 relative is expected.
    let cases = [
        ("x^x", "x^x*(log(x) + 1)"),
        ("sqrt(x)", "0.5/sqrt(x)"),
        ("tan(x)", "1/cos(x)^2"),
        ("sinh(x)*cosh(x)", "cosh(2*x)"),
        ("x/(1 + x^2)", "(1 - x^2)/(1 + x^2)^2"),
        ("abs(x - 1)", "(x - 1)/abs(x - 1)"),
        ("exp(-x^2)", "-2*x*exp(-x^2)"),
        ("x^0.5", "0.5*x^-0.5"),
    ];
    for (src, want) in cases {
        let (d, w) = (p(src).derivative(Var::X), p(want));
        for x in [0.3, 0.7, 1.3, 1.9] {
            let (a, b) = (d.eval(x, 0.0), w.eval(x, 0.0));
            assert!(
                (a - b).abs() <= 1e-13 * (1.0 + b.abs()),
                "d/dx {src} at {x}: {a} vs {b} ({d})"
            );
        }
    }
}

/// Expressions covering every rule, with x and t ranges inside their domains.
const SMOOTH: [&str; 12] = [
    "x^3 - 2*x*t + t^2",
    "sin(x*t) + cos(x - t)",
    "tan(0.5*x)",
    "exp(0.3*x)*log(1 + t^2)",
    "sqrt(1 + x^2) / (2 + sin(t))",
    "tanh(0.1*x)*atan(t)",
    "sinh(0.5*x) - cosh(0.5*t)",
    "(1 + x^2)^t",
    "abs(x)^1.5",
    "2^(x*t)",
    "-(x/(3 + t))",
    "pi*x^-2",
];

proptest! {
    #![proptest_config(config(200))]

    /// Central differences (f(v + h) - f(v - h)) / 2h = f'(v) + h^2 f'''(xi) / 6 up to
    /// rounding 2 eps |f| / (2h). With h = 1e-4, |x| in [0.5, 1.4] (kept away from 0 for abs
    /// and x^-2, and |0.5 x| < pi/2 for tan) and |t| <= 1.4, |f| and |f'''| stay below ~200
    /// on these ranges, so the error is below 200 (1.7e-9 + 1.1e-12) < 1e-6; tolerance 1e-5
    /// relative to 1 + |f'|.
    #[test]
    fn derivatives_match_central_differences(k in 0usize..SMOOTH.len(), sx in prop::bool::ANY, ax in 0.5..1.4f64, t in -1.4..1.4f64) {
        let e = p(SMOOTH[k]);
        let x = if sx { ax } else { -ax };
        let h = 1e-4;
        let fd_x = (e.eval(x + h, t) - e.eval(x - h, t)) / (2.0 * h);
        let fd_t = (e.eval(x, t + h) - e.eval(x, t - h)) / (2.0 * h);
        let dx = e.derivative(Var::X).eval(x, t);
        let dt = e.derivative(Var::T).eval(x, t);
        prop_assert!((dx - fd_x).abs() <= 1e-5 * (1.0 + dx.abs()), "d/dx {} at ({x}, {t}): {dx} vs {fd_x}", SMOOTH[k]);
        prop_assert!((dt - fd_t).abs() <= 1e-5 * (1.0 + dt.abs()), "d/dt {} at ({x}, {t}): {dt} vs {fd_t}", SMOOTH[k]);
    }
}
