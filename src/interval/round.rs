//! Directed rounding of single operations on f64, from round-to-nearest plus an error term:
//! TwoSum (Knuth) for addition, the FMA residual for multiplication, division and square root.
//! Every finite result is the tightest double bound: the nearest-rounded value when that is
//! exact, otherwise its neighbour on the side where the exact value lies.
//!
//! Only the *sign* of a residual is used. An FMA returns the residual correctly rounded, so its
//! sign is right unless the exact residual is nonzero but at most 2^-1075 in magnitude (it then
//! rounds to zero and an inexact result would pass as exact, as `div_up(2^-1022, 3 2^-1022)`
//! once returned fl(1/3) < 1/3). A nonzero residual is an integer multiple of the grid of its
//! terms: writing doubles as x = M_x 2^(e_x) with integers |M_x| < 2^53, the residual of a
//! product x y is a multiple of 2^(e_x + e_y), and |x y| < 2^(e_x + e_y + 106). The grids:
//! - product p = fl(a b): ab - p is a multiple of 2^min(e_a + e_b, e_p);
//! - quotient q = fl(a / b): a - q b is a multiple of 2^min(e_a, e_q + e_b);
//! - square root r = fl(sqrt x): x - r^2 is a multiple of 2^min(e_x, 2 e_r).
//!
//! When the operand that sets the scale (|p|, |a| or x) is at least `SCALE_BELOW` = 2^-900,
//! every grid exponent above is at least -1007 (for instance |q b| >= |a| / 2 gives
//! e_q + e_b > -901 - 106), more than 60 binades above the underflow threshold. Below it, the
//! residual is computed from operands multiplied by the exact power of two `SCALE` = 2^600 (for
//! sqrt: x by 2^600, r by 2^300), which multiplies the residual by 2^600. Every grid exponent is
//! at least -1182 (the operands are nonzero doubles and the result did not round to 0), so the
//! scaled residual is at least 2^-582, and the scaled operands stay below 2^774, far from
//! overflow. A result that rounded to 0 (or overflowed) has a known direction without any
//! residual.

/// Below this magnitude of the result's scale, residuals are computed on scaled operands.
const SCALE_BELOW: f64 = f64::from_bits((1023 - 900) << 52); // 2^-900
/// The exact scale factor 2^600 for those residuals, and its square root 2^300.
const SCALE: f64 = f64::from_bits((1023 + 600) << 52);
const SCALE_SQRT: f64 = f64::from_bits((1023 + 300) << 52);

/// Error of a + b against the exact sum, with s = fl(a + b), both finite: exact (TwoSum, which
/// needs no FMA and is exact in the subnormal range too). `None` if an intermediate overflowed
/// (possible only next to f64::MAX); the caller then widens by one ulp.
fn two_sum_err(a: f64, b: f64, s: f64) -> Option<f64> {
    let bp = s - a;
    let ap = s - bp;
    let e = (a - ap) + (b - bp);
    e.is_finite().then_some(e)
}

/// The rounded sum and the sign of (exact - rounded), as `mul_dir`.
fn add_dir(a: f64, b: f64) -> (f64, i8) {
    let s = a + b;
    if !a.is_finite() || !b.is_finite() {
        // inf + finite = inf and inf + inf = inf are limits, exact as such; intervals never add
        // opposite infinities (a lower and an upper endpoint are never summed).
        return (s, 0);
    }
    if s.is_infinite() {
        return (s, if s > 0.0 { -1 } else { 1 });
    }
    match two_sum_err(a, b, s) {
        Some(e) => (s, sign(e)),
        None => (s, 2),
    }
}

/// A lower bound of a + b.
pub fn add_down(a: f64, b: f64) -> f64 {
    let (s, d) = add_dir(a, b);
    down_from(s, d)
}

/// An upper bound of a + b.
pub fn add_up(a: f64, b: f64) -> f64 {
    let (s, d) = add_dir(a, b);
    up_from(s, d)
}

/// A lower bound of a - b.
pub fn sub_down(a: f64, b: f64) -> f64 {
    add_down(a, -b)
}

/// An upper bound of a - b.
pub fn sub_up(a: f64, b: f64) -> f64 {
    add_up(a, -b)
}

/// The sign of the exact product a b of nonzero a, b.
fn product_sign(a: f64, b: f64) -> i8 {
    if (a < 0.0) == (b < 0.0) {
        1
    } else {
        -1
    }
}

