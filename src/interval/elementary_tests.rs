//! Tests of the interval elementary functions.
//!
//! Two laws for every function and random interval X:
//! - containment: f(X) holds the correctly rounded value (core-math) at sampled points of X;
//!   a correctly rounded value lies in every float interval that holds the exact value, so
//!   this is a necessary condition of a rigorous enclosure;
//! - tightness: f(X) lies inside the hull of the point values at the endpoints and at the
//!   extrema inside X, widened by 2 ulps (the implementation widens by 1).

use super::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

fn config() -> Config {
    Config {
        cases: 400,
        rng_seed: RngSeed::Fixed(0x5ca1_ec37),
        failure_persistence: None,
        ..Config::default()
    }
}

fn down_n(x: f64, n: usize) -> f64 {
    (0..n).fold(x, |v, _| v.next_down())
}

fn up_n(x: f64, n: usize) -> f64 {
    (0..n).fold(x, |v, _| v.next_up())
}

/// Points of [lo, hi] at the fractions `fr` (endpoints included by the caller's choice).
fn points(x: Interval, fr: &[f64]) -> Vec<f64> {
    let mut v: Vec<f64> = fr
        .iter()
        .map(|&s| (x.lo() + s * (x.hi() - x.lo())).clamp(x.lo(), x.hi()))
        .collect();
    v.push(x.lo());
    v.push(x.hi());
    v
}

/// Asserts containment of f at the points and tightness against [ref_lo, ref_hi].
fn check(
    name: &str,
    enc: Interval,
    x: Interval,
    f: fn(f64) -> f64,
    fr: &[f64],
    reference: (f64, f64),
) {
    for p in points(x, fr) {
        let v = f(p);
        assert!(
            enc.contains(v),
            "{name}({x}) = {enc} misses {name}({p:e}) = {v:e}"
        );
    }
    let (lo, hi) = reference;
    assert!(
        enc.lo() >= down_n(lo, 2) && enc.hi() <= up_n(hi, 2),
        "{name}({x}) = {enc} is wider than [{lo:e}, {hi:e}] + 2 ulps"
    );
}

fn endpoint_hull(f: fn(f64) -> f64, x: Interval) -> (f64, f64) {
    let (a, b) = (f(x.lo()), f(x.hi()));
    (a.min(b), a.max(b))
}

/// Whether c + 2 k pi lies in [lo, hi] for some integer k, in plain f64 (random test
/// intervals are never within rounding distance of such a point).
fn holds_periodic_point(x: Interval, c: f64) -> bool {
    let two_pi = 2.0 * std::f64::consts::PI;
    let k = ((x.lo() - c) / two_pi).ceil();
    c + k * two_pi <= x.hi()
}

