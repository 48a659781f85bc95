//! Canonical printing with the fewest parentheses the grammar needs.
//!
//! Binding strength: `+ -` (1) < `* /` (2) < unary `-` (3) < `^` (4) < atoms (5). A child is
//! parenthesised when it binds more loosely than its position requires; left-associative
//! operators require one level more on the right, `^` (right-associative) on the left.

use super::literal::exact_text;
use super::{BinOp, Expr, Node, Var};
use std::fmt::{self, Write};

impl fmt::Display for Expr {
    /// An unbound parameter prints as `<param k>`, which does not parse: bind the
    /// parameters ([`Expr::bind_params`]) or name them ([`Expr::display_in`]) first.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_node(&self.root, f, 0, &[])
    }
}

/// An expression printed with its parameters' names ([`Expr::display_in`]).
pub struct Named<'a> {
    e: &'a Expr,
    params: &'a [&'a str],
}

impl fmt::Display for Named<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_node(&self.e.root, f, 0, self.params)
    }
}

impl Expr {
    /// The canonical form with `Param(k)` printed as `params[k]` (as `<param k>` when there
    /// is no such name), so that it parses back in a scope with these parameter names.
    pub fn display_in<'a>(&'a self, params: &'a [&'a str]) -> Named<'a> {
        Named { e: self, params }
    }
}

fn strength(n: &Node) -> u8 {
    match n {
        Node::Bin(BinOp::Add | BinOp::Sub, ..) => 1,
        Node::Bin(BinOp::Mul | BinOp::Div, ..) => 2,
        Node::Neg(_) => 3,
        Node::Num(v) if v.is_sign_negative() => 3,
        Node::Bin(BinOp::Pow, ..) => 4,
        _ => 5,
    }
}

fn write_node(n: &Node, f: &mut fmt::Formatter<'_>, min: u8, params: &[&str]) -> fmt::Result {
    if strength(n) < min {
        f.write_char('(')?;
        write_node(n, f, 0, params)?;
        return f.write_char(')');
    }
    match n {
        Node::Num(v) => f.write_str(&exact_text(*v)),
        Node::Lit(l) => f.write_str(&l.text),
        Node::Pi => f.write_str("pi"),
        Node::Var(Var::Param(k)) if usize::from(*k) < params.len() => {
            f.write_str(params[usize::from(*k)])
        }
        Node::Var(v) => f.write_str(&v.name()),
        Node::Neg(a) => {
            f.write_char('-')?;
            write_node(a, f, 3, params)
        }
        Node::Call(func, a) => {
            write!(f, "{}(", func.name())?;
            write_node(a, f, 0, params)?;
            f.write_char(')')
        }
        Node::Bin(op, a, b) => {
            let (sym, left, right) = match op {
                BinOp::Add => (" + ", 1, 2),
                BinOp::Sub => (" - ", 1, 2),
                BinOp::Mul => ("*", 2, 3),
                BinOp::Div => ("/", 2, 3),
                BinOp::Pow => ("^", 5, 3),
                BinOp::Min | BinOp::Max => {
                    write!(f, "{}(", op.call_name().unwrap_or_default())?;
                    write_node(a, f, 0, params)?;
                    f.write_str(", ")?;
                    write_node(b, f, 0, params)?;
                    return f.write_char(')');
                }
            };
            write_node(a, f, left, params)?;
            f.write_str(sym)?;
            write_node(b, f, right, params)
        }
    }
}
