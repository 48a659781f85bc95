//! Elementary functions on intervals: exp, ln, sin, cos, tan, tanh, atan, sinh, cosh and real
//! powers.
//!
//! Point values come from `core-math`, which is correctly rounded (round to nearest): the
//! exact value lies within half an ulp of the returned float, so one step outward with
//! `next_down` / `next_up` is a rigorous bound. The step is skipped only where the value is
//! known exactly (exp(0) = 1, ln(1) = 0, sin(0) = tan(0) = tanh(0) = atan(0) = sinh(0) = 0,
//! cos(0) = cosh(0) = 1); by Lindemann-Weierstrass these functions take no other exactly
//! representable value at a finite nonzero float argument, but widening is safe regardless.
//!
//! Monotone functions map endpoints; cosh has its minimum at 0; sin, cos and tan locate the
//! multiples of pi/2 with a two-sided enclosure [PI_LO, PI_HI] of pi and include an extremum
//! (or report a pole of tan) whenever it cannot be excluded. Results are clamped to the
//! mathematical range (|sin|, |cos|, |tanh| <= 1, |atan| <= pi/2, exp >= 0, cosh >= 1).

use super::round::{div_down, div_up, sub_down, sub_up};
use super::Interval;

/// The double just below pi (`std::f64::consts::PI` = 3.14159265358979311... < pi).
const PI_LO: f64 = std::f64::consts::PI;
/// The double just above pi: PI_LO + 2^-51.
const PI_HI: f64 = 3.141_592_653_589_793_6;

/// Beyond this magnitude sin and cos return [-1, 1] and tan reports a possible pole: the
/// enclosure of x / pi would be too coarse to place x between multiples of pi/2.
const HUGE_ARGUMENT: f64 = 1.0e15;

/// Exponents with at most this magnitude use repeated directed multiplication (`powi`);
/// larger integer exponents go through exp(k ln |x|).
const POWI_LIMIT: f64 = 64.0;

/// Lower and upper bounds of f(x) from the correctly rounded value `r = f(x)`: one ulp
/// outward, unless `exact` says the value is exactly `r`.
fn widen(r: f64, exact: bool) -> (f64, f64) {
    if exact {
        (r, r)
    } else {
        (r.next_down(), r.next_up())
    }
}

/// Bounds of a correctly rounded function at x, exact at x = 0 when `exact_at_zero`.
fn bounds(f: fn(f64) -> f64, x: f64, exact_at_zero: bool) -> (f64, f64) {
    widen(f(x), exact_at_zero && x == 0.0)
}

/// The interval [lo, hi] clamped into [min, max] (both bounds stay ordered because the
/// unclamped bounds enclose a value inside [min, max]).
fn clamped(lo: f64, hi: f64, min: f64, max: f64) -> Interval {
    let lo = lo.clamp(min, max);
    let hi = hi.clamp(min, max);
    Interval { lo, hi }
}

/// Integers k that may satisfy lo <= (k + shift) * pi <= hi, i.e. an enclosure of
/// [lo / pi - shift, hi / pi - shift] rounded outward to integers. shift is 0 or 1/2.
/// Requires finite |lo|, |hi| <= HUGE_ARGUMENT.
fn pi_multiples(lo: f64, hi: f64, shift: f64) -> (i64, i64) {
    // x / pi is bounded below by x / PI_HI for x >= 0 and by x / PI_LO for x < 0.
    let q_lo = if lo >= 0.0 {
        div_down(lo, PI_HI)
    } else {
        div_down(lo, PI_LO)
    };
    let q_hi = if hi >= 0.0 {
        div_up(hi, PI_LO)
    } else {
        div_up(hi, PI_HI)
    };
    let k_lo = sub_down(q_lo, shift).ceil();
    let k_hi = sub_up(q_hi, shift).floor();
    // |k| < 1e15 / pi + 1 fits i64 exactly.
    (k_lo as i64, k_hi as i64)
}