fn interval(c: f64, w: f64) -> Interval {
    Interval::new(c - w, c + w)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn exp_encloses_and_is_tight(c in -700.0..700.0f64, w in 0.0..10.0f64, fr in prop::collection::vec(0.0..1.0f64, 4)) {
        let x = interval(c, w);
        check("exp", x.exp(), x, core_math::exp, &fr, endpoint_hull(core_math::exp, x));
    }

    #[test]
    fn ln_encloses_and_is_tight(e in -300.0..300.0f64, w in 0.0..3.0f64, fr in prop::collection::vec(0.0..1.0f64, 4)) {
        let x = Interval::new(10f64.powf(e), 10f64.powf(e + w));
        let enc = x.ln().expect("positive argument");
        check("ln", enc, x, core_math::log, &fr, endpoint_hull(core_math::log, x));
    }

    #[test]
    fn tanh_atan_sinh_enclose_and_are_tight(c in -30.0..30.0f64, w in 0.0..5.0f64, fr in prop::collection::vec(0.0..1.0f64, 4)) {
        let x = interval(c, w);
        check("tanh", x.tanh(), x, core_math::tanh, &fr, endpoint_hull(core_math::tanh, x));
        check("atan", x.atan(), x, core_math::atan, &fr, endpoint_hull(core_math::atan, x));
        check("sinh", x.sinh(), x, core_math::sinh, &fr, endpoint_hull(core_math::sinh, x));
    }

    #[test]
    fn cosh_encloses_and_is_tight(c in -30.0..30.0f64, w in 0.0..5.0f64, fr in prop::collection::vec(0.0..1.0f64, 4)) {
        let x = interval(c, w);
        let (_, hi) = endpoint_hull(core_math::cosh, x);
        let lo = if x.contains(0.0) { 1.0 } else { endpoint_hull(core_math::cosh, x).0 };
        check("cosh", x.cosh(), x, core_math::cosh, &fr, (lo, hi));
    }

    #[test]
    fn sin_cos_enclose_and_are_tight(c in -1.0e6..1.0e6f64, w in 0.0..4.0f64, fr in prop::collection::vec(0.0..1.0f64, 6)) {
        let x = interval(c, w);
        let half_pi = std::f64::consts::FRAC_PI_2;
        let pi = std::f64::consts::PI;
        let range = |f: fn(f64) -> f64, max_at: f64, min_at: f64| {
            let (mut lo, mut hi) = endpoint_hull(f, x);
            if holds_periodic_point(x, max_at) { hi = 1.0; }
            if holds_periodic_point(x, min_at) { lo = -1.0; }
            (lo, hi)
        };
        check("sin", x.sin(), x, core_math::sin, &fr, range(core_math::sin, half_pi, -half_pi));
        check("cos", x.cos(), x, core_math::cos, &fr, range(core_math::cos, 0.0, pi));
    }

    #[test]
    fn tan_encloses_and_is_tight_away_from_poles(c in -1.0e4..1.0e4f64, w in 0.0..1.0f64, fr in prop::collection::vec(0.0..1.0f64, 4)) {
        let x = interval(c, w);
        let half_pi = std::f64::consts::FRAC_PI_2;
        let pole_inside = holds_periodic_point(x, half_pi) || holds_periodic_point(x, -half_pi);
        match x.tan() {
            None => prop_assert!(pole_inside, "tan({x}) refused without a pole"),
            Some(enc) => {
                prop_assert!(!pole_inside, "tan({x}) = {enc} despite a pole");
                check("tan", enc, x, core_math::tan, &fr, endpoint_hull(core_math::tan, x));
            }
        }
    }

    #[test]
    fn real_power_encloses_pow(b in 0.01..100.0f64, bw in 0.0..10.0f64, y in -5.0..5.0f64, yw in 0.0..1.0f64, s in 0.0..1.0f64, r in 0.0..1.0f64) {
        let base = Interval::new(b, b + bw);
        let ex = Interval::new(y, y + yw);
        let enc = base.pow(ex).expect("positive base");
        let (p, q) = (b + s * bw, y + r * yw);
        let v = core_math::pow(p.min(b + bw), q.min(y + yw));
        prop_assert!(enc.contains(v), "{base}^{ex} = {enc} misses {v:e}");
    }
}

#[test]
fn exact_points_stay_points() {
    let z = Interval::ZERO;
    assert_eq!(z.exp(), Interval::ONE);
    assert_eq!(Interval::ONE.ln(), Some(Interval::ZERO));
    for f in [
        Interval::sin,
        Interval::tanh,
        Interval::atan,
        Interval::sinh,
    ] {
        assert_eq!(f(z), z);
    }
    assert_eq!(z.tan(), Some(z));
    assert_eq!(z.cos(), Interval::ONE);
    assert_eq!(z.cosh(), Interval::ONE);
}

#[test]
fn inexact_points_are_one_ulp_wide_on_each_side() {
    // exp(1) = e is irrational, so the enclosure is [RN(e) - ulp, RN(e) + ulp].
    let e = Interval::ONE.exp();
    let r = std::f64::consts::E;
    assert_eq!((e.lo(), e.hi()), (r.next_down(), r.next_up()));
}

#[test]
fn infinite_endpoints() {
    assert_eq!(Interval::ENTIRE.tanh(), Interval::new(-1.0, 1.0));
    assert_eq!(
        Interval::new(f64::NEG_INFINITY, 0.0).exp(),
        Interval::new(0.0, 1.0)
    );
    let a = Interval::ENTIRE.atan();
    let half_pi_hi = 0.5 * PI_HI;
    assert_eq!((a.lo(), a.hi()), (-half_pi_hi, half_pi_hi));
    assert_eq!(Interval::ENTIRE.sin(), Interval::new(-1.0, 1.0));
    assert_eq!(Interval::ENTIRE.cos(), Interval::new(-1.0, 1.0));
    assert_eq!(Interval::ENTIRE.tan(), None);
    assert_eq!(Interval::ENTIRE.sinh(), Interval::ENTIRE);
    assert_eq!(Interval::ENTIRE.cosh(), Interval::new(1.0, f64::INFINITY));
    assert_eq!(
        Interval::new(1.0, f64::INFINITY).ln().map(|l| l.hi()),
        Some(f64::INFINITY)
    );
}

