//! Evaluation on f64 and on intervals.
//!
//! f64 evaluation rounds every operation correctly (IEEE arithmetic, `sqrt`, and core-math
//! for the transcendental functions and `^`). A correctly rounded value lies in every float
//! interval holding the exact value, so by induction over the tree the f64 value at a point
//! lies in the interval value over any box holding that point (whenever both are finite).

use super::{BinOp, Expr, Func, Node, Var};
use crate::interval::Interval;

/// The double just above pi; [PI, PI_HI] encloses pi.
pub(super) const PI_HI: f64 = 3.141_592_653_589_793_6;

/// An expression left its domain somewhere in the box: which function and why.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct EvalError {
    /// For example "log of an argument that may be <= 0".
    pub message: String,
}

pub(super) fn fail(message: &str) -> EvalError {
    EvalError {
        message: message.to_string(),
    }
}

/// f64 value of a function (correctly rounded).
pub(super) fn apply_func(f: Func, a: f64) -> f64 {
    match f {
        Func::Sin => core_math::sin(a),
        Func::Cos => core_math::cos(a),
        Func::Tan => core_math::tan(a),
        Func::Exp => core_math::exp(a),
        Func::Log => core_math::log(a),
        Func::Sqrt => a.sqrt(),
        Func::Abs => a.abs(),
        Func::Tanh => core_math::tanh(a),
        Func::Atan => core_math::atan(a),
        Func::Sinh => core_math::sinh(a),
        Func::Cosh => core_math::cosh(a),
        Func::Sign => {
            if a > 0.0 {
                1.0
            } else if a < 0.0 {
                -1.0
            } else {
                // 0 stays 0 (the midpoint of the generalised derivative [-1, 1]); NaN stays NaN.
                a
            }
        }
    }
}

/// f64 value of a binary operation (correctly rounded).
pub(super) fn apply_bin(op: BinOp, a: f64, b: f64) -> f64 {
    match op {
        BinOp::Add => a + b,
        BinOp::Sub => a - b,
        BinOp::Mul => a * b,
        BinOp::Div => a / b,
        BinOp::Pow => core_math::pow(a, b),
        // NaN-propagating, unlike f64::min / f64::max.
        BinOp::Min | BinOp::Max if a.is_nan() || b.is_nan() => f64::NAN,
        BinOp::Min => a.min(b),
        BinOp::Max => a.max(b),
    }
}

impl Expr {
    /// The f64 value at (x, t); NaN or infinite outside the domain. The environment `[x, t]`
    /// of [`Expr::eval_env`].
    pub fn eval(&self, x: f64, t: f64) -> f64 {
        eval(&self.root, &[x, t])
    }

    /// The f64 value with each variable `v` at `env[v.slot()]`, every operation rounded
    /// correctly as in [`Expr::eval`]. NaN where a variable has no entry in `env` and at an
    /// unbound parameter.
    pub fn eval_env(&self, env: &[f64]) -> f64 {
        eval(&self.root, env)
    }

    /// An interval holding the value at every (x, t) in the box `x` x `t`.
    ///
    /// Even integer powers use `sqr` / `powi`, so 1 - tanh(u)^2 never dips below 0. Fails
    /// when some point of the box may lie outside the domain: log or a real power of an
    /// argument that may be <= 0, sqrt of one that may be < 0, division by one that may be 0,
    /// tan with a possible pole.
    pub fn eval_interval(&self, x: Interval, t: Interval) -> Result<Interval, EvalError> {
        enclose(&self.root, &[x, t])
    }

    /// An interval holding the value at every point of the box whose side for a variable `v`
    /// is `env[v.slot()]` (see [`Expr::eval_interval`] for the domain errors). Also fails
    /// when a variable has no entry in `env` or a parameter is not bound.
    pub fn eval_interval_env(&self, env: &[Interval]) -> Result<Interval, EvalError> {
        enclose(&self.root, env)
    }
}

/// The f64 value of the variable `v` in `env`: NaN when it has none.
pub(super) fn var_value(v: Var, env: &[f64]) -> f64 {
    v.slot()
        .and_then(|i| env.get(i))
        .copied()
        .unwrap_or(f64::NAN)
}