/// Whether the interval is too wide or too far out to place relative to multiples of pi.
fn beyond_periodic_reach(x: Interval, period: f64) -> bool {
    !x.is_finite() || x.mag() > HUGE_ARGUMENT || sub_up(x.hi, x.lo) >= period
}

/// Range of a function with extrema +1 at even k and -1 at odd k (k in `ks`), given the
/// endpoint bounds.
fn periodic_range(x: Interval, f: fn(f64) -> f64, exact_at_zero: bool, ks: (i64, i64)) -> Interval {
    let (a_lo, a_hi) = bounds(f, x.lo, exact_at_zero);
    let (b_lo, b_hi) = bounds(f, x.hi, exact_at_zero);
    let mut lo = a_lo.min(b_lo);
    let mut hi = a_hi.max(b_hi);
    for k in ks.0..=ks.1 {
        if k.rem_euclid(2) == 0 {
            hi = 1.0;
        } else {
            lo = -1.0;
        }
    }
    clamped(lo, hi, -1.0, 1.0)
}

impl Interval {
    /// {e^x : x in self}; exp([-inf, 0]) = [0, 1].
    pub fn exp(self) -> Interval {
        let (lo, _) = bounds(core_math::exp, self.lo, true);
        let (_, hi) = bounds(core_math::exp, self.hi, true);
        clamped(lo, hi, 0.0, f64::INFINITY)
    }

    /// {ln x : x in self}; `None` when self reaches 0 or below.
    pub fn ln(self) -> Option<Interval> {
        if self.lo <= 0.0 {
            return None;
        }
        let exact = |x: f64| x.to_bits() == 1f64.to_bits();
        let (lo, _) = widen(core_math::log(self.lo), exact(self.lo));
        let (_, hi) = widen(core_math::log(self.hi), exact(self.hi));
        Some(Interval { lo, hi })
    }

    /// {sin x : x in self}. Contains 1 whenever pi/2 + 2k pi may lie in self and -1 whenever
    /// -pi/2 + 2k pi may; [-1, 1] for width >= 2 pi, infinite or huge (> 1e15) arguments.
    pub fn sin(self) -> Interval {
        if beyond_periodic_reach(self, 2.0 * PI_LO) {
            return Interval::new(-1.0, 1.0);
        }
        // Extrema of sin at (k + 1/2) pi with value (-1)^k.
        let ks = pi_multiples(self.lo, self.hi, 0.5);
        periodic_range(self, core_math::sin, true, ks)
    }

    /// {cos x : x in self}. Contains 1 whenever 2k pi may lie in self and -1 whenever
    /// (2k + 1) pi may; [-1, 1] for width >= 2 pi, infinite or huge (> 1e15) arguments.
    pub fn cos(self) -> Interval {
        if beyond_periodic_reach(self, 2.0 * PI_LO) {
            return Interval::new(-1.0, 1.0);
        }
        // Extrema of cos at k pi with value (-1)^k; cos(0) = 1 is exact.
        let ks = pi_multiples(self.lo, self.hi, 0.0);
        periodic_range(self, core_math::cos, true, ks)
    }

    /// {tan x : x in self}; `None` when a pole (k + 1/2) pi may lie in self (also for
    /// width >= pi, infinite or huge arguments).
    pub fn tan(self) -> Option<Interval> {
        if beyond_periodic_reach(self, PI_LO) {
            return None;
        }
        let (k_lo, k_hi) = pi_multiples(self.lo, self.hi, 0.5);
        if k_lo <= k_hi {
            return None;
        }
        // No pole inside: tan is increasing on self.
        let (lo, _) = bounds(core_math::tan, self.lo, true);
        let (_, hi) = bounds(core_math::tan, self.hi, true);
        Some(Interval { lo, hi })
    }

    /// {tanh x : x in self}, within [-1, 1]; tanh([-inf, inf]) = [-1, 1].
    pub fn tanh(self) -> Interval {
        let (lo, _) = bounds(core_math::tanh, self.lo, true);
        let (_, hi) = bounds(core_math::tanh, self.hi, true);
        clamped(lo, hi, -1.0, 1.0)
    }

