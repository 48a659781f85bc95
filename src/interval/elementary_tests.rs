//! Tests of the interval elementary functions.
//!
//! The reference is independent of core-math, which the functions wrap: [`Bf`], intervals
//! of big integers times a power of two kept to about 256 bits, and the functions from their
//! Taylor (or atanh / arctan) series with a rigorous bound on the remainder, pi from Machin's
//! formula and ln 2 from 2 atanh(1/3). Each reference value is an interval at most about
//! 2^-240 relative wide around the exact value, so an enclosure that misses it misses the
//! exact value: a wrong core-math result would fail here. Two laws for every function and
//! random interval X:
//! - containment: f(X) holds the reference enclosure of f at sampled points of X (compared
//!   exactly, as rationals);
//! - tightness: f(X) lies inside the hull of the reference values, rounded to nearest, at
//!   the endpoints and at the extrema inside X, widened by 2 ulps (the implementation widens
//!   the correctly rounded value by 1).

use super::*;
use num_bigint::BigInt;
use num_traits::{One, Signed, ToPrimitive, Zero};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use std::sync::OnceLock;

fn config() -> Config {
    Config {
        cases: 400,
        rng_seed: RngSeed::Fixed(0x5ca1_ec37),
        failure_persistence: None,
        ..Config::default()
    }
}

/// Bits kept by [`Bf`] after each operation.
const P: u64 = 256;

fn floor_shr(v: &BigInt, s: u64) -> BigInt {
    if v.is_negative() {
        -(((-v) - 1u32) >> s) - 1u32
    } else {
        v >> s
    }
}

fn ceil_shr(v: &BigInt, s: u64) -> BigInt {
    -floor_shr(&-v, s)
}

/// floor(a / b) and ceil(a / b) for b > 0.
fn floor_div(a: &BigInt, b: &BigInt) -> BigInt {
    debug_assert!(b.is_positive());
    if a.is_negative() {
        -((-a + b - 1u32) / b)
    } else {
        a / b
    }
}

fn ceil_div(a: &BigInt, b: &BigInt) -> BigInt {
    -floor_div(&-a, b)
}

/// The exact value of a finite double as (m, e): x = m 2^e.
fn exact(x: f64) -> (BigInt, i64) {
    assert!(x.is_finite());
    let bits = x.to_bits();
    let ex = ((bits >> 52) & 0x7ff) as i64;
    let frac = bits & ((1u64 << 52) - 1);
    let (m, e) = if ex == 0 {
        (frac, -1074)
    } else {
        (frac | (1u64 << 52), ex - 1075)
    };
    let m = BigInt::from(m);
    (if x < 0.0 { -m } else { m }, e)
}

/// a 2^ea compared with b 2^eb, exactly.
fn cmp_scaled(a: &BigInt, ea: i64, b: &BigInt, eb: i64) -> std::cmp::Ordering {
    if ea >= eb {
        (a << (ea - eb) as u64).cmp(b)
    } else {
        a.cmp(&(b << (eb - ea) as u64))
    }
}

/// n 2^e rounded to the nearest double (ties to even), subnormals and overflow included.
fn nearest(n: &BigInt, e: i64) -> f64 {
    if n.is_zero() {
        return 0.0;
    }
    let neg = n.is_negative();
    let a = n.abs();
    let b = a.bits() as i64;
    // The quantum of the result: 53 significant bits, never below 2^-1074.
    let u = (e + b - 53).max(-1074);
    let mut q = if u <= e {
        &a << (e - u) as u64
    } else {
        let sh = (u - e) as u64;
        let q = &a >> sh;
        let r = &a - (&q << sh);
        let half = BigInt::one() << (sh - 1);
        if r > half || (r == half && (&q & BigInt::one()).is_one()) {
            q + 1u32
        } else {
            q
        }
    };
    let mut u = u;
    if q.bits() > 53 {
        q >>= 1u32;
        u += 1;
    }
    let q = q.to_u64().expect("53 bits");
    let v = if q < (1u64 << 52) {
        // Subnormal (u = -1074).
        f64::from_bits(q)
    } else {
        let biased = u + 52 + 1023;
        if biased >= 2047 {
            f64::INFINITY
        } else {
            f64::from_bits(((biased as u64) << 52) | (q - (1u64 << 52)))
        }
    };
    if neg {
        -v
    } else {
        v
    }
}