/// The enclosure of the variable `v` in `env`, or why there is none.
pub(super) fn var_enclosure(v: Var, env: &[Interval]) -> Result<Interval, EvalError> {
    match v.slot() {
        Some(i) => env.get(i).copied().ok_or_else(|| EvalError {
            message: format!(
                "variable {v} has no value (the box has {} sides)",
                env.len()
            ),
        }),
        None => Err(EvalError {
            message: format!("parameter {v} is not bound to a number"),
        }),
    }
}

fn eval(n: &Node, env: &[f64]) -> f64 {
    match n {
        Node::Num(v) => *v,
        Node::Lit(l) => l.value,
        Node::Pi => std::f64::consts::PI,
        Node::Var(v) => var_value(*v, env),
        Node::Neg(a) => -eval(a, env),
        Node::Bin(op, a, b) => apply_bin(*op, eval(a, env), eval(b, env)),
        Node::Call(f, a) => apply_func(*f, eval(a, env)),
    }
}

fn enclose(n: &Node, env: &[Interval]) -> Result<Interval, EvalError> {
    Ok(match n {
        Node::Num(v) => Interval::point(*v),
        Node::Lit(l) => Interval::new(l.lo, l.hi),
        Node::Pi => Interval::new(std::f64::consts::PI, PI_HI),
        Node::Var(v) => var_enclosure(*v, env)?,
        Node::Neg(a) => -enclose(a, env)?,
        Node::Bin(op, a, b) => enclose_bin(*op, enclose(a, env)?, enclose(b, env)?)?,
        Node::Call(f, a) => enclose_call(*f, enclose(a, env)?)?,
    })
}

/// An enclosure of `u op w` over the operand enclosures.
pub(super) fn enclose_bin(op: BinOp, u: Interval, w: Interval) -> Result<Interval, EvalError> {
    Ok(match op {
        BinOp::Add => u + w,
        BinOp::Sub => u - w,
        BinOp::Mul => u * w,
        BinOp::Div => {
            if w.contains(0.0) {
                return Err(fail("division by an argument that may be 0"));
            }
            u / w
        }
        BinOp::Pow => u.pow(w).ok_or_else(|| pow_error(u, w))?,
        BinOp::Min => u.min(w),
        BinOp::Max => u.max(w),
    })
}

/// {sign(v) : v in u} with sign(0) = [-1, 1], the generalised derivative of |v|.
pub(super) fn sign(u: Interval) -> Interval {
    if u.lo() > 0.0 {
        Interval::ONE
    } else if u.hi() < 0.0 {
        -Interval::ONE
    } else {
        Interval::new(-1.0, 1.0)
    }
}

pub(super) fn pow_error(base: Interval, exponent: Interval) -> EvalError {
    if exponent.is_point() && exponent.lo().fract() == 0.0 {
        fail("negative integer power of an argument that may be 0")
    } else if base.lo() < 0.0 {
        fail("power of an argument that may be negative to a non-integer exponent")
    } else {
        fail("power of an argument that may be 0 to an exponent that may be <= 0")
    }
}

pub(super) fn enclose_call(f: Func, u: Interval) -> Result<Interval, EvalError> {
    Ok(match f {
        Func::Sin => u.sin(),
        Func::Cos => u.cos(),
        Func::Tan => u
            .tan()
            .ok_or_else(|| fail("tan of an argument that may contain a pole pi/2 + k pi"))?,
        Func::Exp => u.exp(),
        Func::Log => u
            .ln()
            .ok_or_else(|| fail("log of an argument that may be <= 0"))?,
        Func::Sqrt => {
            if u.lo() < 0.0 {
                return Err(fail("sqrt of an argument that may be < 0"));
            }
            u.sqrt().expect("internal: sqrt of a nonnegative interval")
        }
        Func::Abs => u.abs(),
        Func::Tanh => u.tanh(),
        Func::Atan => u.atan(),
        Func::Sinh => u.sinh(),
        Func::Cosh => u.cosh(),
        Func::Sign => sign(u),
    })
}
