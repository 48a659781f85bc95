//! A small closed-interval type with outward rounding.
//!
//! Every operation returns an interval that contains the exact real result for every choice
//! of real numbers in the operands. Basic operations are rounded *exactly* in the outward
//! direction: the round-to-nearest result is corrected with an error-free transformation
//! (TwoSum for + and -, an FMA residual for *, / and sqrt), so a result that is exact in
//! floating point stays a point interval and an inexact one is widened by one ulp on the side
//! where the exact value lies. This needs only IEEE 754 binary64 round-to-nearest, which Rust
//! guarantees, and a correctly rounded `f64::mul_add` (Rust's documented semantics).
//!
//! Endpoints may be infinite; NaN endpoints never occur (constructors reject them and every
//! operation that could produce NaN is handled explicitly). An endpoint at infinity stands for
//! an unbounded value (the limit), so overflow widens to a half line: a lower endpoint is never
//! +inf (an overflowed lower bound is f64::MAX, the largest double below the exact value) and an
//! upper endpoint never -inf. Constructors map those to f64::MAX and -f64::MAX: the "point" +inf
//! (a value too large for f64) is the half line [f64::MAX, +inf].

mod elementary;
mod ops;
mod round;

pub use round::{add_down, add_up, div_down, div_up, mul_down, mul_up, sqrt_down, sqrt_up};

/// A closed interval [lo, hi] of real numbers, lo <= hi, endpoints possibly infinite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    lo: f64,
    hi: f64,
}

impl Interval {
    /// The whole real line.
    pub const ENTIRE: Interval = Interval {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };
    pub const ZERO: Interval = Interval { lo: 0.0, hi: 0.0 };
    pub const ONE: Interval = Interval { lo: 1.0, hi: 1.0 };

    /// [lo, hi]; a lower endpoint +inf becomes f64::MAX and an upper endpoint -inf becomes
    /// -f64::MAX (an unbounded value, see the module docs), so [inf, inf] is [MAX, inf].
    ///
    /// # Panics
    /// If either endpoint is NaN or lo > hi (a programming error, never user data).
    pub fn new(lo: f64, hi: f64) -> Interval {
        match Interval::try_new(lo, hi) {
            Some(i) => i,
            None => panic!("invalid interval [{lo}, {hi}]"),
        }
    }

    /// [lo, hi] as [`Interval::new`], or `None` when an endpoint is NaN or lo > hi.
    pub fn try_new(lo: f64, hi: f64) -> Option<Interval> {
        (lo <= hi).then(|| Interval {
            lo: lo.min(f64::MAX),
            hi: hi.max(-f64::MAX),
        })
    }

    /// The point interval [x, x]; [f64::MAX, +inf] for x = +inf and [-inf, -f64::MAX] for
    /// x = -inf (a value beyond the doubles, e.g. an overflowed slope bound).
    ///
    /// # Panics
    /// If x is NaN.
    pub fn point(x: f64) -> Interval {
        Interval::new(x, x)
    }

    /// The smallest interval holding both a and b (in any order).
    pub fn hull_of(a: f64, b: f64) -> Interval {
        Interval::new(a.min(b), a.max(b))
    }

    /// [-r, r] for r >= 0.
    pub fn symmetric(r: f64) -> Interval {
        Interval::new(-r, r)
    }

    pub fn lo(self) -> f64 {
        self.lo
    }
    pub fn hi(self) -> f64 {
        self.hi
    }

    /// A floating-point number inside the interval, near its centre (finite when possible).
    pub fn mid(self) -> f64 {
        match (self.lo.is_finite(), self.hi.is_finite()) {
            (true, true) => {
                let m = 0.5 * self.lo + 0.5 * self.hi;
                m.clamp(self.lo, self.hi)
            }
            (false, true) => self.hi.min(0.0) - 1.0_f64.max(self.hi.abs()),
            (true, false) => self.lo.max(0.0) + 1.0_f64.max(self.lo.abs()),
            (false, false) => 0.0,
        }
    }

    /// An upper bound of the radius (hi - lo) / 2.
    pub fn rad(self) -> f64 {
        let m = self.mid();
        sub_up(self.hi, m).max(sub_up(m, self.lo))
    }

    /// An upper bound of hi - lo.
    pub fn width(self) -> f64 {
        sub_up(self.hi, self.lo)
    }

    /// Magnitude: max |x| over the interval.
    pub fn mag(self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }

    /// Mignitude: min |x| over the interval.
    pub fn mig(self) -> f64 {
        if self.lo > 0.0 {
            self.lo
        } else if self.hi < 0.0 {
            -self.hi
        } else {
            0.0
        }
    }

    pub fn contains(self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// Whether `other` lies inside `self`.
    pub fn encloses(self, other: Interval) -> bool {
        self.lo <= other.lo && other.hi <= self.hi
    }

    pub fn is_point(self) -> bool {
        self.lo.to_bits() == self.hi.to_bits() || (self.lo == 0.0 && self.hi == 0.0)
    }

    pub fn is_finite(self) -> bool {
        self.lo.is_finite() && self.hi.is_finite()
    }

    /// Smallest interval holding both.
    pub fn hull(self, other: Interval) -> Interval {
        Interval {
            lo: self.lo.min(other.lo),
            hi: self.hi.max(other.hi),
        }
    }

    /// Intersection, `None` when disjoint.
    pub fn intersect(self, other: Interval) -> Option<Interval> {
        Interval::try_new(self.lo.max(other.lo), self.hi.min(other.hi))
    }

    /// {|x| : x in self}.
    pub fn abs(self) -> Interval {
        Interval {
            lo: self.mig(),
            hi: self.mag(),
        }
    }

    /// {x^2 : x in self}, tighter than self * self when self contains 0.
    pub fn sqr(self) -> Interval {
        let (a, b) = (self.mig(), self.mag());
        Interval {
            lo: mul_down(a, a),
            hi: mul_up(b, b),
        }
    }

    /// {max(x, y)}.
    pub fn max(self, other: Interval) -> Interval {
        Interval {
            lo: self.lo.max(other.lo),
            hi: self.hi.max(other.hi),
        }
    }

    /// {min(x, y)}.
    pub fn min(self, other: Interval) -> Interval {
        Interval {
            lo: self.lo.min(other.lo),
            hi: self.hi.min(other.hi),
        }
    }
}

pub use round::{sub_down, sub_up};

/// The larger of `a` and `b`, NaN when either is NaN. `f64::max` returns the other operand
/// when one is NaN, so a fold of bounds with it would let a NaN (a failed evaluation) pass as
/// the largest of the rest, or as 0 in `x.max(0.0)`; every fold of bounds that a verdict reads
/// uses this instead, so no change upstream can certify on a NaN.
pub fn max_nan(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

impl std::fmt::Display for Interval {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "[{:e}, {:e}]", self.lo, self.hi)
    }
}

#[cfg(test)]
mod tests;
