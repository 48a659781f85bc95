//! Expressions inside TOML strings: parse errors are reported at their column inside the
//! string, and the interval checks on the coupling psi and a time-varying delay tau(t).

use super::reader::Ctx;
use super::tree::{Node, Value};
use crate::expr::{self, Expr, Scope, Var};
use crate::interval::Interval;

/// An expression read from a string field, with the text the user wrote.
pub(crate) struct Written {
    pub expr: Expr,
    pub text: String,
}

/// Parses the string `node` as an expression in `allowed`; a parse error points at its
/// column inside the string.
pub(crate) fn read(
    ctx: &mut Ctx<'_>,
    field: &str,
    node: &Node,
    allowed: &[Var],
) -> Option<Written> {
    let (vars, names) = match allowed {
        [Var::X] => ("an expression in x", "x"),
        [Var::T] => ("an expression in t", "t"),
        _ => ("an expression", "x and t"),
    };
    let scope = Scope {
        vars: allowed,
        states: 0,
        params: &[],
    };
    read_in(ctx, field, node, &scope, vars, names)
}

/// [`read`] in a general scope; `vars` says what the field holds ("an expression in x"),
/// `names` the names it may use, for messages.
pub(crate) fn read_in(
    ctx: &mut Ctx<'_>,
    field: &str,
    node: &Node,
    scope: &Scope<'_>,
    vars: &str,
    names: &str,
) -> Option<Written> {
    let Value::Str(text) = &node.value else {
        ctx.wrong_type(field, node, &format!("a string holding {vars}"));
        return None;
    };
    match expr::parse_in(text, scope) {
        Ok(expr) => Some(Written {
            expr,
            text: text.clone(),
        }),
        Err(e) => {
            let hint = format!(
                "expressions use {names}, numbers, + - * / ^, parentheses, the functions sin cos tan exp log sqrt abs tanh atan sinh cosh and min(a, b), max(a, b)"
            );
            let message = format!("{field} is not a valid expression: {}", e.message);
            match content_start(&ctx.text(node.src), node, text) {
                Some(start) => {
                    let at = start + e.offset;
                    ctx.error_at(field, node.src, at..at + e.len, message, Some(hint));
                }
                None => {
                    let message = format!(
                        "{message} (at character {} of the expression)",
                        e.offset + 1
                    );
                    ctx.error(field, node, message, Some(hint));
                }
            }
            None
        }
    }
}

/// Byte offset in the source text where the string's content starts, when the content is
/// written verbatim between its quotes (no escapes, no trimmed first newline).
fn content_start(source: &str, node: &Node, decoded: &str) -> Option<usize> {
    let raw = source.get(node.span.clone())?;
    [3, 1].into_iter().find_map(|q| {
        let inner = raw.get(q..raw.len().checked_sub(q)?)?;
        (inner == decoded && raw.len() >= 2 * q).then_some(node.span.start + q)
    })
}

/// `[lo, hi]`, numbers as [`num`] writes them (`[0, inf]`).
pub(crate) fn show(i: Interval) -> String {
    format!("[{}, {}]", num(i.lo()), num(i.hi()))
}

