//! `[[disturbance]]`: d_i(t) = w_i(t) + sum_m dbar_{i,m} t^m on one agent each.

use std::collections::HashMap;

use super::expression;
use super::reader::Ctx;
use super::tree::Node;
use super::types::Disturbance;
use crate::expr::Var;
use crate::interval::Interval;

const FIELDS: &[&str] = &["agent", "polynomial", "residual"];
const LABEL: &str = "in [[disturbance]]";

/// Reads the `disturbance` array of tables; `dimension` and `agents` are `None` when they
/// were invalid (then the checks that need them are skipped).
pub(crate) fn read(
    ctx: &mut Ctx<'_>,
    node: &Node,
    dimension: Option<usize>,
    agents: Option<usize>,
) -> Option<Vec<Disturbance>> {
    let expected = "an array of tables ([[disturbance]])";
    let items = ctx.array("disturbance", node, expected)?;
    let mut out = Vec::with_capacity(items.len());
    let mut ok = true;
    let mut agent_seen: HashMap<usize, usize> = HashMap::new();
    for (k, item) in items.iter().enumerate() {
        let path = format!("disturbance[{k}]");
        let Some(table) = ctx.table(&path, item, "a table ([[disturbance]])") else {
            ok = false;
            continue;
        };
        ctx.check_fields(&path, LABEL, table, FIELDS);
        let agent_field = format!("{path}.agent");
        let agent = ctx
            .require(
                &path,
                LABEL,
                table,
                item,
                "agent",
                "agent = i, the index of the disturbed agent",
            )
            .and_then(|n| {
                let i = ctx.agent(&agent_field, n, agents)?;
                if let Some(first) = agent_seen.insert(i, k) {
                    let msg = format!("agent {i} already has a disturbance (disturbance[{first}])");
                    ctx.error(
                        &agent_field,
                        n,
                        msg,
                        Some("combine the two into one [[disturbance]] table".into()),
                    );
                    return None;
                }
                Some(i)
            });
        let polynomial = match table.get("polynomial") {
            Some(n) => polynomial(ctx, &format!("{path}.polynomial"), n, dimension),
            None => Some(Vec::new()),
        };
        let residual = match table.get("residual") {
            Some(n) => residual(ctx, &format!("{path}.residual"), n, dimension),
            None => Some(Vec::new()),
        };
        match (agent, polynomial, residual) {
            (Some(agent), Some(polynomial), Some(residual)) => out.push(Disturbance {
                agent,
                polynomial,
                residual,
            }),
            _ => ok = false,
        }
    }
    (ok && dimension.is_some() && agents.is_some()).then_some(out)
}

/// `polynomial = [dbar_0, dbar_1, ...]`, each a vector of length `dimension`.
fn polynomial(
    ctx: &mut Ctx<'_>,
    field: &str,
    node: &Node,
    dimension: Option<usize>,
) -> Option<Vec<Vec<f64>>> {
    let items = ctx.array(field, node, "an array of vectors, one per power of t")?;
    let mut out = Vec::with_capacity(items.len());
    let mut ok = true;
    for (m, item) in items.iter().enumerate() {
        let f = format!("{field}[{m}]");
        let Some(v) = ctx.numbers(&f, item) else {
            ok = false;
            continue;
        };
        if let Some(n) = dimension.filter(|&n| n != v.len()) {
            let msg = format!(
                "{f} must have dimension = {n} entries (dbar_{m}), found {}",
                v.len()
            );
            ctx.error(&f, item, msg, None);
            ok = false;
        }
        out.push(v);
    }
    ok.then_some(out)
}

/// `residual = ["w_1(t)", ...]`: `dimension` expressions in t, or `[]` for none.
fn residual(
    ctx: &mut Ctx<'_>,
    field: &str,
    node: &Node,
    dimension: Option<usize>,
) -> Option<Vec<crate::expr::Expr>> {
    let items = ctx.array(
        field,
        node,
        "an array of expressions in t, one per component",
    )?;
    let mut out = Vec::with_capacity(items.len());
    let mut ok = true;
    for (c, item) in items.iter().enumerate() {
        let name = format!("{field}[{c}]");
        match expression::read(ctx, &name, item, &[Var::T]) {
            Some(w) if super::domains::check_defined(
                ctx,
                &name,
                item,
                &w.expr,
                &w.text,
                (Interval::ZERO, Interval::new(0.0, f64::INFINITY)),
                Var::T,
                "for every t >= 0",
                "the disturbance acts for all t >= 0 (bound (5) is a claim for all t); write w(t) so that it is defined there",
            ) =>
            {
                out.push(w.expr)
            }
            _ => ok = false,
        }
    }
    if let Some(n) = dimension.filter(|&n| !items.is_empty() && n != items.len()) {
        let msg = format!(
            "{field} must have dimension = {n} expressions, found {}",
            items.len()
        );
        ctx.error(field, node, msg, None);
        ok = false;
    }
    ok.then_some(out)
}
