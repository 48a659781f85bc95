//! Expressions in `x` (the argument of psi) and `t` (time): parsing, symbolic derivatives,
//! evaluation on f64 and on intervals, and compilation to a flat program.
//!
//! Grammar (whitespace is ignored):
//!
//! ```text
//! expr    := term (('+' | '-') term)*
//! term    := unary (('*' | '/') unary)*
//! unary   := '-'* power                     -x^2 = -(x^2)
//! power   := primary ('^' unary)?           right-associative: 2^3^2 = 2^9
//! primary := number | 'x' | 't' | 'pi' | func '(' expr ')' | lattice '(' expr ',' expr ')'
//!          | '(' expr ')'
//! func    := sin cos tan exp log sqrt abs tanh atan sinh cosh
//! lattice := min max
//! number  := digits ['.' digits] [('e' | 'E') ['+' | '-'] digits]   (or '.' digits ...)
//! ```
//!
//! `log` is the natural logarithm; `pi` is the only named constant. A number denotes the
//! decimal the user wrote: one that is not a double (such as `0.1`) is enclosed in interval
//! evaluation by the correctly rounded double and its neighbour on the side of the decimal.
//! Expressions nest at most [`MAX_DEPTH`] levels (both parentheses and tree depth), so every
//! recursive walk is bounded and a million nested parentheses give a clean [`ParseError`]; a
//! long flat sum is built as a balanced tree, so 5,000 terms are about 13 levels.
//!
//! `min(a, b)`, `max(a, b)` and `abs` are differentiated to generalised derivatives, and
//! [`tight_range`] encloses the range of an expression over a box (sides possibly infinite)
//! to a tolerance by branch and bound.

mod build;
mod compile;
mod deriv;
mod display;
mod eval;
mod literal;
mod parse;
mod range;
mod tail;

pub use compile::Compiled;
pub use eval::EvalError;
pub(crate) use literal::compare_to_literal;
pub use parse::{parse, ParseError, MAX_DEPTH, MAX_TOKENS};
pub use range::{tight_range, BoxFunction, Encl, Range, RangeError, Tolerance};

/// A variable of an expression.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Var {
    /// The argument of the coupling function psi.
    X,
    /// Time.
    T,
}

impl Var {
    /// The name in expression syntax: `x` or `t`.
    pub fn name(self) -> &'static str {
        match self {
            Var::X => "x",
            Var::T => "t",
        }
    }
}

impl std::fmt::Display for Var {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A parsed expression. `Display` prints a canonical form that parses back to the same
/// expression (and so the same values).
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    root: Node,
}

/// One-argument functions of the grammar.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Func {
    Sin,
    Cos,
    Tan,
    Exp,
    Log,
    Sqrt,
    Abs,
    Tanh,
    Atan,
    Sinh,
    Cosh,
    /// The generalised derivative of abs: -1, 1, or [-1, 1] where the argument may be 0.
    /// Internal: written by differentiation, not by the user (its own derivative is a Dirac
    /// at 0), so it is not in [`Func::ALL`].
    Sign,
}

impl Func {
    /// Every function, in the order error messages list them.
    const ALL: [Func; 11] = [
        Func::Sin,
        Func::Cos,
        Func::Tan,
        Func::Exp,
        Func::Log,
        Func::Sqrt,
        Func::Abs,
        Func::Tanh,
        Func::Atan,
        Func::Sinh,
        Func::Cosh,
    ];

    fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Exp => "exp",
            Func::Log => "log",
            Func::Sqrt => "sqrt",
            Func::Abs => "abs",
            Func::Tanh => "tanh",
            Func::Atan => "atan",
            Func::Sinh => "sinh",
            Func::Cosh => "cosh",
            Func::Sign => "sign",
        }
    }

    fn from_name(name: &str) -> Option<Func> {
        Func::ALL.into_iter().find(|f| f.name() == name)
    }
}

/// Binary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    /// min(a, b), written as a call.
    Min,
    /// max(a, b), written as a call.
    Max,
}

impl BinOp {
    /// The name of a binary operation written as a call (`min`, `max`).
    fn call_name(self) -> Option<&'static str> {
        match self {
            BinOp::Min => Some("min"),
            BinOp::Max => Some("max"),
            _ => None,
        }
    }
}

/// A decimal literal that no double represents exactly.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Literal {
    /// The source text, printed back verbatim.
    text: Box<str>,
    /// The correctly rounded double, used by f64 evaluation.
    value: f64,
    /// Doubles enclosing the decimal: `value` and its neighbour on the decimal's side.
    lo: f64,
    hi: f64,
}

/// Expression tree node.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Node {
    /// A real number that this double represents exactly.
    Num(f64),
    /// An inexact decimal literal.
    Lit(Box<Literal>),
    /// The constant pi.
    Pi,
    Var(Var),
    Neg(Box<Node>),
    Bin(BinOp, Box<Node>, Box<Node>),
    Call(Func, Box<Node>),
}

impl Expr {
    /// The expression `v`.
    pub fn var(v: Var) -> Expr {
        Expr { root: Node::Var(v) }
    }

    /// The exact real number `v`.
    ///
    /// # Panics
    /// If v is not finite.
    pub fn number(v: f64) -> Expr {
        assert!(v.is_finite(), "Expr::number({v}) needs a finite value");
        Expr { root: Node::Num(v) }
    }

    /// Whether the expression mentions `v`.
    pub fn depends_on(&self, v: Var) -> bool {
        self.root.depends_on(v)
    }

    /// The value when the expression is a plain number (exact double, possibly negative).
    pub fn as_number(&self) -> Option<f64> {
        match self.root {
            Node::Num(v) => Some(v),
            _ => None,
        }
    }
}

impl Node {
    /// The number of nodes.
    fn size(&self) -> usize {
        match self {
            Node::Num(_) | Node::Lit(_) | Node::Pi | Node::Var(_) => 1,
            Node::Neg(a) | Node::Call(_, a) => 1 + a.size(),
            Node::Bin(_, a, b) => 1 + a.size() + b.size(),
        }
    }

    fn depends_on(&self, v: Var) -> bool {
        match self {
            Node::Num(_) | Node::Lit(_) | Node::Pi => false,
            Node::Var(w) => *w == v,
            Node::Neg(a) | Node::Call(_, a) => a.depends_on(v),
            Node::Bin(_, a, b) => a.depends_on(v) || b.depends_on(v),
        }
    }
}

#[cfg(test)]
mod tests;