/// The closed interval [lo, hi] 2^e, lo <= hi integers, rounded outward to about P bits.
#[derive(Clone, Debug)]
struct Bf {
    lo: BigInt,
    hi: BigInt,
    e: i64,
}

impl Bf {
    fn new(lo: BigInt, hi: BigInt, e: i64) -> Bf {
        assert!(lo <= hi, "an empty reference interval");
        let bits = lo.bits().max(hi.bits());
        if bits > P + 8 {
            let s = bits - P;
            Bf {
                lo: floor_shr(&lo, s),
                hi: ceil_shr(&hi, s),
                e: e + s as i64,
            }
        } else {
            Bf { lo, hi, e }
        }
    }

    fn point(x: f64) -> Bf {
        let (m, e) = exact(x);
        Bf::new(m.clone(), m, e)
    }

    fn int(k: i64) -> Bf {
        Bf::new(BigInt::from(k), BigInt::from(k), 0)
    }

    /// [-2^e, 2^e]: a remainder bound.
    fn pm(e: i64) -> Bf {
        Bf::new(-BigInt::one(), BigInt::one(), e)
    }

    /// Both on the smaller exponent: (a.lo, a.hi, b.lo, b.hi, e), exact.
    fn align(&self, o: &Bf) -> (BigInt, BigInt, BigInt, BigInt, i64) {
        let e = self.e.min(o.e);
        let (sa, so) = ((self.e - e) as u64, (o.e - e) as u64);
        (&self.lo << sa, &self.hi << sa, &o.lo << so, &o.hi << so, e)
    }

    fn add(&self, o: &Bf) -> Bf {
        let (a, b, c, d, e) = self.align(o);
        Bf::new(a + c, b + d, e)
    }

    fn neg(&self) -> Bf {
        Bf::new(-&self.hi, -&self.lo, self.e)
    }

    fn sub(&self, o: &Bf) -> Bf {
        self.add(&o.neg())
    }

    fn mul(&self, o: &Bf) -> Bf {
        let p = [
            &self.lo * &o.lo,
            &self.lo * &o.hi,
            &self.hi * &o.lo,
            &self.hi * &o.hi,
        ];
        let lo = p.iter().min().expect("four").clone();
        let hi = p.iter().max().expect("four").clone();
        Bf::new(lo, hi, self.e + o.e)
    }

    fn sqr(&self) -> Bf {
        self.mul(self)
    }

    /// 1 / self, for an interval without 0.
    fn recip(&self) -> Bf {
        if self.hi.is_negative() {
            return self.neg().recip().neg();
        }
        assert!(self.lo.is_positive(), "1 / an interval holding 0");
        let s = 2 * P + self.hi.bits();
        let one = BigInt::one() << s;
        Bf::new(
            floor_div(&one, &self.hi),
            ceil_div(&one, &self.lo),
            -self.e - s as i64,
        )
    }

    fn div(&self, o: &Bf) -> Bf {
        self.mul(&o.recip())
    }

    /// self / k for an integer k > 0.
    fn div_int(&self, k: u64) -> Bf {
        let k = BigInt::from(k);
        // Enough bits that the quotient keeps P + 64 of them.
        let s = (P + 64 + k.bits()).saturating_sub(self.lo.bits().max(self.hi.bits()));
        Bf::new(
            floor_div(&(&self.lo << s), &k),
            ceil_div(&(&self.hi << s), &k),
            self.e - s as i64,
        )
    }

    /// self 2^k, exact.
    fn shl(&self, k: i64) -> Bf {
        Bf::new(self.lo.clone(), self.hi.clone(), self.e + k)
    }