/// The rounded product and the sign of (exact - rounded): -1, 0, 1, or 2 for "unknown".
fn mul_dir(a: f64, b: f64) -> (f64, i8) {
    if a == 0.0 || b == 0.0 {
        // 0 * inf is taken as 0: interval endpoints stand for limits of real numbers.
        return (0.0, 0);
    }
    let p = a * b;
    if !a.is_finite() || !b.is_finite() {
        return (p, 0);
    }
    if p.is_infinite() {
        return (p, if p > 0.0 { -1 } else { 1 });
    }
    if p == 0.0 {
        // Underflow to zero: the exact product is nonzero with the sign of a b.
        return (p, product_sign(a, b));
    }
    if p.abs() < SCALE_BELOW {
        // Scale the smaller factor (below 2^-450, since |a b| < 2^-900): exact, no overflow.
        let (x, y) = if a.abs() <= b.abs() { (a, b) } else { (b, a) };
        return (p, sign((x * SCALE).mul_add(y, -(p * SCALE))));
    }
    (p, sign(a.mul_add(b, -p)))
}

fn sign(e: f64) -> i8 {
    if e > 0.0 {
        1
    } else if e < 0.0 {
        -1
    } else {
        0
    }
}

/// Lower bound from a rounded value and the sign of (exact - rounded).
fn down_from(v: f64, dir: i8) -> f64 {
    match dir {
        0 | 1 => v,
        -1 if v.is_infinite() && v > 0.0 => f64::MAX,
        _ => v.next_down(),
    }
}

/// Upper bound from a rounded value and the sign of (exact - rounded).
fn up_from(v: f64, dir: i8) -> f64 {
    match dir {
        0 | -1 => v,
        1 if v.is_infinite() && v < 0.0 => -f64::MAX,
        _ => v.next_up(),
    }
}

/// Lower and upper bounds of a * b from one rounded product (0 * inf = 0).
pub fn mul_bounds(a: f64, b: f64) -> (f64, f64) {
    let (p, d) = mul_dir(a, b);
    (down_from(p, d), up_from(p, d))
}

/// A lower bound of a * b (0 * inf = 0).
pub fn mul_down(a: f64, b: f64) -> f64 {
    let (p, d) = mul_dir(a, b);
    down_from(p, d)
}

/// An upper bound of a * b (0 * inf = 0).
pub fn mul_up(a: f64, b: f64) -> f64 {
    let (p, d) = mul_dir(a, b);
    up_from(p, d)
}

/// The rounded quotient and the sign of (exact - rounded). b != 0.
fn div_dir(a: f64, b: f64) -> (f64, i8) {
    if a == 0.0 {
        return (0.0, 0);
    }
    let q = a / b;
    if !a.is_finite() || !b.is_finite() {
        // inf / finite = inf and finite / inf = 0 are limits, exact as such.
        return (q, 0);
    }
    if q.is_infinite() {
        return (q, if q > 0.0 { -1 } else { 1 });
    }
    if q == 0.0 {
        return (q, product_sign(a, b));
    }
    // a/b - q = (a - q b) / b, so the direction is sign(a - q b) sign(b).
    let r = if a.abs() < SCALE_BELOW {
        // |q| <= 2 |a| / |b| < 2^175 here, so q 2^600 stays finite.
        (-(q * SCALE)).mul_add(b, a * SCALE)
    } else {
        (-q).mul_add(b, a)
    };
    (q, sign(r) * sign(b))
}

/// A lower bound of a / b.
///
/// # Panics
/// If b == 0 (callers exclude zero divisors).
pub fn div_down(a: f64, b: f64) -> f64 {
    assert!(b != 0.0, "division by zero in div_down");
    let (q, d) = div_dir(a, b);
    down_from(q, d)
}

/// An upper bound of a / b.
///
/// # Panics
/// If b == 0 (callers exclude zero divisors).
pub fn div_up(a: f64, b: f64) -> f64 {
    assert!(b != 0.0, "division by zero in div_up");
    let (q, d) = div_dir(a, b);
    up_from(q, d)
}

/// The rounded square root of x >= 0 and the sign of (exact - rounded).
fn sqrt_dir(x: f64) -> (f64, i8) {
    let r = x.sqrt();
    if x == 0.0 || !x.is_finite() {
        return (r, 0);
    }
    // sqrt(x) - r has the sign of x - r^2.
    let e = if x < SCALE_BELOW {
        let rs = r * SCALE_SQRT;
        (-rs).mul_add(rs, x * SCALE)
    } else {
        (-r).mul_add(r, x)
    };
    (r, sign(e))
}

/// A lower bound of sqrt(x) for x >= 0 (a negative x is taken as 0); NaN stays NaN.
pub fn sqrt_down(x: f64) -> f64 {
    if x.is_nan() {
        return x;
    }
    let (r, d) = sqrt_dir(x.max(0.0));
    down_from(r, d).max(0.0)
}

/// An upper bound of sqrt(x) for x >= 0 (a negative x is taken as 0); NaN stays NaN.
pub fn sqrt_up(x: f64) -> f64 {
    if x.is_nan() {
        return x;
    }
    let (r, d) = sqrt_dir(x.max(0.0));
    up_from(r, d)
}
