//! Binding parameters to the numbers a spec gives them.
//!
//! A parameter written `mu = 0.1` stands for the decimal 1/10, not for the double nearest
//! it: the bound node is the same literal the parser would make of a decimal on that side of
//! the double (f64 evaluation uses the double, interval evaluation the enclosure), and it
//! prints as such a decimal, so the printed expression parses back to the same enclosure.

use super::literal::{exact_text, text_beside};
use super::{Expr, Literal, Node, Var};
use crate::interval::Interval;

/// The number a parameter is bound to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamValue {
    /// The double used by f64 evaluation.
    pub value: f64,
    /// An interval holding the number as the user wrote it: `[value, value]` when it is a
    /// double, else `value` and its neighbour on the decimal's side.
    pub enclosure: Interval,
}

impl ParamValue {
    /// The double `value`, exactly.
    ///
    /// # Panics
    /// If `value` is NaN.
    pub fn exact(value: f64) -> ParamValue {
        ParamValue {
            value,
            enclosure: Interval::point(value),
        }
    }
}

impl Expr {
    /// The expression with each `Param(k)` replaced by `values[k]`: a number when the
    /// enclosure is the point `value`, else a literal with f64 value `value` and interval
    /// value the enclosure (hulled with `value`, so the f64 value always lies in it).
    ///
    /// A one-ulp enclosure (`value` and a neighbour, as a decimal gets) prints as the
    /// shortest decimal on that side, which parses back to the same literal. A wider one
    /// prints as `[lo, hi]`, which does not parse: no decimal denotes it. A parameter without
    /// an entry in `values`, or whose `value` is not finite, stays unbound.
    pub fn bind_params(&self, values: &[ParamValue]) -> Expr {
        Expr {
            root: bind(&self.root, values),
        }
    }
}

fn bind(n: &Node, values: &[ParamValue]) -> Node {
    match n {
        Node::Var(Var::Param(k)) => match values.get(usize::from(*k)) {
            Some(p) if p.value.is_finite() => bound(*p),
            _ => n.clone(),
        },
        Node::Num(_) | Node::Lit(_) | Node::Pi | Node::Var(_) => n.clone(),
        // -(number) folds, as the parser folds the `-` of a number.
        Node::Neg(a) => match bind(a, values) {
            Node::Num(v) => Node::Num(-v),
            other => Node::Neg(Box::new(other)),
        },
        Node::Bin(op, a, b) => Node::Bin(*op, Box::new(bind(a, values)), Box::new(bind(b, values))),
        Node::Call(f, a) => Node::Call(*f, Box::new(bind(a, values))),
    }
}

/// The node of a parameter's number (`p.value` finite).
fn bound(p: ParamValue) -> Node {
    let enclosure = p.enclosure.hull(Interval::point(p.value));
    if enclosure.is_point() {
        return Node::Num(p.value);
    }
    // The parser sees magnitudes; a negative number is the negation of one. The sign of a
    // zero value is the side its enclosure extends to.
    let negative = p.value < 0.0 || (p.value == 0.0 && enclosure.hi() <= 0.0);
    let (m, m_encl) = if negative {
        (-p.value, -enclosure)
    } else {
        (p.value, enclosure)
    };
    let beside = if m_encl == Interval::new(m, m.next_up()) {
        text_beside(m, true)
    } else if m > 0.0 && m_encl == Interval::new(m.next_down(), m) {
        text_beside(m, false)
    } else {
        None
    };
    let Some(text) = beside else {
        return Node::Lit(Box::new(Literal {
            text: format!(
                "[{}, {}]",
                end_text(enclosure.lo()),
                end_text(enclosure.hi())
            )
            .into(),
            value: p.value,
            lo: enclosure.lo(),
            hi: enclosure.hi(),
        }));
    };
    let lit = Node::Lit(Box::new(Literal {
        text: text.into(),
        value: m,
        lo: m_encl.lo(),
        hi: m_encl.hi(),
    }));
    if negative {
        Node::Neg(Box::new(lit))
    } else {
        lit
    }
}

/// An endpoint as text: exact when finite, `inf` or `-inf` else.
fn end_text(v: f64) -> String {
    if v.is_finite() {
        exact_text(v)
    } else {
        format!("{v}")
    }
}