#[test]
fn pi_bounds_bracket_pi() {
    // PI_LO = 884279719003555 / 2^48 and pi = 3.14159265358979323846..., whose binary
    // expansion continues 0x1.921fb54442d18469898cc...: PI_LO is pi truncated, PI_HI the
    // next double.
    assert_eq!(PI_LO.to_bits(), 0x4009_21FB_5444_2D18);
    assert_eq!(PI_HI, PI_LO.next_up());
}

#[test]
fn sin_over_one_to_two_reaches_one() {
    // pi/2 = 1.5707... lies in [1, 2]; sin(1) = 0.8414... < sin(2) = 0.9092..., so the range
    // is [sin(1), 1].
    let s = Interval::new(1.0, 2.0).sin();
    assert_eq!(s.hi(), 1.0);
    let r = core_math::sin(1.0);
    assert_eq!(s.lo(), r.next_down());
}

#[test]
fn cos_over_three_to_three_and_a_half_reaches_minus_one() {
    // pi in [3, 3.5]; cos(3) = -0.98999..., cos(3.5) = -0.93646..., range [-1, cos(3.5)].
    let c = Interval::new(3.0, 3.5).cos();
    assert_eq!(c.lo(), -1.0);
    assert_eq!(c.hi(), core_math::cos(3.5).next_up());
}

#[test]
fn sin_without_extremum_maps_endpoints() {
    // [2, 4] lies between pi/2 and 3pi/2: sin decreases from 0.909 to -0.757.
    let s = Interval::new(2.0, 4.0).sin();
    assert_eq!(s.lo(), core_math::sin(4.0).next_down());
    assert_eq!(s.hi(), core_math::sin(2.0).next_up());
}

#[test]
fn tan_refuses_intervals_holding_a_pole() {
    assert_eq!(Interval::new(1.5, 1.6).tan(), None); // pi/2 = 1.5708
    assert_eq!(Interval::new(-4.8, -4.6).tan(), None); // -3pi/2 = -4.7124
    assert_eq!(Interval::new(0.0, 4.0).tan(), None); // wider than pi
    let t = Interval::new(-1.5, 1.5)
        .tan()
        .expect("no pole in [-1.5, 1.5]");
    assert!(t.lo() < -14.1 && t.hi() > 14.1); // tan(1.5) = 14.1014...
}

#[test]
fn huge_sin_arguments_give_the_full_range() {
    let x = Interval::new(1.0e300, 1.0e300);
    assert_eq!(x.sin(), Interval::new(-1.0, 1.0));
    assert_eq!(x.tan(), None);
}

#[test]
fn one_minus_tanh_squared_is_tight() {
    // 1 - tanh(x)^2 = sech(x)^2 on [-3, 2]: max 1 at x = 0, min sech(3)^2 at x = -3
    // (|tanh| is largest at the endpoint farther from 0). sech(3)^2 = 4 / (e^3 + e^-3)^2
    // = 0.009866037165440211...
    let x = Interval::new(-3.0, 2.0);
    let y = Interval::ONE - x.tanh().sqr();
    let sech3_sq = 0.009_866_037_165_440_211;
    assert_eq!(y.hi(), 1.0);
    assert!(y.lo() <= sech3_sq);
    // Tightness: tanh(3) carries 1 ulp (1.1e-16), squaring and subtracting from 1 a few
    // more; the loss is absolute, so 8 ulps of 1 bound it comfortably.
    assert!(y.lo() >= sech3_sq - 8.0 * f64::EPSILON, "{y}");
}

