//! Directed rounding against exact rational arithmetic.
//!
//! Every directed operation (add, sub, mul, div, sqrt; down and up) is checked on random
//! doubles, subnormals, values near 2^-1022, near f64::MAX, powers of two and mixed signs,
//! against the exact result computed with big rationals (every finite double is a rational).
//! Two laws: the bound is on its side of the exact value, and it is the tightest double bound
//! (down is the largest double <= exact, up the smallest double >= exact; an exact result that
//! is a double is returned as itself). The implementation has no deliberate widening, so no
//! allowance is made anywhere.

use crate::util::proptest_config;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Zero};
use proptest::prelude::*;
use scalecert::interval::{
    add_down, add_up, div_down, div_up, mul_down, mul_up, sqrt_down, sqrt_up, sub_down, sub_up,
    Interval,
};
use std::cmp::Ordering;

fn rat(x: f64) -> BigRational {
    BigRational::from_float(x).expect("finite double")
}

/// x compared with an exact rational, x possibly infinite.
fn cmp(x: f64, e: &BigRational) -> Ordering {
    if x == f64::INFINITY {
        Ordering::Greater
    } else if x == f64::NEG_INFINITY {
        Ordering::Less
    } else {
        rat(x).cmp(e)
    }
}

/// `d` is the largest double <= e: d <= e < next_up(d).
fn is_tight_down(d: f64, e: &BigRational) -> bool {
    !d.is_nan() && cmp(d, e) != Ordering::Greater && cmp(d.next_up(), e) == Ordering::Greater
}

/// `u` is the smallest double >= e: next_down(u) < e <= u.
fn is_tight_up(u: f64, e: &BigRational) -> bool {
    !u.is_nan() && cmp(u, e) != Ordering::Less && cmp(u.next_down(), e) == Ordering::Less
}

/// Finite doubles of every kind the arithmetic has special paths for.
fn double() -> impl Strategy<Value = f64> {
    let sign = any::<bool>();
    let magnitude = prop_oneof![
        // Any finite bit pattern: all binades, uniformly.
        (0u64..0x7ff0_0000_0000_0000).prop_map(f64::from_bits),
        // Subnormals.
        (1u64..0x0010_0000_0000_0000).prop_map(f64::from_bits),
        // Within a few thousand ulps of 2^-1022 on either side.
        (0x000f_ffff_ffff_f000u64..0x0010_0000_0000_1000).prop_map(f64::from_bits),
        // Small multiples of 2^-1022 (3 2^-1022 is the divisor).
        (1u32..64).prop_map(|k| f64::from(k) * f64::MIN_POSITIVE),
        // Just below f64::MAX.
        (0u64..4096).prop_map(|k| f64::from_bits(f64::MAX.to_bits() - k)),
        // Large but not extreme: products and sums overflow or nearly so.
        (0x7fd0_0000_0000_0000u64..0x7ff0_0000_0000_0000).prop_map(f64::from_bits),
        // Powers of two (exact products, quotients and square roots of even powers).
        (-1074i32..=1023).prop_map(pow2),
        // Small integers and simple fractions (exact sums, 1/3-type quotients).
        (1u32..1000).prop_map(f64::from),
        (1u32..1000, 1u32..1000).prop_map(|(a, b)| f64::from(a) / f64::from(b)),
        Just(0.0),
    ];
    (sign, magnitude).prop_map(|(s, m)| if s { -m } else { m })
}

fn pow2(k: i32) -> f64 {
    // 2^k exactly, also in the subnormal range (powi would underflow in steps).
    if k >= -1022 {
        f64::from_bits(((k + 1023) as u64) << 52)
    } else {
        f64::from_bits(1u64 << (k + 1074))
    }
}

/// Checks a (down, up) pair against the exact value, naming the operation on failure.
fn check_pair(op: &str, a: f64, b: f64, down: f64, up: f64, exact: &BigRational) {
    assert!(
        is_tight_down(down, exact),
        "{op}_down({a:e}, {b:e}) = {down:e} is not the largest double below the exact value"
    );
    assert!(
        is_tight_up(up, exact),
        "{op}_up({a:e}, {b:e}) = {up:e} is not the smallest double above the exact value"
    );
}

