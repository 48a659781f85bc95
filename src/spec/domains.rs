//! Definedness of the spec's expressions on their own domains, checked on the expression as
//! written (before any simplification drops a `0*sqrt(x)`), by interval evaluation on a
//! subdivision of the domain (`Expr::prove_defined`): psi over R or the coupling box,
//! residuals w(t) and a delay tau(t) over t >= 0.

use super::reader::Ctx;
use super::tree::Node;
use crate::expr::{Expr, RangeError, Var};
use crate::interval::Interval;

/// Boxes tried before an expression that interval evaluation cannot show defined is refused.
const BUDGET: usize = 4_000;

/// Whether `e` is defined for every x in `x`, t in `t`; if not, records an error on `field`
/// saying where it is undefined (or that it could not be shown defined) and what would do.
/// `var` names the point in the message, `where_` the domain ("over all of R").
#[allow(clippy::too_many_arguments)]
pub(crate) fn check_defined(
    ctx: &mut Ctx<'_>,
    field: &str,
    node: &Node,
    e: &Expr,
    text: &str,
    domain: (Interval, Interval),
    var: Var,
    where_: &str,
    hint: &str,
) -> bool {
    let (x, t) = domain;
    let at = |p: &[f64]| {
        let v = var.slot().and_then(|i| p.get(i));
        v.map_or_else(String::new, |v| {
            format!(" at {var} = {}", super::expression::num(*v))
        })
    };
    let msg = match e.prove_defined(x, t, BUDGET) {
        Ok(()) => return true,
        Err(RangeError::Undefined { at: p, message }) => format!(
            "{field} `{text}` is undefined{} ({message}); it must be defined {where_}",
            at(&p)
        ),
        Err(RangeError::Undecided { at: p, message, .. }) => format!(
            "{field} `{text}` could not be proven defined {where_}: interval evaluation finds {message} near{} and subdivision did not resolve it",
            at(&p).trim_start_matches(" at")
        ),
    };
    ctx.error(field, node, msg, Some(hint.to_string()));
    false
}
