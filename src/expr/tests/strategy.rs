//! A proptest strategy for small random expression trees.

use crate::expr::{BinOp, Expr, Func, Node, Var};
use proptest::prelude::*;

/// Inexact decimal literals, enclosed the way the parser encloses them.
fn literal(text: &'static str) -> Node {
    match super::p(text).root {
        n @ Node::Lit(_) => n,
        other => panic!("`{text}` should be inexact, got {other:?}"),
    }
}

fn leaf() -> impl Strategy<Value = Node> {
    prop_oneof![
        3 => Just(Node::Var(Var::X)),
        2 => Just(Node::Var(Var::T)),
        2 => (-3i32..=3).prop_map(|k| Node::Num(f64::from(k))),
        1 => prop::sample::select(vec![0.5, 2.25, -0.125, 1e-7, 3e20]).prop_map(Node::Num),
        1 => prop::sample::select(vec!["0.1", "0.3", "1.7", "2.2e-3"]).prop_map(literal),
        1 => Just(Node::Pi),
    ]
}

/// `-a`, folded into the number like the parser does.
fn negate(a: Node) -> Node {
    match a {
        Node::Num(v) => Node::Num(-v),
        other => Node::Neg(Box::new(other)),
    }
}

/// Random trees of depth <= 5 over every operator and function.
pub(super) fn expr() -> impl Strategy<Value = Expr> {
    tree(leaf())
}

/// Leaves of dynamics: the states x1..x<states>, t, the parameters 0..params, numbers.
fn dynamics_leaf(states: u8, params: u16) -> impl Strategy<Value = Node> {
    prop_oneof![
        4 => (0..states).prop_map(|k| Node::Var(Var::State(k))),
        1 => Just(Node::Var(Var::T)),
        2 => (0..params).prop_map(|k| Node::Var(Var::Param(k))),
        2 => (-3i32..=3).prop_map(|k| Node::Num(f64::from(k))),
        1 => prop::sample::select(vec!["0.1", "0.3", "1.7"]).prop_map(literal),
        1 => Just(Node::Pi),
    ]
}

/// Random trees like [`expr`] in the states x1..x<states> (at least 1), t and the
/// parameters 0..params (at least 1).
pub(super) fn dynamics(states: u8, params: u16) -> impl Strategy<Value = Expr> {
    tree(dynamics_leaf(states, params))
}

fn tree(leaf: impl Strategy<Value = Node> + 'static) -> impl Strategy<Value = Expr> {
    let ops = vec![BinOp::Add, BinOp::Sub, BinOp::Mul, BinOp::Div, BinOp::Pow];
    leaf.prop_recursive(5, 40, 2, move |inner| {
        prop_oneof![
            1 => inner.clone().prop_map(negate),
            4 => (prop::sample::select(ops.clone()), inner.clone(), inner.clone())
                .prop_map(|(op, a, b)| Node::Bin(op, Box::new(a), Box::new(b))),
            3 => (prop::sample::select(Func::ALL.to_vec()), inner)
                .prop_map(|(f, a)| Node::Call(f, Box::new(a))),
        ]
    })
    .prop_map(|root| Expr { root })
}
