//! `[protocol]`: the number of layers q, the delay tau(t), the gain vectors a, b, c and the
//! coupling psi.

use super::expression::{self, Written};
use super::reader::Ctx;
use super::tree::{Node, Table, Value};
use super::types::{CouplingForm, Delay, Protocol, MAX_LAYERS};
use crate::expr::Var;

const FIELDS: &[&str] = &[
    "layers",
    "delay",
    "leader_gains",
    "delayed_gains",
    "instant_gains",
    "coupling",
    "coupling_form",
];
const LABEL: &str = "in [protocol]";

/// Default number of layers q (the seed's protocol).
pub const DEFAULT_LAYERS: usize = 2;

const DELAY_HINT: &str = "a delay is a number of seconds >= 0, or { expr = \"...\", max = ... }";

/// The protocol and, for the later slope check, the coupling as written and its node.
pub(crate) struct Read<'n> {
    pub protocol: Protocol,
    /// Whether `delay` was written (it may be omitted with `topology.delays`).
    pub delay_given: bool,
    pub coupling: Option<(Written, &'n Node)>,
}

/// Reads `[protocol]` (`node` is the table).
///
/// `link_delays`: the topology gives delays per link, so `delay` may be omitted; the
/// protocol then holds `None` until the links' delays are known.
pub(crate) fn read<'n>(ctx: &mut Ctx<'_>, node: &'n Node, link_delays: bool) -> Option<Read<'n>> {
    let table = ctx.table("protocol", node, "a table ([protocol])")?;
    ctx.check_fields("protocol", LABEL, table, FIELDS);

    let layers = match table.get("layers") {
        Some(n) => ctx.count("protocol.layers", n, 0).and_then(|q| {
            if q <= MAX_LAYERS as u64 {
                usize::try_from(q).ok()
            } else {
                let msg = format!("protocol.layers must be at most {MAX_LAYERS}, found {q}");
                ctx.error(
                    "protocol.layers",
                    n,
                    msg,
                    Some(format!("q is 0..={MAX_LAYERS}")),
                );
                None
            }
        }),
        None => Some(DEFAULT_LAYERS),
    };
    // With a delay on every link (`topology.delays`), protocol.delay is only their default.
    let delay = match table.get("delay") {
        Some(n) => delay(ctx, "protocol.delay", n).map(Some),
        None if link_delays => Some(None),
        None => ctx
            .require("protocol", LABEL, table, node, "delay", DELAY_HINT)
            .and(None),
    };
    let leader_gains = gains(ctx, table, node, "leader_gains", 'a', layers, true);
    let delayed_gains = gains(ctx, table, node, "delayed_gains", 'c', layers, true);
    let instant_gains = gains(ctx, table, node, "instant_gains", 'b', layers, false);
    let coupling = match table.get("coupling") {
        Some(n) => expression::read(ctx, "protocol.coupling", n, &[Var::X]).map(|w| (w, Some(n))),
        None => default_coupling(ctx, node).map(|w| (w, None)),
    };
    let coupling_form = match table.get("coupling_form") {
        Some(n) => ctx.choice(
            "protocol.coupling_form",
            n,
            &[
                ("difference", CouplingForm::Difference),
                ("neighbour", CouplingForm::Neighbour),
            ],
        ),
        None => Some(CouplingForm::Difference),
    };
    let (coupling, coupling_node) = coupling?;
    let delay = delay?;
    Some(Read {
        delay_given: delay.is_some(),
        protocol: Protocol {
            layers: layers?,
            // Without protocol.delay, set to the links' tau_max once they are read.
            delay: delay.unwrap_or(Delay::Constant(0.0)),
            leader_gains: leader_gains?,
            delayed_gains: delayed_gains?,
            instant_gains: instant_gains?,
            coupling: coupling.expr.clone(),
            coupling_form: coupling_form?,
        },
        coupling: coupling_node.map(|n| (coupling, n)),
    })
}

/// psi(x) = x, the default coupling.
fn default_coupling(ctx: &mut Ctx<'_>, at: &Node) -> Option<Written> {
    match crate::expr::parse("x", &[Var::X]) {
        Ok(expr) => Some(Written {
            expr,
            text: "x".to_string(),
        }),
        Err(e) => {
            let msg = format!(
                "internal error, please report: the default coupling `x` does not parse: {}",
                e.message
            );
            ctx.error("protocol.coupling", at, msg, None);
            None
        }
    }
}

/// `delay = 0.33` or `delay = { expr = "...", max = ... }` at `field` (`protocol.delay`, or
/// a link's `topology.delays[k]`).
pub(crate) fn delay(ctx: &mut Ctx<'_>, field: &str, node: &Node) -> Option<Delay> {
    match &node.value {
        Value::Int(_) | Value::Float(_) => {
            let v = ctx.number_where(field, node, ">= 0", |v| v >= 0.0, Some(DELAY_HINT.into()))?;
            Some(Delay::Constant(v))
        }
        Value::Table(t) => {
            let label = format!("in {field}");
            ctx.check_fields(field, &label, t, &["expr", "max"]);
            let expr_node = ctx.require(
                field,
                &label,
                t,
                node,
                "expr",
                "expr = \"tau(t)\", an expression in t",
            );
            let max_node = ctx.require(
                field,
                &label,
                t,
                node,
                "max",
                "max = tau_max, a bound on tau(t) for t >= 0",
            );
            let expr_field = format!("{field}.expr");
            let tau = expr_node.and_then(|n| expression::read(ctx, &expr_field, n, &[Var::T]));
            let max = max_node.and_then(|n| {
                ctx.number_where(&format!("{field}.max"), n, ">= 0", |v| v >= 0.0, None)
            });
            let (tau, max, expr_node) = (tau?, max?, expr_node?);
            let max = expression::check_delay(ctx, field, &tau, expr_node, max)?;
            Some(Delay::Varying {
                expr: tau.expr,
                max,
            })
        }
        _ => {
            let msg = format!("{field} must be a number of seconds or a table {{ expr, max }}");
            ctx.error(
                field,
                node,
                format!("{msg}, found {}", node.value.type_name()),
                Some(DELAY_HINT.into()),
            );
            None
        }
    }
}

/// A gain vector `name` = [s_0, ..., s_q] of length q + 1 (zeros when optional and absent).
fn gains(
    ctx: &mut Ctx<'_>,
    table: &Table,
    at: &Node,
    name: &str,
    symbol: char,
    layers: Option<usize>,
    required: bool,
) -> Option<Vec<f64>> {
    let field = format!("protocol.{name}");
    let shape = match layers {
        Some(q) => format!("q + 1 = {} numbers ({symbol}_0..{symbol}_{q})", q + 1),
        None => format!("q + 1 numbers ({symbol}_0..{symbol}_q)"),
    };
    let Some(node) = table.get(name) else {
        if required {
            let hint = format!("{name} = [{symbol}_0, ..., {symbol}_q], {shape}");
            ctx.require("protocol", LABEL, table, at, name, &hint);
            return None;
        }
        return layers.map(|q| vec![0.0; q + 1]);
    };
    let values = ctx.numbers(&field, node)?;
    let q = layers?;
    if values.len() != q + 1 {
        let msg = format!("{field} must have {shape}, found {}", values.len());
        ctx.error(
            &field,
            node,
            msg,
            Some(format!("protocol.layers = {q} sets q")),
        );
        return None;
    }
    Some(values)
}