    fn sqrt(&self) -> Bf {
        assert!(!self.lo.is_negative(), "sqrt of a negative reference");
        // Scale so that the radicand has at least 2P bits and an even exponent.
        let mut s = (2 * P + 2).saturating_sub(self.hi.bits()) as i64;
        if (self.e - s) % 2 != 0 {
            s += 1;
        }
        let (lo, hi) = (&self.lo << s as u64, &self.hi << s as u64);
        let r_lo = lo.sqrt();
        let mut r_hi = hi.sqrt();
        if &r_hi * &r_hi < hi {
            r_hi += 1u32;
        }
        Bf::new(r_lo, r_hi, (self.e - s) / 2)
    }

    /// An f64 near the interval (its lower end rounded to nearest), for choosing reductions.
    fn approx(&self) -> f64 {
        nearest(&self.lo, self.e)
    }

    /// The lower and upper ends rounded to nearest.
    fn near_lo(&self) -> f64 {
        nearest(&self.lo, self.e)
    }

    fn near_hi(&self) -> f64 {
        nearest(&self.hi, self.e)
    }

    /// The double nearest the exact value, where both ends round to it (the interval is
    /// about 2^-240 relative wide, so only a value within that of a rounding boundary, which
    /// the tests never meet, leaves it undecided).
    fn rounded(&self) -> f64 {
        let (a, b) = (self.near_lo(), self.near_hi());
        assert_eq!(a, b, "the reference cannot decide the rounding: {self:?}");
        a
    }

    /// Whether [lo, hi] (doubles, possibly infinite) holds this whole interval, exactly.
    fn inside(&self, lo: f64, hi: f64) -> bool {
        use std::cmp::Ordering::{Greater, Less};
        let lo_ok = lo == f64::NEG_INFINITY || {
            lo.is_finite() && {
                let (m, e) = exact(lo);
                cmp_scaled(&m, e, &self.lo, self.e) != Greater
            }
        };
        let hi_ok = hi == f64::INFINITY || {
            hi.is_finite() && {
                let (m, e) = exact(hi);
                cmp_scaled(&m, e, &self.hi, self.e) != Less
            }
        };
        lo_ok && hi_ok
    }

    fn powi(&self, k: u32) -> Bf {
        (0..k).fold(Bf::int(1), |acc, _| acc.mul(self))
    }
}

/// sum_{k < terms} (sign)^k z^(2k+1) / (2k+1): atanh (sign +1) or atan (sign -1) without the
/// remainder.
fn odd_series(z: &Bf, terms: u64, alternating: bool) -> Bf {
    let z2 = z.sqr();
    let mut power = z.clone();
    let mut sum = Bf::int(0);
    for k in 0..terms {
        let term = power.div_int(2 * k + 1);
        sum = if alternating && k % 2 == 1 {
            sum.sub(&term)
        } else {
            sum.add(&term)
        };
        power = power.mul(&z2);
    }
    sum
}

/// atanh(z) for |z| <= 1/3 + tiny: 100 terms; the remainder is at most
/// |z|^203 / (203 (1 - z^2)) < 3^-203 < 2^-320.
fn atanh(z: &Bf) -> Bf {
    assert!(z.approx().abs() <= 0.34);
    odd_series(z, 100, false).add(&Bf::pm(-320))
}

/// atan(t) for |t| <= 0.21: 100 terms of the alternating series, whose remainder is at most
/// the first omitted term, |t|^201 / 201 < 0.21^201 < 2^-450.
fn atan_small(t: &Bf) -> Bf {
    assert!(t.approx().abs() <= 0.21);
    odd_series(t, 100, true).add(&Bf::pm(-450))
}

fn ln2() -> &'static Bf {
    static LN2: OnceLock<Bf> = OnceLock::new();
    LN2.get_or_init(|| atanh(&Bf::int(1).div_int(3)).shl(1))
}