#[test]
fn ln_and_pow_domain_errors() {
    assert_eq!(Interval::new(0.0, 1.0).ln(), None);
    assert_eq!(Interval::new(-1.0, 1.0).ln(), None);
    assert_eq!(Interval::new(-2.0, -1.0).pow(Interval::point(0.5)), None);
    assert_eq!(Interval::new(0.0, 1.0).pow(Interval::new(-1.0, 1.0)), None);
    // A negative base with an integer exponent is fine: [-2, -1]^3 = [-8, -1].
    assert_eq!(
        Interval::new(-2.0, -1.0).pow(Interval::point(3.0)),
        Some(Interval::new(-8.0, -1.0))
    );
    // 0^y = 0 for y > 0: [0, 4]^0.5 = [0, 2] (2 up to the ulp of exp(0.5 ln 4)).
    let r = Interval::new(0.0, 4.0)
        .pow(Interval::point(0.5))
        .expect("defined");
    assert_eq!(r.lo(), 0.0);
    assert!(r.hi() >= 2.0 && r.hi() <= 2.0 + 8.0 * f64::EPSILON);
}

#[test]
fn large_integer_powers_keep_signs() {
    // (-1.5)^101 = -(1.5^101); [-1.5, 1]^100 = [0, 1.5^100]; [-1.5, -1]^-101 in
    // [-1, -(1.5^-101)].
    let k = |v: f64| Interval::point(v);
    let p = Interval::point(-1.5).pow(k(101.0)).expect("defined");
    let exact = -core_math::pow(1.5, 101.0);
    assert!(p.contains(exact) && p.hi() < 0.0);
    let q = Interval::new(-1.5, 1.0).pow(k(100.0)).expect("defined");
    assert_eq!(q.lo(), 0.0);
    assert!(q.contains(core_math::pow(1.5, 100.0)));
    let r = Interval::new(-1.5, -1.0).pow(k(-101.0)).expect("defined");
    assert!(r.contains(-1.0) && r.contains(-core_math::pow(1.5, -101.0)) && r.hi() < 0.0);
    assert_eq!(Interval::new(-1.0, 1.0).pow(k(-101.0)), None);
}

#[test]
fn every_function_widens_inexact_values_by_one_ulp() {
    // At x = 0.7 none of the values is exact (and none is clamped), so each enclosure is
    // exactly [RN(f(x)) - ulp, RN(f(x)) + ulp].
    let x = Interval::point(0.7);
    let cases: [(&str, Interval, f64); 10] = [
        ("exp", x.exp(), core_math::exp(0.7)),
        ("ln", x.ln().expect("positive"), core_math::log(0.7)),
        ("sin", x.sin(), core_math::sin(0.7)),
        ("cos", x.cos(), core_math::cos(0.7)),
        ("tan", x.tan().expect("no pole"), core_math::tan(0.7)),
        ("tanh", x.tanh(), core_math::tanh(0.7)),
        ("atan", x.atan(), core_math::atan(0.7)),
        ("sinh", x.sinh(), core_math::sinh(0.7)),
        ("cosh", x.cosh(), core_math::cosh(0.7)),
        (
            "pow",
            x.pow(Interval::point(0.5)).expect("positive"),
            core_math::pow(0.7, 0.5),
        ),
    ];
    for (name, enc, r) in cases {
        if name == "pow" {
            // exp(0.5 ln 0.7) carries the error of ln, the product and exp: a few ulps.
            assert!(
                enc.contains(r) && enc.width() <= 8.0 * f64::EPSILON,
                "{name}: {enc}"
            );
        } else {
            assert_eq!((enc.lo(), enc.hi()), (r.next_down(), r.next_up()), "{name}");
        }
    }
}

#[test]
fn extrema_just_inside_a_float_endpoint_are_found() {
    // The double FRAC_PI_2 lies below pi/2 and the double PI below pi, so pi/2 is in
    // [FRAC_PI_2, 2] and pi in [PI, 4]: the extrema must be included.
    use std::f64::consts::{FRAC_PI_2, PI};
    assert_eq!(Interval::new(FRAC_PI_2, 2.0).sin().hi(), 1.0);
    assert_eq!(Interval::new(PI, 4.0).cos().lo(), -1.0);
    assert_eq!(Interval::new(-2.0, -FRAC_PI_2).sin().lo(), -1.0);
    assert_eq!(Interval::new(FRAC_PI_2, 1.6).tan(), None);
    // Far out: [c - 1, c + 1] with c = fl(10^12 pi) holds 10^12 pi (they differ by about
    // 10^12 * 1.2e-16 = 1.2e-4), an even multiple of pi where cos = 1.
    let c = 1.0e12 * PI;
    assert_eq!(Interval::new(c - 1.0, c + 1.0).cos().hi(), 1.0);
}