proptest! {
    #![proptest_config(proptest_config(3000))]

    #[test]
    fn add_and_sub_are_tight_directed_bounds(a in double(), b in double()) {
        check_pair("add", a, b, add_down(a, b), add_up(a, b), &(rat(a) + rat(b)));
        check_pair("sub", a, b, sub_down(a, b), sub_up(a, b), &(rat(a) - rat(b)));
    }

    #[test]
    fn mul_is_a_tight_directed_bound(a in double(), b in double()) {
        check_pair("mul", a, b, mul_down(a, b), mul_up(a, b), &(rat(a) * rat(b)));
    }

    #[test]
    fn div_is_a_tight_directed_bound(a in double(), b in double()) {
        prop_assume!(b != 0.0);
        check_pair("div", a, b, div_down(a, b), div_up(a, b), &(rat(a) / rat(b)));
    }

    #[test]
    fn sqrt_is_a_tight_directed_bound(x in double()) {
        let x = x.abs();
        let (d, u) = (sqrt_down(x), sqrt_up(x));
        let xr = rat(x);
        let sq = |v: f64| rat(v) * rat(v);
        // Both bounds are finite for finite x: sqrt(MAX) < 2^512.
        prop_assert!(d >= 0.0 && u.is_finite(), "sqrt bounds of {x:e}: {d:e}, {u:e}");
        prop_assert!(sq(d) <= xr, "sqrt_down({x:e}) = {d:e} is above sqrt(x)");
        prop_assert!(sq(u) >= xr, "sqrt_up({x:e}) = {u:e} is below sqrt(x)");
        // Tightest: the next double up from d is above sqrt(x), the next one down from u below.
        prop_assert!(sq(d.next_up()) > xr, "sqrt_down({x:e}) = {d:e} is not tight");
        let below = u.next_down();
        prop_assert!(below < 0.0 || sq(below) < xr, "sqrt_up({x:e}) = {u:e} is not tight");
    }

    /// The interval operators inherit the law: a point interval operation encloses the exact
    /// result, and so does an interval quotient with tiny operands.
    #[test]
    fn interval_quotient_of_points_encloses_the_exact_quotient(a in double(), b in double()) {
        prop_assume!(b != 0.0);
        let q = Interval::point(a) / Interval::point(b);
        let e = rat(a) / rat(b);
        prop_assert!(cmp(q.lo(), &e) != Ordering::Greater && cmp(q.hi(), &e) != Ordering::Less);
    }
}

/// The case: 2^-1022 / (3 2^-1022) = 1/3, which the unscaled FMA remainder missed
/// (it underflowed to 0 and fl(1/3) < 1/3 was returned as an upper bound).
#[test]
fn div_up_of_tiny_dividend_is_above_one_third() {
    let a = f64::MIN_POSITIVE;
    let b = 3.0 * f64::MIN_POSITIVE;
    let third = BigRational::one() / BigRational::from_integer(BigInt::from(3));
    let (d, u) = (div_down(a, b), div_up(a, b));
    assert!(
        rat(u) > third,
        "div_up(2^-1022, 3 2^-1022) = {u:e} is below 1/3"
    );
    assert!(
        rat(d) < third,
        "div_down(2^-1022, 3 2^-1022) = {d:e} is above 1/3"
    );
    assert!(is_tight_up(u, &third) && is_tight_down(d, &third));
    // The same quotient through the interval type.
    let q = Interval::point(a) / Interval::point(b);
    assert!(rat(q.lo()) < third && third < rat(q.hi()));
}

/// Residuals that underflow in the other operations: a product and a square root just above
/// the subnormal range, each inexact.
#[test]
fn tiny_products_and_roots_are_widened_on_the_right_side() {
    // (1 + 2^-52) 2^-1000 * (1 + 2^-52) 2^-20: exact product (1 + 2^-51 + 2^-104) 2^-1020.
    let a = (1.0 + f64::EPSILON) * pow2(-1000);
    let b = (1.0 + f64::EPSILON) * pow2(-20);
    let exact = rat(a) * rat(b);
    assert!(is_tight_down(mul_down(a, b), &exact) && is_tight_up(mul_up(a, b), &exact));
    assert!(
        rat(mul_up(a, b)) > exact,
        "the product is inexact, so up is strictly above"
    );
    // sqrt(3 2^-1074): x - r^2 lies far below 2^-1074.
    let x = 3.0 * pow2(-1074);
    let (d, u) = (sqrt_down(x), sqrt_up(x));
    assert!(rat(d) * rat(d) < rat(x) && rat(x) < rat(u) * rat(u));
    assert!(!BigRational::is_zero(&(rat(u) - rat(d))));
}
