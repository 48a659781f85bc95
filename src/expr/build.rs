//! Simplifying constructors used by differentiation.
//!
//! Rules: 0 + u = u, u - 0 = u, 0 - u = -u, 0 * u = 0, 1 * u = u, -1 * u = -u, u / 1 = u,
//! 0 / u = 0, u^1 = u, u^0 = 1, -(-u) = u, -(c) = (-c). Two numbers fold only when the double
//! result is exact (the directed bounds coincide), so folding never changes the real value.

use super::{BinOp, Func, Node};
use crate::interval::{add_down, add_up, div_down, div_up, mul_down, mul_up};

/// The number when `n` is an exact one.
fn num(n: &Node) -> Option<f64> {
    match n {
        Node::Num(v) => Some(*v),
        _ => None,
    }
}

fn is(n: &Node, c: f64) -> bool {
    num(n).is_some_and(|v| v.to_bits() == c.to_bits() || (c == 0.0 && v == 0.0))
}

/// The exact result when the lower and upper bounds agree.
fn exact(lo: f64, hi: f64) -> Option<Node> {
    (lo.to_bits() == hi.to_bits() && lo.is_finite()).then_some(Node::Num(lo))
}

fn bin(op: BinOp, a: Node, b: Node) -> Node {
    Node::Bin(op, Box::new(a), Box::new(b))
}

pub(super) fn neg(a: Node) -> Node {
    match a {
        Node::Num(v) => Node::Num(-v),
        Node::Neg(inner) => *inner,
        other => Node::Neg(Box::new(other)),
    }
}

pub(super) fn add(a: Node, b: Node) -> Node {
    if is(&a, 0.0) {
        return b;
    }
    if is(&b, 0.0) {
        return a;
    }
    if let (Some(x), Some(y)) = (num(&a), num(&b)) {
        if let Some(n) = exact(add_down(x, y), add_up(x, y)) {
            return n;
        }
    }
    bin(BinOp::Add, a, b)
}

pub(super) fn sub(a: Node, b: Node) -> Node {
    if is(&b, 0.0) {
        return a;
    }
    if is(&a, 0.0) {
        return neg(b);
    }
    if let (Some(x), Some(y)) = (num(&a), num(&b)) {
        if let Some(n) = exact(add_down(x, -y), add_up(x, -y)) {
            return n;
        }
    }
    bin(BinOp::Sub, a, b)
}

pub(super) fn mul(a: Node, b: Node) -> Node {
    if is(&a, 0.0) || is(&b, 0.0) {
        return Node::Num(0.0);
    }
    if is(&a, 1.0) {
        return b;
    }
    if is(&b, 1.0) {
        return a;
    }
    if is(&a, -1.0) {
        return neg(b);
    }
    if is(&b, -1.0) {
        return neg(a);
    }
    if let (Some(x), Some(y)) = (num(&a), num(&b)) {
        if let Some(n) = exact(mul_down(x, y), mul_up(x, y)) {
            return n;
        }
    }
    bin(BinOp::Mul, a, b)
}

pub(super) fn div(a: Node, b: Node) -> Node {
    if is(&b, 1.0) {
        return a;
    }
    if is(&a, 0.0) {
        return Node::Num(0.0);
    }
    if let (Some(x), Some(y)) = (num(&a), num(&b)) {
        if y != 0.0 {
            if let Some(n) = exact(div_down(x, y), div_up(x, y)) {
                return n;
            }
        }
    }
    bin(BinOp::Div, a, b)
}

pub(super) fn pow(a: Node, b: Node) -> Node {
    if is(&b, 1.0) {
        return a;
    }
    if is(&b, 0.0) {
        return Node::Num(1.0);
    }
    bin(BinOp::Pow, a, b)
}

pub(super) fn call(f: Func, a: Node) -> Node {
    Node::Call(f, Box::new(a))
}
