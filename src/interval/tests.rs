use super::*;

#[test]
fn exact_operations_stay_points() {
    let a = Interval::point(0.5);
    let b = Interval::point(0.25);
    assert!((a + b).is_point());
    assert!((a * b).is_point());
    assert!((a / b).is_point());
    assert!((Interval::point(2.25).sqrt().unwrap()).is_point());
}

#[test]
fn inexact_operations_enclose_the_exact_value() {
    // 0.1 + 0.2: the exact sum of the two doubles lies strictly between neighbours.
    let s = Interval::point(0.1) + Interval::point(0.2);
    assert!(!s.is_point());
    assert!(s.width() <= 2.0 * f64::EPSILON * 0.3);
    // 1/3 encloses the rational 1/3: 3 * lo < 1 < 3 * hi in exact arithmetic.
    let q = Interval::ONE / Interval::point(3.0);
    assert!(q.lo() < q.hi());
    assert!(3.0f64.mul_add(q.lo(), -1.0) < 0.0);
    assert!(3.0f64.mul_add(q.hi(), -1.0) > 0.0);
}

#[test]
fn sqr_of_interval_straddling_zero_starts_at_zero() {
    let s = Interval::new(-3.0, 2.0).sqr();
    assert_eq!(s.lo().to_bits(), 0.0f64.to_bits());
    assert!(s.hi() >= 9.0 && s.hi() <= 9.0f64.next_up());
}

#[test]
fn division_by_interval_with_zero_is_entire() {
    let d = Interval::ONE / Interval::new(-1.0, 1.0);
    assert!(d.lo().is_infinite() && d.hi().is_infinite());
}

#[test]
fn overflow_rounds_to_infinity_on_the_outer_side_only() {
    let big = Interval::point(f64::MAX);
    let s = big + big;
    assert!(s.lo() == f64::MAX && s.hi().is_infinite());
}

#[test]
fn max_nan_propagates_nan_where_f64_max_drops_it() {
    assert!(max_nan(f64::NAN, 1.0).is_nan());
    assert!(max_nan(1.0, f64::NAN).is_nan());
    assert!(max_nan(f64::NAN, 0.0).is_nan());
    assert_eq!(max_nan(-1.0, 2.0), 2.0);
    // A fold over bounds with one NaN ends NaN, in any position.
    for at in 0..3 {
        let mut v = [1.0, 5.0, 3.0];
        v[at] = f64::NAN;
        assert!(v.iter().copied().fold(f64::NEG_INFINITY, max_nan).is_nan());
        assert!(!v.iter().copied().fold(f64::NEG_INFINITY, f64::max).is_nan());
    }
}
