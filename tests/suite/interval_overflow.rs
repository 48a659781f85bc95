//! Interval operations at the edges of the doubles: huge and infinite endpoints.
//!
//! Law, for random intervals whose endpoints range over every binade, f64::MAX and infinity:
//! every operation returns a valid interval (no NaN, lo <= hi, lo < +inf, hi > -inf: overflow
//! widens to a half line, never to [inf, inf]) that holds the correctly rounded value of the
//! operation at sampled points (core-math for the elementary functions and powers, IEEE
//! round-to-nearest for + - * /). A correctly rounded value lies in every float interval that
//! holds the exact value, so containment is necessary for a rigorous enclosure. A point value
//! that overflowed (+-inf) requires the enclosure to reach that infinity.

use crate::util::{check_cases, proptest_config};
use proptest::prelude::*;
use scalecert::interval::Interval;

fn endpoint() -> impl Strategy<Value = f64> {
    let magnitude = prop_oneof![
        3 => (0u64..0x7ff0_0000_0000_0000).prop_map(f64::from_bits),
        2 => (0u64..4096).prop_map(|k| f64::from_bits(f64::MAX.to_bits() - k)),
        2 => (0x7f00_0000_0000_0000u64..0x7ff0_0000_0000_0000).prop_map(f64::from_bits),
        1 => Just(f64::INFINITY),
        1 => Just(0.0),
        2 => 0.0..10.0f64,
    ];
    (any::<bool>(), magnitude).prop_map(|(s, m)| if s { -m } else { m })
}

fn interval() -> impl Strategy<Value = Interval> {
    (endpoint(), endpoint()).prop_map(|(a, b)| Interval::new(a.min(b), a.max(b)))
}

/// Points of x: its finite endpoints and one inside (infinite ends read as +-f64::MAX).
fn points(x: Interval, fr: f64) -> Vec<f64> {
    let lo = x.lo().max(-f64::MAX);
    let hi = x.hi().min(f64::MAX);
    let inside = (lo * (1.0 - fr) + hi * fr).clamp(lo, hi);
    let inside = if inside.is_finite() { inside } else { x.mid() };
    vec![lo, hi, inside]
}

fn valid(r: Interval) -> bool {
    !r.lo().is_nan()
        && !r.hi().is_nan()
        && r.lo() <= r.hi()
        && r.lo() < f64::INFINITY
        && r.hi() > f64::NEG_INFINITY
}

/// `r` is valid and holds the point value v (NaN: no point value, only validity checked).
fn holds(r: Interval, v: f64) -> bool {
    valid(r)
        && (v.is_nan()
            || (v == f64::INFINITY && r.hi() == f64::INFINITY)
            || (v == f64::NEG_INFINITY && r.lo() == f64::NEG_INFINITY)
            || r.contains(v))
}

macro_rules! check {
    ($name:expr, $r:expr, $v:expr, $($x:expr),*) => {{
        let (r, v) = ($r, $v);
        prop_assert!(holds(r, v), "{} of {:?}: {:?} does not hold {:e}", $name, ($($x),*), r, v);
    }};
}

proptest! {
    #![proptest_config(proptest_config(2000))]

    #[test]
    fn arithmetic_is_valid_and_encloses(x in interval(), y in interval(), fr in 0.0..1.0f64, gr in 0.0..1.0f64) {
        for a in points(x, fr) {
            for b in points(y, gr) {
                check!("add", x + y, a + b, x, y);
                check!("sub", x - y, a - b, x, y);
                // 0 * inf is 0 for interval endpoints (limits of reals).
                let p = if a == 0.0 || b == 0.0 { 0.0 } else { a * b };
                check!("mul", x * y, p, x, y);
                let q = if b == 0.0 { f64::NAN } else { a / b };
                check!("div", x / y, q, x, y);
            }
            check!("sqr", x.sqr(), a * a, x);
            check!("abs", x.abs(), a.abs(), x);
            check!("neg", -x, -a, x);
        }
        prop_assert!(valid(x.hull(y)) && valid(x.max(y)) && valid(x.min(y)));
        prop_assert!(x.contains(x.mid()), "mid of {x:?}");
        prop_assert!(!x.width().is_nan() && !x.rad().is_nan());
    }

    #[test]
    fn scaling_by_powers_of_two_is_valid_and_encloses(x in interval(), k in -3000i32..3000, fr in 0.0..1.0f64) {
        let r = x.scale_pow2(k);
        for a in points(x, fr) {
            // a 2^k computed in two exact-as-possible steps; the enclosure must also exclude 0
            // when a is nonzero (a tiny product is not 0).
            let v = a * 2f64.powi(k / 2) * 2f64.powi(k - k / 2);
            if v != 0.0 || a == 0.0 {
                check!("scale_pow2", r, v, x, k);
            }
            if a > 0.0 {
                prop_assert!(r.hi() > 0.0, "{x:?} * 2^{k} = {r:?} lost the positive value {a:e}");
            }
        }
    }
}

/// `coupling = "x^100"` over all of R built [inf, inf] (`Interval::point(inf)` inside the
/// power) and panicked; the power of an unbounded interval is now the half line.
#[test]
fn power_100_of_the_whole_line_is_the_half_line() {
    let r = Interval::ENTIRE
        .pow(Interval::point(100.0))
        .expect("x^100 is defined everywhere");
    assert_eq!((r.lo(), r.hi()), (0.0, f64::INFINITY));
    let odd = Interval::ENTIRE
        .pow(Interval::point(99.0))
        .expect("defined");
    assert!(odd.lo() == f64::NEG_INFINITY && odd.hi() == f64::INFINITY);
    // A huge finite base overflows to [MAX, inf], not [inf, inf].
    let big = Interval::new(1e10, 1e300)
        .pow(Interval::point(100.0))
        .expect("defined");
    assert_eq!((big.lo(), big.hi()), (f64::MAX, f64::INFINITY));
}

