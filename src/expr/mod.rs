//! Expressions in `x` and `t` (placeholder until the expression module lands).

/// A parsed expression.
#[derive(Clone, Debug)]
pub struct Expr;
