//! Directed rounding of single operations on f64, from round-to-nearest plus an exact error
//! term: TwoSum (Knuth) for addition, the FMA residual for multiplication, division and square
//! root. The residual is exact except when it underflows, so results whose magnitude is below
//! `TINY` are widened by one ulp unconditionally.

/// Below this magnitude an FMA residual may be inexact (2^-960 is far above the subnormal
/// range; the residual of a product p has magnitude <= ulp(p) / 2).
const TINY: f64 = 1.0e-288;

/// Error of a + b against the exact sum, with s = fl(a + b), both finite: exact (TwoSum).
fn two_sum_err(a: f64, b: f64, s: f64) -> f64 {
    let bp = s - a;
    let ap = s - bp;
    (a - ap) + (b - bp)
}

/// A lower bound of a + b.
pub fn add_down(a: f64, b: f64) -> f64 {
    let s = a + b;
    if !a.is_finite() || !b.is_finite() {
        return s;
    }
    if s.is_infinite() {
        return if s > 0.0 { f64::MAX } else { s };
    }
    if two_sum_err(a, b, s) < 0.0 {
        s.next_down()
    } else {
        s
    }
}

/// An upper bound of a + b.
pub fn add_up(a: f64, b: f64) -> f64 {
    let s = a + b;
    if !a.is_finite() || !b.is_finite() {
        return s;
    }
    if s.is_infinite() {
        return if s < 0.0 { -f64::MAX } else { s };
    }
    if two_sum_err(a, b, s) > 0.0 {
        s.next_up()
    } else {
        s
    }
}

/// A lower bound of a - b.
pub fn sub_down(a: f64, b: f64) -> f64 {
    add_down(a, -b)
}

/// An upper bound of a - b.
pub fn sub_up(a: f64, b: f64) -> f64 {
    add_up(a, -b)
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
    if p.abs() < TINY {
        return (p, 2);
    }
    let e = a.mul_add(b, -p);
    (p, sign(e))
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
    if q.abs() < TINY || q.abs() > 1.0e288 {
        return (q, 2);
    }
    // a - q b is exact; a/b - q = (a - q b) / b.
    let r = (-q).mul_add(b, a);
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

fn sqrt_dir(x: f64) -> (f64, i8) {
    let r = x.sqrt();
    if x == 0.0 || !x.is_finite() {
        return (r, 0);
    }
    if x < 1.0e-280 {
        return (r, 2);
    }
    (r, sign((-r).mul_add(r, x)))
}

/// A lower bound of sqrt(x), x >= 0.
pub fn sqrt_down(x: f64) -> f64 {
    let (r, d) = sqrt_dir(x.max(0.0));
    down_from(r, d).max(0.0)
}

/// An upper bound of sqrt(x), x >= 0.
pub fn sqrt_up(x: f64) -> f64 {
    let (r, d) = sqrt_dir(x.max(0.0));
    up_from(r, d)
}
