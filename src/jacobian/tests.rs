use super::*;
use crate::expr::{parse, Var};

fn psi(src: &str) -> Expr {
    parse(src, &[Var::X]).expect("test expression parses")
}

#[test]
fn tanh_slopes_over_the_real_line_are_zero_to_k() {
    // psi' = 0.1 (1 - tanh(0.1 x)^2) takes every value in (0, 0.1]; the closure is [0, 0.1].
    let s = coupling_slopes(&psi("tanh(0.1*x)"), None).unwrap();
    assert!(s.lo() <= 0.0 && s.lo() >= -1e-300, "lo = {}", s.lo());
    assert!(
        s.hi() >= 0.1 && s.hi() <= 0.1 * (1.0 + 4.0 * f64::EPSILON),
        "hi = {}",
        s.hi()
    );
}

#[test]
fn tanh_slopes_on_a_box_start_at_sech_squared() {
    // On |x| <= 5 the smallest slope is 0.1 sech^2(0.5) = 0.1 / cosh(0.5)^2.
    let s = coupling_slopes(&psi("tanh(0.1*x)"), Some(5.0)).unwrap();
    let exact = 0.1 / 0.5f64.cosh().powi(2);
    assert!(
        s.lo() <= exact && exact - s.lo() < 1e-14,
        "lo = {} vs {exact}",
        s.lo()
    );
    assert!(s.hi() >= 0.1 && s.hi() - 0.1 < 1e-15);
}

#[test]
fn linear_coupling_has_unit_slope() {
    let s = coupling_slopes(&psi("x"), None).unwrap();
    assert!(s.is_point() && s.contains(1.0));
}

#[test]
fn cubic_coupling_is_rejected_as_unbounded_over_r() {
    let e = coupling_slopes(&psi("x^3"), None).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("unbounded on all of R"), "{msg}");
    // ... but on a box it is bounded: 3 x^2 in [0, 12] for |x| <= 2.
    let s = coupling_slopes(&psi("x^3"), Some(2.0)).unwrap();
    assert!(s.lo() <= 0.0 && s.hi() >= 12.0 && s.hi() < 12.0 + 1e-12);
}

#[test]
fn a_ii_is_the_shift_plus_the_gain_column() {
    // q = 2: [[-a0 - b0 S, 1, 0], [-a1 - b1 S, 0, 1], [-a2 - b2 S, 0, 0]].
    let g = Gains::new(vec![1.0, 2.0, 3.0], vec![0.5, 0.25, 0.125], vec![0.0; 3]);
    let m = a_ii(&g, true, Interval::point(2.0));
    let expect = [[-2.0, 1.0, 0.0], [-2.5, 0.0, 1.0], [-3.25, 0.0, 0.0]];
    for (i, row) in expect.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            assert!(
                m.get(i, j).is_point() && m.get(i, j).contains(v),
                "({i},{j})"
            );
        }
    }
    // Without the leader link only the instant coupling remains in the first column.
    let m = a_ii(&g, false, Interval::point(2.0));
    assert!(m.get(0, 0).contains(-1.0) && m.get(2, 0).contains(-0.25));
}
