//! Enclosures far out on one variable, where plain interval evaluation cancels infinities.
//!
//! On a box where one variable v satisfies v = s / w with s = +-1 and w in W = [w_lo, w_hi],
//! 0 <= w_lo <= w_hi (so |v| >= 1 / w_hi, and w_lo = 0 is the tail |v| up to infinity), every
//! subexpression is enclosed as a pair (k, F): value = w^-k * f with f in F, for every w in W
//! (k a dyadic number, so every exponent below is exact). The variable is (1, [s]), a
//! constant c is (0, [c]), and
//!
//! ```text
//! (ka, Fa) + (kb, Fb) = (ka, Fa + W^(ka - kb) Fb)     ka >= kb
//! (ka, Fa) * (kb, Fb) = (ka + kb, Fa Fb)
//! (ka, Fa) / (kb, Fb) = (ka - kb, Fa / Fb)            0 not in Fb
//! sqrt(k, F) = (k/2, sqrt F),  (k, F)^n = (k n, F^n),  |(k, F)| = (k, |F|)
//! ```
//!
//! and other functions act on the plain enclosure W^-k F. Powers of w stay symbolic, so
//! (1 + |v|) - v = (1, 1 + W) - (1, 1) = (1, [0, w_hi]) keeps its order: on the tail
//! d/dx x/(1 + |x|) encloses to [0, w_hi^2], where plain evaluation gives [-inf, inf]. Each
//! rule is an identity for every w in W followed by interval enclosures, so the result is as
//! rigorous as plain interval evaluation, and the two may be intersected.

use super::eval::{enclose_bin, enclose_call, fail, sign, var_enclosure, EvalError, PI_HI};
use super::{BinOp, Func, Node, Var};
use crate::interval::{add_down, add_up, div_down, div_up, mul_down, mul_up, Interval};

/// value = w^-k * f, f in `f`, for every w in W.
#[derive(Clone, Copy, Debug)]
struct Pair {
    k: f64,
    f: Interval,
}

/// The far-out variable and the box of the others.
pub(super) struct Tail<'a> {
    /// The variable written s / w.
    pub var: Var,
    /// s = +-1.
    pub sign: f64,
    /// W: 0 <= lo <= hi, finite.
    pub w: Interval,
    /// The plain enclosure of each variable by slot (the far-out one included, unused).
    pub env: &'a [Interval],
}

/// The enclosure of the expression over the box, and whether it is proven to grow without
/// bound as w -> 0 (only when W reaches 0): +1 towards +inf, -1 towards -inf, 0 unknown.
pub(super) struct TailEncl {
    pub value: Interval,
    pub diverges: i8,
}

