//! Expressions in `x` (the argument of psi), `t` (time), the states `x1..xn` of an agent's
//! dynamics and named parameters: parsing, symbolic derivatives, evaluation on f64 and on
//! intervals, and compilation to a flat program.
//!
//! Grammar (whitespace is ignored):
//!
//! ```text
//! expr    := term (('+' | '-') term)*
//! term    := unary (('*' | '/') unary)*
//! unary   := '-'* power                     -x^2 = -(x^2)
//! power   := primary ('^' unary)?           right-associative: 2^3^2 = 2^9
//! primary := number | variable | 'pi' | func '(' expr ')' | lattice '(' expr ',' expr ')'
//!          | '(' expr ')'
//! variable := 'x' | 't' | state | param   (only those the [`Scope`] allows)
//! state   := 'x' digits                   x1 .. x<states>, no leading zero
//! param   := [A-Za-z_][A-Za-z0-9_]*       a name of the scope's parameters
//! func    := sin cos tan exp log sqrt abs tanh atan sinh cosh
//! lattice := min max
//! number  := digits ['.' digits] [('e' | 'E') ['+' | '-'] digits]   (or '.' digits ...)
//! ```
//!
//! Names are resolved in this order: a function or lattice name followed by `(`, then `x`,
//! `t` and `pi`, then `x<digits>` (when the scope has states), then the parameters; a
//! parameter therefore never shadows any of these. [`parse`] allows a subset of x and t;
//! [`parse_in`] takes a [`Scope`] with states and parameters, which [`Expr::bind_params`]
//! replaces by numbers before evaluation. `Display` prints an unbound parameter as
//! `<param k>` (which does not parse); [`Expr::display_in`] prints it by name.
//!
//! Evaluation takes an environment slice indexed by [`Var::slot`]: x, t, x1, x2, ...
//! ([`Expr::eval_env`], [`Expr::eval_interval_env`], [`Expr::tight_range_env`]); `eval(x, t)`
//! is the environment `[x, t]`.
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

mod bind;
mod build;
mod compile;
mod deriv;
mod display;
mod eval;
mod lex;
mod literal;
mod parse;
mod range;
mod range_expr;
mod tail;

pub use bind::ParamValue;
pub use compile::Compiled;
pub use display::Named;
pub use eval::EvalError;
pub(crate) use literal::compare_to_literal;
pub use parse::{parse, parse_in, ParseError, Scope, MAX_DEPTH, MAX_STATES, MAX_TOKENS};
pub use range::{tight_range, BoxFunction, Encl, Range, RangeError, Tolerance};

/// A variable of an expression.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Var {
    /// The argument of the coupling function psi.
    X,
    /// Time.
    T,
    /// A state of the agent's dynamics: `State(0)` is x1.
    State(u8),
    /// A parameter: the index into the [`Scope`]'s parameter names. Bound to a number by
    /// [`Expr::bind_params`] before evaluation.
    Param(u16),
}

impl Var {
    /// The name in expression syntax: `x`, `t`, `x1`, ...; a parameter's name lives in its
    /// scope, so here it is `<param k>`, which does not parse (for debugging).
    pub fn name(self) -> std::borrow::Cow<'static, str> {
        match self {
            Var::X => "x".into(),
            Var::T => "t".into(),
            Var::State(k) => format!("x{}", u32::from(k) + 1).into(),
            Var::Param(k) => format!("<param {k}>").into(),
        }
    }

    /// Index of the variable in an environment slice: X -> 0, T -> 1, State(k) -> 2 + k.
    /// A parameter has no slot (`None`): parameters are bound to numbers before evaluation.
    pub fn slot(self) -> Option<usize> {
        match self {
            Var::X => Some(0),
            Var::T => Some(1),
            Var::State(k) => Some(2 + usize::from(k)),
            Var::Param(_) => None,
        }
    }

    /// The variable of an environment slot (the inverse of [`Var::slot`]).
    pub(crate) fn of_slot(slot: usize) -> Option<Var> {
        match slot {
            0 => Some(Var::X),
            1 => Some(Var::T),
            k => u8::try_from(k - 2).ok().map(Var::State),
        }
    }
}

impl std::fmt::Display for Var {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.name())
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

    /// The parameters the expression mentions (indices into the scope's names).
    pub fn params(&self) -> std::collections::BTreeSet<u16> {
        let mut out = std::collections::BTreeSet::new();
        self.root.visit_vars(&mut |v| {
            if let Var::Param(k) = v {
                out.insert(k);
            }
        });
        out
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

    /// Calls `f` on every variable occurrence.
    fn visit_vars(&self, f: &mut impl FnMut(Var)) {
        match self {
            Node::Num(_) | Node::Lit(_) | Node::Pi => {}
            Node::Var(v) => f(*v),
            Node::Neg(a) | Node::Call(_, a) => a.visit_vars(f),
            Node::Bin(_, a, b) => {
                a.visit_vars(f);
                b.visit_vars(f);
            }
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
