//! Symbolic differentiation.
//!
//! The rules are written so that interval evaluation of the result stays sharp: the
//! derivative of tanh(u) is (1 - tanh(u)^2) * u', whose `^2` is evaluated with `sqr`, so
//! d/dx tanh(0.1 x) = (1 - tanh(0.1 x)^2) * 0.1 encloses to [0, 0.1] over all x.

use super::build::{add, call, div, mul, neg, pow, sub};
use super::{BinOp, Expr, Func, Node, Var};

impl Expr {
    /// d/dv of the expression, simplified (exact constant folding, u*1, u*0, u+0, u^1, ...).
    ///
    /// Where the expression is only Lipschitz the result is its generalised derivative:
    /// d|u| = sign(u) u' with sign(0) = [-1, 1] in interval evaluation, and
    /// d min(a, b) = (a' + b')/2 - sign(a - b) (a' - b')/2 (a' where a < b, b' where b < a,
    /// every value between a' and b' where they may be equal); max likewise with + sign.
    pub fn derivative(&self, v: Var) -> Expr {
        Expr {
            root: d(&self.root, v),
        }
    }
}

fn num(c: f64) -> Node {
    Node::Num(c)
}

fn d(n: &Node, v: Var) -> Node {
    match n {
        Node::Num(_) | Node::Lit(_) | Node::Pi => num(0.0),
        Node::Var(w) => num(if *w == v { 1.0 } else { 0.0 }),
        Node::Neg(a) => neg(d(a, v)),
        Node::Bin(op, a, b) => match op {
            BinOp::Add => add(d(a, v), d(b, v)),
            BinOp::Sub => sub(d(a, v), d(b, v)),
            BinOp::Mul => add(mul(d(a, v), (**b).clone()), mul((**a).clone(), d(b, v))),
            BinOp::Div => {
                // (a' b - a b') / b^2
                let top = sub(mul(d(a, v), (**b).clone()), mul((**a).clone(), d(b, v)));
                div(top, pow((**b).clone(), num(2.0)))
            }
            BinOp::Pow => d_pow(a, b, v),
            BinOp::Min => d_lattice(a, b, v, false),
            BinOp::Max => d_lattice(a, b, v, true),
        },
        Node::Call(f, a) => mul(d_call(*f, a), d(a, v)),
    }
}

/// d min(a, b) (`is_max` false) or d max(a, b): (a' + b')/2 -+ sign(a - b) (a' - b')/2.
fn d_lattice(a: &Node, b: &Node, v: Var, is_max: bool) -> Node {
    let (da, db) = (d(a, v), d(b, v));
    let mid = div(add(da.clone(), db.clone()), num(2.0));
    let half = div(sub(da, db), num(2.0));
    let s = call(Func::Sign, sub(a.clone(), b.clone()));
    let jump = mul(s, half);
    if is_max {
        add(mid, jump)
    } else {
        sub(mid, jump)
    }
}

/// d(a^b).
fn d_pow(a: &Node, b: &Node, v: Var) -> Node {
    let (ua, ub) = (a.clone(), b.clone());
    if !b.depends_on(v) {
        // b a^(b - 1) a'
        let lowered = sub(ub.clone(), num(1.0));
        return mul(mul(ub, pow(ua, lowered)), d(a, v));
    }
    if !a.depends_on(v) {
        // a^b log(a) b'
        let log_a = call(Func::Log, ua.clone());
        return mul(mul(pow(ua, ub), log_a), d(b, v));
    }
    // a^b (b' log(a) + b a' / a)
    let log_a = call(Func::Log, ua.clone());
    let inner = add(
        mul(d(b, v), log_a),
        div(mul(ub.clone(), d(a, v)), ua.clone()),
    );
    mul(pow(ua, ub), inner)
}

/// f'(a), to be multiplied by a'.
fn d_call(f: Func, a: &Node) -> Node {
    let u = a.clone();
    match f {
        Func::Sin => call(Func::Cos, u),
        Func::Cos => neg(call(Func::Sin, u)),
        Func::Tan => add(num(1.0), pow(call(Func::Tan, u), num(2.0))),
        Func::Exp => call(Func::Exp, u),
        Func::Log => div(num(1.0), u),
        Func::Sqrt => div(num(1.0), mul(num(2.0), call(Func::Sqrt, u))),
        Func::Abs => call(Func::Sign, u),
        // sign is constant away from 0 and jumps at 0: 0/u, undefined where u may be 0 (left
        // unsimplified on purpose).
        Func::Sign => Node::Bin(BinOp::Div, Box::new(num(0.0)), Box::new(u)),
        Func::Tanh => sub(num(1.0), pow(call(Func::Tanh, u), num(2.0))),
        Func::Atan => div(num(1.0), add(num(1.0), pow(u, num(2.0)))),
        Func::Sinh => call(Func::Cosh, u),
        Func::Cosh => call(Func::Sinh, u),
    }
}