impl Tail<'_> {
    /// Encloses `root` on the box.
    pub(super) fn enclose(&self, root: &Node) -> Result<TailEncl, EvalError> {
        let p = self.pair(root)?;
        let value = self.plain(p);
        let diverges = if self.w.lo() == 0.0 && p.k > 0.0 {
            if p.f.lo() > 0.0 {
                1
            } else if p.f.hi() < 0.0 {
                -1
            } else {
                0
            }
        } else {
            0
        };
        Ok(TailEncl { value, diverges })
    }

    /// W^d for a dyadic d (any sign): {w^d : w in W}, with w^d for d < 0 at w -> 0 = inf.
    fn w_pow(&self, d: f64) -> Interval {
        if d == 0.0 {
            return Interval::ONE;
        }
        let (lo, hi) = (self.w.lo(), self.w.hi());
        // Upper and lower bounds of a^|d| for a > 0.
        let up = |a: f64| pow_point(a, d.abs()).hi();
        let down = |a: f64| pow_point(a, d.abs()).lo();
        if d > 0.0 {
            let l = if lo == 0.0 { 0.0 } else { down(lo) };
            Interval::new(l, up(hi))
        } else {
            // w^-|d| = 1 / w^|d|, decreasing in w; an upper bound of w^|d| that underflows
            // to 0 leaves w^-|d| above every double.
            let top = up(hi);
            let l = if top > 0.0 {
                div_down(1.0, top)
            } else {
                f64::MAX
            };
            let h = if lo == 0.0 {
                f64::INFINITY
            } else {
                div_up(1.0, down(lo))
            };
            Interval::new(l, h)
        }
    }

    /// The plain enclosure W^-k F of a pair.
    fn plain(&self, p: Pair) -> Interval {
        if p.k == 0.0 {
            return p.f;
        }
        self.w_pow(-p.k) * p.f
    }

    fn num(v: Interval) -> Pair {
        Pair { k: 0.0, f: v }
    }

    /// The pair rescaled to order k >= p.k: (k, W^(k - p.k) F).
    fn lift(&self, p: Pair, k: f64) -> Option<Pair> {
        let d = exact_sub(k, p.k)?;
        Some(Pair {
            k,
            f: self.w_pow(d) * p.f,
        })
    }

    fn pair(&self, n: &Node) -> Result<Pair, EvalError> {
        Ok(match n {
            Node::Num(v) => Self::num(Interval::point(*v)),
            Node::Lit(l) => Self::num(Interval::new(l.lo, l.hi)),
            Node::Pi => Self::num(Interval::new(std::f64::consts::PI, PI_HI)),
            Node::Var(v) if *v == self.var => Pair {
                k: 1.0,
                f: Interval::point(self.sign),
            },
            Node::Var(v) => Self::num(var_enclosure(*v, self.env)?),
            Node::Neg(a) => {
                let p = self.pair(a)?;
                Pair { k: p.k, f: -p.f }
            }
            Node::Bin(op, a, b) => self.bin(*op, a, b)?,
            Node::Call(f, a) => self.call(*f, self.pair(a)?)?,
        })
    }

    fn bin(&self, op: BinOp, a: &Node, b: &Node) -> Result<Pair, EvalError> {
        let (pa, pb) = (self.pair(a)?, self.pair(b)?);
        let general = || -> Result<Pair, EvalError> {
            Ok(Self::num(enclose_bin(op, self.plain(pa), self.plain(pb))?))
        };
        Ok(match op {
            BinOp::Add | BinOp::Sub => {
                let pb = if op == BinOp::Sub {
                    Pair { k: pb.k, f: -pb.f }
                } else {
                    pb
                };
                let k = pa.k.max(pb.k);
                match (self.lift(pa, k), self.lift(pb, k)) {
                    (Some(x), Some(y)) => Pair { k, f: x.f + y.f },
                    _ => return general(),
                }
            }
            BinOp::Mul => match exact_add(pa.k, pb.k) {
                Some(k) => Pair { k, f: pa.f * pb.f },
                None => return general(),
            },
            BinOp::Div => {
                if pb.f.contains(0.0) {
                    return general();
                }
                match exact_sub(pa.k, pb.k) {
                    Some(k) => Pair { k, f: pa.f / pb.f },
                    None => return general(),
                }
            }
            BinOp::Pow => {
                let e = self.plain(pb);
                let integer = e.is_point() && e.lo().fract() == 0.0 && e.lo().abs() <= 64.0;
                let positive_base = pa.f.lo() > 0.0;
                match exact_mul(pa.k, e.lo()) {
                    Some(k) if e.is_point() && (integer || positive_base) => {
                        let f = pa.f.pow(e).ok_or_else(|| super::eval::pow_error(pa.f, e))?;
                        Pair { k, f }
                    }
                    _ => return general(),
                }
            }
            BinOp::Min | BinOp::Max => {
                // Where a - b has one sign on the whole box the result is a or b itself.
                let k = pa.k.max(pb.k);
                let (Some(x), Some(y)) = (self.lift(pa, k), self.lift(pb, k)) else {
                    return general();
                };
                let diff = x.f - y.f;
                let a_smaller = diff.hi() < 0.0;
                let b_smaller = diff.lo() > 0.0;
                match (op, a_smaller, b_smaller) {
                    (BinOp::Min, true, _) | (BinOp::Max, _, true) => pa,
                    (BinOp::Min, _, true) | (BinOp::Max, true, _) => pb,
                    // w^-k > 0 commutes with min and max.
                    (BinOp::Min, ..) => Pair { k, f: x.f.min(y.f) },
                    _ => Pair { k, f: x.f.max(y.f) },
                }
            }
        })
    }

    fn call(&self, func: Func, p: Pair) -> Result<Pair, EvalError> {
        Ok(match func {
            Func::Sqrt => {
                if p.f.lo() < 0.0 {
                    return Err(fail("sqrt of an argument that may be < 0"));
                }
                let f =
                    p.f.sqrt()
                        .ok_or_else(|| fail("sqrt of an argument that may be < 0"))?;
                Pair { k: p.k * 0.5, f }
            }
            Func::Abs => Pair {
                k: p.k,
                f: p.f.abs(),
            },
            Func::Sign => Self::num(sign(p.f)),
            _ => Self::num(enclose_call(func, self.plain(p))?),
        })
    }
}

/// Bounds of a^d for a > 0 and d > 0 (integer d <= 64 by directed multiplication).
fn pow_point(a: f64, d: f64) -> Interval {
    let base = Interval::point(a);
    base.pow(Interval::point(d))
        .unwrap_or(Interval::new(0.0, f64::INFINITY))
}

/// a + b when the double sum is exact.
fn exact_add(a: f64, b: f64) -> Option<f64> {
    let (lo, hi) = (add_down(a, b), add_up(a, b));
    (lo.to_bits() == hi.to_bits() && lo.is_finite()).then_some(lo)
}

fn exact_sub(a: f64, b: f64) -> Option<f64> {
    exact_add(a, -b)
}

/// a * b when the double product is exact.
fn exact_mul(a: f64, b: f64) -> Option<f64> {
    let (lo, hi) = (mul_down(a, b), mul_up(a, b));
    (lo.to_bits() == hi.to_bits() && lo.is_finite()).then_some(lo)
}