    /// {atan x : x in self}, within [-PI_HI / 2, PI_HI / 2] (an outer bound of
    /// [-pi/2, pi/2]).
    pub fn atan(self) -> Interval {
        let (lo, _) = bounds(core_math::atan, self.lo, true);
        let (_, hi) = bounds(core_math::atan, self.hi, true);
        let half_pi_hi = 0.5 * PI_HI;
        clamped(lo, hi, -half_pi_hi, half_pi_hi)
    }

    /// {sinh x : x in self}.
    pub fn sinh(self) -> Interval {
        let (lo, _) = bounds(core_math::sinh, self.lo, true);
        let (_, hi) = bounds(core_math::sinh, self.hi, true);
        Interval { lo, hi }
    }

    /// {cosh x : x in self}, at least 1; the minimum 1 is attained at 0.
    pub fn cosh(self) -> Interval {
        let (a_lo, a_hi) = bounds(core_math::cosh, self.lo, true);
        let (b_lo, b_hi) = bounds(core_math::cosh, self.hi, true);
        let (lo, hi) = if self.contains(0.0) {
            (1.0, a_hi.max(b_hi))
        } else if self.hi < 0.0 {
            (b_lo, a_hi)
        } else {
            (a_lo, b_hi)
        };
        clamped(lo, hi, 1.0, f64::INFINITY)
    }

    /// {x^y : x in self, y in y}.
    ///
    /// A point integer exponent k uses `powi` (any sign of base; `None` for k < 0 when self
    /// contains 0); otherwise the base must be >= 0: x^y = exp(y ln x) for x > 0, and 0^y = 0
    /// for y > 0. `None` when a negative base meets a non-integer exponent, or when 0 meets an
    /// exponent that may be <= 0.
    pub fn pow(self, y: Interval) -> Option<Interval> {
        if y.is_point() && y.lo.fract() == 0.0 {
            return self.pow_int(y.lo);
        }
        if self.lo > 0.0 {
            return Some((y * self.ln()?).exp());
        }
        if self.lo == 0.0 && y.lo > 0.0 {
            // 0^y = 0 and x^y is increasing in x for y > 0.
            if self.hi == 0.0 {
                return Some(Interval::ZERO);
            }
            let top = Interval::point(self.hi).pow(y)?;
            return Some(Interval {
                lo: 0.0,
                hi: top.hi,
            });
        }
        None
    }

    /// x^k for an integer-valued k: `powi` for |k| <= 64, exp(k ln |x|) with the sign of
    /// x^k beyond (x^k is monotone on each side of 0).
    fn pow_int(self, k: f64) -> Option<Interval> {
        if k.abs() <= POWI_LIMIT {
            // |k| <= 64 converts exactly.
            return self.powi(k as i32);
        }
        let kk = Interval::point(k);
        // |x|^k for one nonnegative endpoint value.
        let abs_pow = |v: f64| -> Option<Interval> {
            if v == 0.0 {
                return (k > 0.0).then_some(Interval::ZERO);
            }
            Some((kk * Interval::point(v).ln()?).exp())
        };
        let even = (k * 0.5).fract() == 0.0;
        if even {
            let (m, g) = (self.mig(), self.mag());
            let (pm, pg) = (abs_pow(m)?, abs_pow(g)?);
            return Some(pm.hull(pg));
        }
        // Odd k: x^k = sign(x) |x|^k, monotone on each side of 0; a negative odd k with 0
        // inside fails through abs_pow(0).
        let at = |v: f64| -> Option<Interval> {
            let p = abs_pow(v.abs())?;
            Some(if v < 0.0 { -p } else { p })
        };
        let (a, b) = (at(self.lo)?, at(self.hi)?);
        if self.contains(0.0) && k < 0.0 {
            return None;
        }
        Some(a.hull(b))
    }
}

#[cfg(test)]
#[path = "elementary_tests.rs"]
mod elementary_tests;