/// pi = 16 atan(1/5) - 4 atan(1/239) (Machin).
fn pi() -> &'static Bf {
    static PI: OnceLock<Bf> = OnceLock::new();
    PI.get_or_init(|| {
        let a = atan_small(&Bf::int(1).div_int(5)).shl(4);
        let b = atan_small(&Bf::int(1).div_int(239)).shl(2);
        a.sub(&b)
    })
}

/// exp(x): x = k ln 2 + r with |r| <= 0.35, exp(r) = exp(r / 2^10)^(2^10) by 24 Taylor terms
/// (remainder at most 2 |r / 2^10|^24 / 24! < 2^-330) and ten squarings.
fn exp_ref(x: &Bf) -> Bf {
    let k = (x.approx() / std::f64::consts::LN_2).round();
    let r = x.sub(&ln2().mul(&Bf::int(k as i64)));
    assert!(r.approx().abs() <= 0.36 && r.near_hi().abs() <= 0.36);
    let small = r.shl(-10);
    let mut term = Bf::int(1);
    let mut sum = Bf::int(1);
    for j in 1..24 {
        term = term.mul(&small).div_int(j);
        sum = sum.add(&term);
    }
    let mut v = sum.add(&Bf::pm(-330));
    for _ in 0..10 {
        v = v.sqr();
    }
    v.shl(k as i64)
}

fn exp(x: f64) -> Bf {
    exp_ref(&Bf::point(x))
}

/// ln(x), x > 0: x = m 2^E with m in [1/sqrt 2, sqrt 2], ln m = 2 atanh((m - 1) / (m + 1)).
fn ln(x: f64) -> Bf {
    assert!(x > 0.0 && x.is_finite());
    let (mant, e) = exact(x);
    let b = mant.bits() as i64;
    // m = mant 2^-(b-1) in [1, 2); halve it above sqrt 2.
    let mut big_e = e + b - 1;
    let mut m = Bf::new(mant.clone(), mant, -(b - 1));
    if m.approx() > std::f64::consts::SQRT_2 {
        m = m.shl(-1);
        big_e += 1;
    }
    let one = Bf::int(1);
    let z = m.sub(&one).div(&m.add(&one));
    atanh(&z).shl(1).add(&ln2().mul(&Bf::int(big_e)))
}

/// atan(x): the reciprocal beyond 1, then two halvings t -> t / (1 + sqrt(1 + t^2)) to
/// |t| <= tan(pi/16) < 0.2.
fn atan(x: f64) -> Bf {
    let t = Bf::point(x);
    let half_angle = |t: &Bf| t.div(&Bf::int(1).add(&Bf::int(1).add(&t.sqr()).sqrt()));
    let small = |t: &Bf| atan_small(&half_angle(&half_angle(t))).shl(2);
    if x.abs() <= 1.0 {
        small(&t)
    } else {
        let half_pi = pi().shl(-1);
        let inner = small(&t.recip());
        if x > 0.0 {
            half_pi.sub(&inner)
        } else {
            half_pi.neg().sub(&inner)
        }
    }
}

/// (sin x, cos x): x = k pi/2 + r with |r| <= 0.8, 45 Taylor terms of each (remainder at
/// most |r|^91 / 91! < 2^-330), then the quadrant k mod 4.
fn sin_cos(x: f64) -> (Bf, Bf) {
    let k = (x / std::f64::consts::FRAC_PI_2).round();
    let r = Bf::point(x).sub(&pi().shl(-1).mul(&Bf::int(k as i64)));
    assert!(r.approx().abs() <= 0.8);
    let r2 = r.sqr();
    let (mut s, mut c) = (Bf::int(0), Bf::int(0));
    let (mut ts, mut tc) = (r.clone(), Bf::int(1));
    for j in 0..45u64 {
        if j % 2 == 0 {
            s = s.add(&ts);
            c = c.add(&tc);
        } else {
            s = s.sub(&ts);
            c = c.sub(&tc);
        }
        ts = ts.mul(&r2).div_int((2 * j + 2) * (2 * j + 3));
        tc = tc.mul(&r2).div_int((2 * j + 1) * (2 * j + 2));
    }
    let (s, c) = (s.add(&Bf::pm(-330)), c.add(&Bf::pm(-330)));
    match (k as i64).rem_euclid(4) {
        0 => (s, c),
        1 => (c, s.neg()),
        2 => (s.neg(), c.neg()),
        _ => (c.neg(), s),
    }
}