/// A number for a message: Rust's shortest form, in scientific notation when that is
/// shorter to read (|v| < 1e-4 or >= 1e15).
pub(crate) fn num(v: f64) -> String {
    let a = v.abs();
    if v.classify() == std::num::FpCategory::Zero || !v.is_finite() || (1e-4..1e15).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Relative slack, on the scale max(1, tau_max), allowed between a delay's enclosure and
/// [0, tau_max]: decimal literals such as 0.1 are enclosed by two doubles, so an expression
/// that is exactly 0 or exactly tau_max somewhere gets an enclosure that pokes out by a few
/// ulps.
pub(crate) const DELAY_SLACK: f64 = 1e-12;

/// Checks psi itself defined and psi' bounded on the coupling box [-box, box] (all of R
/// without a box), which C2 and C3 need. Definedness is checked on psi as written, before
/// any simplification (`x + 0*log(x+1)` is refused over R). psi(0) = 0 is condition C1, a
/// verdict of the certifier rather than bad input.
pub(crate) fn check_coupling(
    ctx: &mut Ctx<'_>,
    psi: &Written,
    node: &Node,
    coupling_box: Option<f64>,
) {
    let field = "protocol.coupling";
    let text = &psi.text;
    let (domain, where_) = match coupling_box {
        Some(b) => (
            Interval::symmetric(b),
            format!("on the coupling box [-{0}, {0}]", num(b)),
        ),
        None => (Interval::ENTIRE, "over all of R".to_string()),
    };
    let advice = match coupling_box {
        Some(_) => "use a smaller certificate.coupling_box or a coupling with bounded slope",
        None => "set certificate.coupling_box or use a bounded coupling such as tanh",
    };
    let hint = match coupling_box {
        Some(_) => "write psi so that it is defined on the whole coupling box, or use a smaller certificate.coupling_box",
        None => "write psi so that it is defined for every real x, or set certificate.coupling_box to a box where it is",
    };
    let domain_xt = (domain, Interval::ZERO);
    if !super::domains::check_defined(
        ctx,
        field,
        node,
        &psi.expr,
        text,
        domain_xt,
        Var::X,
        &where_,
        hint,
    ) {
        return;
    }
    let slope = psi.expr.derivative(Var::X);
    match slope.tight_range(domain, Interval::ZERO, expr::Tolerance::default()) {
        Ok(r) if r.enclosure.is_finite() => {}
        Ok(r) => {
            let msg = format!(
                "coupling `{text}` has unbounded slope {where_} (enclosure {}); {advice}",
                show(r.enclosure)
            );
            ctx.error(field, node, msg, None);
        }
        Err(e) => {
            let msg =
                format!("coupling `{text}`: its slope cannot be bounded {where_}: {e}; {advice}");
            ctx.error(field, node, msg, None);
        }
    }
}

/// Checks that tau(t) is defined and stays in [0, max] for all t >= 0, by a tight enclosure
/// over t in [0, inf] (branch and bound, `Expr::tight_range`), up to [`DELAY_SLACK`]. Returns the rigorous tau_max to store: the larger
/// of `max` and the enclosure's upper end.
pub(crate) fn check_delay(
    ctx: &mut Ctx<'_>,
    delay_field: &str,
    tau: &Written,
    node: &Node,
    max: f64,
) -> Option<f64> {
    let field = &format!("{delay_field}.expr");
    let text = &tau.text;
    let times = Interval::new(0.0, f64::INFINITY);
    let slack = DELAY_SLACK * max.max(1.0);
    let hint = "a delay acts for all t >= 0; write tau(t) so that it is defined there";
    let domain = (Interval::ZERO, times);
    if !super::domains::check_defined(
        ctx,
        field,
        node,
        &tau.expr,
        text,
        domain,
        Var::T,
        "for every t >= 0",
        hint,
    ) {
        return None;
    }
    let enclosure = tau
        .expr
        .tight_range(Interval::ZERO, times, expr::Tolerance::default());
    match enclosure.map(|r| r.enclosure) {
        Ok(enc) if enc.lo() >= -slack && enc.hi() <= max + slack => Some(max.max(enc.hi())),
        Ok(enc) => {
            let msg = format!(
                "delay `{text}` is not shown to stay in [0, {}] for t >= 0: its enclosure over t in [0, inf] is {}",
                num(max),
                show(enc)
            );
            let hint = if enc.lo() >= -slack && enc.is_finite() {
                format!("raise {delay_field}.max to at least {}", num(enc.hi()))
            } else {
                "a delay must be >= 0 and bounded; write tau(t) so that its interval enclosure shows it".to_string()
            };
            ctx.error(field, node, msg, Some(hint));
            None
        }
        Err(e) => {
            let msg = format!("delay `{text}` cannot be bounded for t >= 0: {e}");
            ctx.error(field, node, msg, None);
            None
        }
    }
}