/// The constructors read an infinite point as the half line beyond the doubles.
#[test]
fn infinite_points_are_half_lines() {
    let p = Interval::point(f64::INFINITY);
    assert_eq!((p.lo(), p.hi()), (f64::MAX, f64::INFINITY));
    let m = Interval::point(f64::NEG_INFINITY);
    assert_eq!((m.lo(), m.hi()), (f64::NEG_INFINITY, -f64::MAX));
    assert!(Interval::try_new(f64::INFINITY, 1.0).is_none());
    assert!(Interval::try_new(f64::NAN, 1.0).is_none());
    // Scaling by 2^-1100 keeps a positive value positive (2^-1100 as a double is 0).
    let tiny = Interval::ONE.scale_pow2(-1100);
    assert!(tiny.lo() >= 0.0 && tiny.hi() > 0.0);
}

/// Integer powers, real powers and the functions defined on part of the line (ln, sqrt, tan):
/// an interval outside the domain (or holding a pole) must be refused (`None`), and is
/// counted; each law is checked on at least a quarter of the cases.
#[test]
fn integer_powers_are_valid_and_enclose() {
    let strategy = (interval(), -70i32..=300, 0.0..1.0f64);
    check_cases(
        "integer_powers_are_valid_and_enclose",
        2000,
        &[("pow", 500), ("powi", 200)],
        strategy,
        |tally, (x, k, fr)| {
            let kf = f64::from(k);
            let r = x.pow(Interval::point(kf));
            if k < 0 && x.contains(0.0) {
                prop_assert!(r.is_none());
                tally.outside("pow");
            } else {
                let r = r.expect("an integer power of an interval without 0, or k >= 0");
                for a in points(x, fr) {
                    check!("pow", r, core_math::pow(a, kf), x, k);
                }
                tally.checked("pow");
            }
            if (-64..=64).contains(&k) {
                match x.powi(k) {
                    Some(r) => {
                        for a in points(x, fr) {
                            check!("powi", r, core_math::pow(a, kf), x, k);
                        }
                        tally.checked("powi");
                    }
                    None => {
                        // Refused only for a negative power of an interval holding 0.
                        prop_assert!(k < 0 && x.contains(0.0), "powi({x:?}, {k}) refused");
                        tally.outside("powi");
                    }
                }
            }
            Ok(())
        },
    );
}

#[test]
fn real_powers_are_valid_and_enclose() {
    let strategy = (interval(), -400.0..400.0f64, 0.0..1.0f64);
    check_cases(
        "real_powers_are_valid_and_enclose",
        2000,
        &[("pow", 500)],
        strategy,
        |tally, (x, y, fr)| {
            let Some(r) = x.pow(Interval::point(y)) else {
                tally.outside("pow");
                return Ok(());
            };
            let mut any = false;
            for a in points(x, fr) {
                if a >= 0.0 {
                    check!("pow", r, core_math::pow(a, y), x, y);
                    any = true;
                }
            }
            tally.record("pow", any);
            Ok(())
        },
    );
}

#[test]
fn elementary_functions_are_valid_and_enclose() {
    let strategy = (interval(), 0.0..1.0f64);
    check_cases(
        "elementary_functions_are_valid_and_enclose",
        2000,
        // ln needs both endpoints positive (a quarter of the random sign pairs, less those
        // with a zero endpoint), sqrt the upper one non-negative (about half).
        &[
            ("exp...cos", 2000),
            ("ln", 300),
            ("sqrt", 700),
            ("tan", 100),
        ],
        strategy,
        |tally, (x, fr)| {
            let ln = x.ln();
            let sqrt = x.sqrt();
            let tan = x.tan();
            for a in points(x, fr) {
                check!("exp", x.exp(), core_math::exp(a), x);
                check!("sinh", x.sinh(), core_math::sinh(a), x);
                check!("cosh", x.cosh(), core_math::cosh(a), x);
                check!("tanh", x.tanh(), core_math::tanh(a), x);
                check!("atan", x.atan(), core_math::atan(a), x);
                check!("sin", x.sin(), core_math::sin(a), x);
                check!("cos", x.cos(), core_math::cos(a), x);
                if let Some(r) = ln {
                    check!("ln", r, core_math::log(a), x);
                }
                if let Some(r) = sqrt {
                    check!("sqrt", r, if a >= 0.0 { a.sqrt() } else { f64::NAN }, x);
                }
                if let Some(r) = tan {
                    check!("tan", r, core_math::tan(a), x);
                }
            }
            tally.checked("exp...cos");
            // A refusal must be justified: ln needs x > 0, sqrt x >= 0 (a partly negative
            // interval is cut to its non-negative part), tan an interval without a pole.
            match ln {
                Some(_) => tally.checked("ln"),
                None => {
                    prop_assert!(x.lo() <= 0.0, "ln({x:?}) refused");
                    tally.outside("ln");
                }
            }
            match sqrt {
                Some(_) => tally.checked("sqrt"),
                None => {
                    prop_assert!(x.hi() < 0.0, "sqrt({x:?}) refused");
                    tally.outside("sqrt");
                }
            }
            match tan {
                Some(_) => tally.checked("tan"),
                None => tally.outside("tan"),
            }
            Ok(())
        },
    );
}