fn sin(x: f64) -> Bf {
    sin_cos(x).0
}

fn cos(x: f64) -> Bf {
    sin_cos(x).1
}

fn tan(x: f64) -> Bf {
    let (s, c) = sin_cos(x);
    s.div(&c)
}

fn sinh(x: f64) -> Bf {
    let e = exp(x);
    e.sub(&e.recip()).shl(-1)
}

fn cosh(x: f64) -> Bf {
    let e = exp(x);
    e.add(&e.recip()).shl(-1)
}

fn tanh(x: f64) -> Bf {
    let e2 = exp(x).sqr();
    let one = Bf::int(1);
    e2.sub(&one).div(&e2.add(&one))
}

/// x^y = exp(y ln x) for x > 0.
fn pow(x: f64, y: f64) -> Bf {
    exp_ref(&ln(x).mul(&Bf::point(y)))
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

/// Asserts containment of the reference f at the points and tightness against
/// [ref_lo, ref_hi].
fn check(
    name: &str,
    enc: Interval,
    x: Interval,
    f: fn(f64) -> Bf,
    fr: &[f64],
    reference: (f64, f64),
) {
    for p in points(x, fr) {
        let v = f(p);
        assert!(
            v.inside(enc.lo(), enc.hi()),
            "{name}({x}) = {enc} misses {name}({p:e}) = [{:e}, {:e}]",
            v.near_lo(),
            v.near_hi()
        );
    }
    let (lo, hi) = reference;
    assert!(
        enc.lo() >= down_n(lo, 2) && enc.hi() <= up_n(hi, 2),
        "{name}({x}) = {enc} is wider than [{lo:e}, {hi:e}] + 2 ulps"
    );
}

/// The hull of the reference at the endpoints, each end rounded to nearest.
fn endpoint_hull(f: fn(f64) -> Bf, x: Interval) -> (f64, f64) {
    let (a, b) = (f(x.lo()), f(x.hi()));
    (a.near_lo().min(b.near_lo()), a.near_hi().max(b.near_hi()))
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

/// The reference itself against values known independently of it: pi and ln 2 to 30
/// digits, e, sqrt 2 by squaring, and identities (sin^2 + cos^2 = 1, cosh^2 - sinh^2 = 1,
/// exp(ln x) = x, tan(atan x) = x) at points where they are not trivial.
#[test]
fn the_reference_agrees_with_known_constants_and_identities() {
    // pi = 3.14159265358979323846264338327950288..., ln 2 = 0.693147180559945309417232121458...
    let close = |v: &Bf, digits: &str| {
        let want = Bf::point(digits.parse::<f64>().unwrap());
        let d = v.sub(&want);
        d.near_hi().abs().max(d.near_lo().abs())
    };
    assert_eq!(pi().rounded(), std::f64::consts::PI);
    assert_eq!(ln2().rounded(), std::f64::consts::LN_2);
    assert!(close(pi(), "3.14159265358979323846264338327950288") < 5e-16);
    assert_eq!(exp(1.0).rounded(), std::f64::consts::E);
    assert_eq!(Bf::int(2).sqrt().rounded(), std::f64::consts::SQRT_2);
    // pi's enclosure is narrow: its width is below 2^-240.
    let w = pi().sub(pi());
    assert!(w.near_hi() < 2f64.powi(-240), "{}", w.near_hi());
    let mut checked = 0;
    for &x in &[0.3, -1.7, 2.5, 10.0, -123.456, 1.0e5 + 0.25] {
        let (s, c) = sin_cos(x);
        let one = s.sqr().add(&c.sqr()).sub(&Bf::int(1));
        assert!(
            one.near_lo().abs() < 1e-60 && one.near_hi().abs() < 1e-60,
            "{x}"
        );
        let (sh, ch) = (sinh(x.clamp(-30.0, 30.0)), cosh(x.clamp(-30.0, 30.0)));
        let one = ch.sqr().sub(&sh.sqr()).sub(&Bf::int(1));
        assert!(
            one.near_lo().abs() < 1e-30 && one.near_hi().abs() < 1e-30,
            "{x}"
        );
        if x > 0.0 {
            let back = exp_ref(&ln(x)).sub(&Bf::point(x));
            assert!(back.near_hi().abs() < 1e-60 * x, "{x}");
        }
        if x.abs() <= 10.0 {
            // tan at the double nearest atan x: off by tan' = 1 + x^2 times half an ulp of
            // atan x (|atan x| < 1.6, so at most 2^-52), plus the rounding of x itself.
            let a = atan(x).rounded();
            let t = tan(a).rounded();
            let tol = (1.0 + x * x) * f64::EPSILON + 2.0 * f64::EPSILON * x.abs();
            assert!((t - x).abs() <= tol, "{x}: tan(atan x) = {t}");
        }
        checked += 1;
    }
    assert_eq!(checked, 6);
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn exp_encloses_and_is_tight(c in -700.0..700.0f64, w in 0.0..10.0f64, fr in prop::collection::vec(0.0..1.0f64, 4)) {
        let x = interval(c, w);
        check("exp", x.exp(), x, exp, &fr, endpoint_hull(exp, x));
    }

    #[test]
    fn ln_encloses_and_is_tight(e in -300.0..300.0f64, w in 0.0..3.0f64, fr in prop::collection::vec(0.0..1.0f64, 4)) {
        let x = Interval::new(10f64.powf(e), 10f64.powf(e + w));
        let enc = x.ln().expect("positive argument");
        check("ln", enc, x, ln, &fr, endpoint_hull(ln, x));
    }

    #[test]
    fn tanh_atan_sinh_enclose_and_are_tight(c in -30.0..30.0f64, w in 0.0..5.0f64, fr in prop::collection::vec(0.0..1.0f64, 4)) {
        let x = interval(c, w);
        check("tanh", x.tanh(), x, tanh, &fr, endpoint_hull(tanh, x));
        check("atan", x.atan(), x, atan, &fr, endpoint_hull(atan, x));
        check("sinh", x.sinh(), x, sinh, &fr, endpoint_hull(sinh, x));
    }

    #[test]
    fn cosh_encloses_and_is_tight(c in -30.0..30.0f64, w in 0.0..5.0f64, fr in prop::collection::vec(0.0..1.0f64, 4)) {
        let x = interval(c, w);
        let (_, hi) = endpoint_hull(cosh, x);
        let lo = if x.contains(0.0) { 1.0 } else { endpoint_hull(cosh, x).0 };
        check("cosh", x.cosh(), x, cosh, &fr, (lo, hi));
    }

    #[test]
    fn sin_cos_enclose_and_are_tight(c in -1.0e6..1.0e6f64, w in 0.0..4.0f64, fr in prop::collection::vec(0.0..1.0f64, 6)) {
        let x = interval(c, w);
        let half_pi = std::f64::consts::FRAC_PI_2;
        let pi = std::f64::consts::PI;
        let range = |f: fn(f64) -> Bf, max_at: f64, min_at: f64| {
            let (mut lo, mut hi) = endpoint_hull(f, x);
            if holds_periodic_point(x, max_at) { hi = 1.0; }
            if holds_periodic_point(x, min_at) { lo = -1.0; }
            (lo, hi)
        };
        check("sin", x.sin(), x, sin, &fr, range(sin, half_pi, -half_pi));
        check("cos", x.cos(), x, cos, &fr, range(cos, 0.0, pi));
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
                check("tan", enc, x, tan, &fr, endpoint_hull(tan, x));
            }
        }
    }

    #[test]
    fn real_power_encloses_pow(b in 0.01..100.0f64, bw in 0.0..10.0f64, y in -5.0..5.0f64, yw in 0.0..1.0f64, s in 0.0..1.0f64, r in 0.0..1.0f64) {
        let base = Interval::new(b, b + bw);
        let ex = Interval::new(y, y + yw);
        let enc = base.pow(ex).expect("positive base");
        let (p, q) = (b + s * bw, y + r * yw);
        let v = pow(p.min(b + bw), q.min(y + yw));
        prop_assert!(v.inside(enc.lo(), enc.hi()), "{base}^{ex} = {enc} misses {:e}", v.near_lo());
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
    let r = sin(1.0).rounded();
    assert_eq!(s.lo(), r.next_down());
}

#[test]
fn cos_over_three_to_three_and_a_half_reaches_minus_one() {
    // pi in [3, 3.5]; cos(3) = -0.98999..., cos(3.5) = -0.93646..., range [-1, cos(3.5)].
    let c = Interval::new(3.0, 3.5).cos();
    assert_eq!(c.lo(), -1.0);
    assert_eq!(c.hi(), cos(3.5).rounded().next_up());
}

#[test]
fn sin_without_extremum_maps_endpoints() {
    // [2, 4] lies between pi/2 and 3pi/2: sin decreases from 0.909 to -0.757.
    let s = Interval::new(2.0, 4.0).sin();
    assert_eq!(s.lo(), sin(4.0).rounded().next_down());
    assert_eq!(s.hi(), sin(2.0).rounded().next_up());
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
    // 1.5^k = 3^k / 2^k exactly, and its reciprocal to 2^-250 relative.
    let p = Interval::point(-1.5).pow(k(101.0)).expect("defined");
    let power = Bf::point(1.5).powi(101);
    assert!(power.neg().inside(p.lo(), p.hi()) && p.hi() < 0.0);
    let q = Interval::new(-1.5, 1.0).pow(k(100.0)).expect("defined");
    assert_eq!(q.lo(), 0.0);
    assert!(Bf::point(1.5).powi(100).inside(q.lo(), q.hi()));
    let r = Interval::new(-1.5, -1.0).pow(k(-101.0)).expect("defined");
    assert!(r.contains(-1.0) && power.recip().neg().inside(r.lo(), r.hi()) && r.hi() < 0.0);
    assert_eq!(Interval::new(-1.0, 1.0).pow(k(-101.0)), None);
}

#[test]
fn every_function_widens_inexact_values_by_one_ulp() {
    // At x = 0.7 none of the values is exact (and none is clamped), so each enclosure is
    // exactly [RN(f(x)) - ulp, RN(f(x)) + ulp].
    let x = Interval::point(0.7);
    // RN(f(0.7)) from the independent reference.
    let cases: [(&str, Interval, Bf); 10] = [
        ("exp", x.exp(), exp(0.7)),
        ("ln", x.ln().expect("positive"), ln(0.7)),
        ("sin", x.sin(), sin(0.7)),
        ("cos", x.cos(), cos(0.7)),
        ("tan", x.tan().expect("no pole"), tan(0.7)),
        ("tanh", x.tanh(), tanh(0.7)),
        ("atan", x.atan(), atan(0.7)),
        ("sinh", x.sinh(), sinh(0.7)),
        ("cosh", x.cosh(), cosh(0.7)),
        (
            "pow",
            x.pow(Interval::point(0.5)).expect("positive"),
            pow(0.7, 0.5),
        ),
    ];
    for (name, enc, reference) in cases {
        if name == "pow" {
            // exp(0.5 ln 0.7) carries the error of ln, the product and exp: a few ulps.
            assert!(
                reference.inside(enc.lo(), enc.hi()) && enc.width() <= 8.0 * f64::EPSILON,
                "{name}: {enc}"
            );
        } else {
            let r = reference.rounded();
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
