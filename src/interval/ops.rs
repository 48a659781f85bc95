//! Arithmetic operators on intervals.

use super::round::{
    add_down, add_up, div_down, div_up, mul_bounds, mul_down, mul_up, sqrt_down, sqrt_up,
};
use super::Interval;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

impl Neg for Interval {
    type Output = Interval;
    fn neg(self) -> Interval {
        Interval {
            lo: -self.hi,
            hi: -self.lo,
        }
    }
}

impl Add for Interval {
    type Output = Interval;
    fn add(self, o: Interval) -> Interval {
        Interval {
            lo: add_down(self.lo, o.lo),
            hi: add_up(self.hi, o.hi),
        }
    }
}

impl Sub for Interval {
    type Output = Interval;
    fn sub(self, o: Interval) -> Interval {
        self + (-o)
    }
}

impl Mul for Interval {
    type Output = Interval;
    /// Product by sign cases: at most two endpoint products (four when both operands
    /// straddle zero), each rounded both ways from a single FMA residual.
    fn mul(self, o: Interval) -> Interval {
        let (a, b, c, d) = (self.lo, self.hi, o.lo, o.hi);
        let lo_of = |x: f64, y: f64| mul_down(x, y);
        let hi_of = |x: f64, y: f64| mul_up(x, y);
        if self.is_point() && o.is_point() {
            let (lo, hi) = mul_bounds(a, c);
            return Interval { lo, hi };
        }
        let (lo, hi) = if a >= 0.0 {
            if c >= 0.0 {
                (lo_of(a, c), hi_of(b, d))
            } else if d <= 0.0 {
                (lo_of(b, c), hi_of(a, d))
            } else {
                (lo_of(b, c), hi_of(b, d))
            }
        } else if b <= 0.0 {
            if c >= 0.0 {
                (lo_of(a, d), hi_of(b, c))
            } else if d <= 0.0 {
                (lo_of(b, d), hi_of(a, c))
            } else {
                (lo_of(a, d), hi_of(a, c))
            }
        } else if c >= 0.0 {
            (lo_of(a, d), hi_of(b, d))
        } else if d <= 0.0 {
            (lo_of(b, c), hi_of(a, c))
        } else {
            (lo_of(a, d).min(lo_of(b, c)), hi_of(a, c).max(hi_of(b, d)))
        };
        Interval { lo, hi }
    }
}

impl Div for Interval {
    type Output = Interval;
    /// Division; a divisor containing 0 gives the whole line (or a half line when the
    /// divisor touches 0 only at an endpoint and the dividend has one sign).
    fn div(self, o: Interval) -> Interval {
        let (a1, a2, b1, b2) = (self.lo, self.hi, o.lo, o.hi);
        if b1 > 0.0 {
            if a1 >= 0.0 {
                Interval::new(div_down(a1, b2), div_up(a2, b1))
            } else if a2 <= 0.0 {
                Interval::new(div_down(a1, b1), div_up(a2, b2))
            } else {
                Interval::new(div_down(a1, b1), div_up(a2, b1))
            }
        } else if b2 < 0.0 {
            if a1 >= 0.0 {
                Interval::new(div_down(a2, b2), div_up(a1, b1))
            } else if a2 <= 0.0 {
                Interval::new(div_down(a2, b1), div_up(a1, b2))
            } else {
                Interval::new(div_down(a2, b2), div_up(a1, b2))
            }
        } else if a1 == 0.0 && a2 == 0.0 && !(b1 == 0.0 && b2 == 0.0) {
            Interval::ZERO
        } else {
            Interval::ENTIRE
        }
    }
}

macro_rules! scalar_ops {
    ($($tr:ident $f:ident),*) => {$(
        impl $tr<f64> for Interval {
            type Output = Interval;
            fn $f(self, o: f64) -> Interval { self.$f(Interval::point(o)) }
        }
        impl $tr<Interval> for f64 {
            type Output = Interval;
            fn $f(self, o: Interval) -> Interval { Interval::point(self).$f(o) }
        }
    )*};
}
scalar_ops!(Add add, Sub sub, Mul mul, Div div);

impl AddAssign for Interval {
    fn add_assign(&mut self, o: Interval) {
        *self = *self + o;
    }
}
impl SubAssign for Interval {
    fn sub_assign(&mut self, o: Interval) {
        *self = *self - o;
    }
}
impl MulAssign for Interval {
    fn mul_assign(&mut self, o: Interval) {
        *self = *self * o;
    }
}

impl std::iter::Sum for Interval {
    fn sum<I: Iterator<Item = Interval>>(iter: I) -> Interval {
        iter.fold(Interval::ZERO, |a, b| a + b)
    }
}

impl Interval {
    /// {sqrt(x) : x in self, x >= 0}; `None` when self lies entirely below 0.
    pub fn sqrt(self) -> Option<Interval> {
        if self.hi < 0.0 {
            return None;
        }
        Some(Interval::new(sqrt_down(self.lo.max(0.0)), sqrt_up(self.hi)))
    }

    /// {x^k} for an integer k; `None` for a negative k when self contains 0.
    pub fn powi(self, k: i32) -> Option<Interval> {
        if k == 0 {
            return Some(Interval::ONE);
        }
        if k < 0 {
            if self.contains(0.0) {
                return None;
            }
            return Interval::ONE.div(self).powi(-k);
        }
        // Exponentiation by squaring keeps the result tight only for monotone pieces, so use
        // the endpoint form: x^k is monotone on each side of 0.
        let odd = k % 2 == 1;
        let pd = |x: f64| pow_bound(x, k as u32, false);
        let pu = |x: f64| pow_bound(x, k as u32, true);
        Some(if odd {
            Interval::new(pd(self.lo), pu(self.hi))
        } else {
            let (m, g) = (self.mig(), self.mag());
            Interval::new(pd(m), pu(g))
        })
    }

    /// Scale by 2^k exactly (no rounding unless it overflows or underflows, and then outward).
    /// Steps of at most 2^±1000, each an exact double, so 2^k itself never over- or underflows
    /// (a factor 2^-1100 read as 0 would collapse the interval to 0).
    pub fn scale_pow2(self, k: i32) -> Interval {
        let mut out = self;
        // Beyond 2^±4200 every nonzero finite endpoint has over- or underflowed already (the
        // doubles span 2^-1074 to 2^1024), so larger |k| give the same interval.
        let mut left = k.clamp(-4200, 4200);
        while left != 0 {
            let step = left.clamp(-1000, 1000);
            out *= Interval::point(2f64.powi(step));
            left -= step;
        }
        out
    }
}

/// A lower (`up = false`) or upper bound of x^k, k >= 1, by repeated directed multiplication.
/// Signs: for odd k the sign of x is kept; for even k the caller passes |x|.
fn pow_bound(x: f64, k: u32, up: bool) -> f64 {
    if x < 0.0 {
        // Odd k here: x^k = -(|x|^k).
        return -pow_bound(-x, k, !up);
    }
    let mut acc = 1.0;
    for _ in 0..k {
        acc = if up { mul_up(acc, x) } else { mul_down(acc, x) };
    }
    acc
}
