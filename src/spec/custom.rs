//! `[agent] model = "custom"`: the intrinsic dynamics f_i(x_i, t) as expressions in
//! x1..xn, t and named parameters, the parameters' values, the desired solution and the
//! optional state box (DESIGN.md, "General networks: spec version 2 additions").

use super::expression;
use super::reader::Ctx;
use super::tree::{Node, Table, Value};
use super::types::{CustomAgent, Desired, Parameter, ParameterValues};
use crate::expr::{Expr, Scope, Var};

/// The fields of a custom agent (besides `model`).
pub(crate) const CUSTOM_FIELDS: &[&str] = &["dynamics", "parameters", "desired", "state_box"];

/// Names a parameter may not take: the variables, the constant and the functions.
const RESERVED: &[&str] = &[
    "x", "t", "pi", "sin", "cos", "tan", "exp", "log", "sqrt", "abs", "tanh", "atan", "sinh",
    "cosh", "min", "max",
];

/// Reads the custom agent from `[agent]` (`table`, at `node`) for agents of dimension n and,
/// when the topology is known, N agents (lists and CSV columns of parameters need N).
pub(crate) fn read(
    ctx: &mut Ctx<'_>,
    table: &Table,
    node: &Node,
    dimension: Option<usize>,
    agents: Option<usize>,
) -> Option<CustomAgent> {
    let parameters = match table.get("parameters") {
        Some(n) => parameters(ctx, n, agents),
        None => Some(Vec::new()),
    };
    let desired = match table.get("desired") {
        Some(n) => ctx.choice(
            "agent.desired",
            n,
            &[
                ("zero", Desired::Zero),
                ("equilibrium", Desired::Equilibrium),
            ],
        ),
        None => Some(Desired::Zero),
    };
    let state_box = match table.get("state_box") {
        Some(n) => ctx
            .number_where("agent.state_box", n, "> 0", |v| v > 0.0, None)
            .map(Some),
        None => Some(None),
    };
    let hint = "dynamics = [\"...\", ...], one expression of x1..xn, t and the parameters per component of the state";
    let dyn_node = ctx.require("agent", "in [agent]", table, node, "dynamics", hint);
    let (parameters, n) = (parameters?, dimension?);
    let dynamics = dynamics(ctx, dyn_node?, n, &parameters)?;
    Some(CustomAgent {
        dynamics,
        parameters,
        desired: desired?,
        state_box: state_box?,
    })
}

/// `dynamics`: n strings, component k the expression of (f_i)_k.
fn dynamics(
    ctx: &mut Ctx<'_>,
    node: &Node,
    n: usize,
    parameters: &[Parameter],
) -> Option<Vec<Expr>> {
    let list = ctx.array("agent.dynamics", node, "an array of n expressions")?;
    if list.len() != n {
        let msg = format!(
            "agent.dynamics has {} expressions but dimension = {n}; give one per component of the state",
            list.len()
        );
        ctx.error("agent.dynamics", node, msg, None);
        return None;
    }
    let names: Vec<&str> = parameters.iter().map(|p| p.name.as_str()).collect();
    let scope = Scope {
        vars: &[Var::T],
        states: n,
        params: &names,
    };
    let states = if n == 1 {
        "x1".to_string()
    } else {
        format!("x1..x{n}")
    };
    let mut allowed = format!("{states}, t");
    for p in &names {
        allowed.push_str(", ");
        allowed.push_str(p);
    }
    let what = format!("an expression in {allowed}");
    let mut out = Vec::with_capacity(n);
    for (k, item) in list.iter().enumerate() {
        let field = format!("agent.dynamics[{k}]");
        out.push(expression::read_in(ctx, &field, item, &scope, &what, &allowed).map(|w| w.expr));
    }
    out.into_iter().collect()
}

/// `parameters = { name = value, ... }`: each value a number, a list of N numbers or
/// `{ csv = "file.csv" }` (a column of N numbers).
fn parameters(ctx: &mut Ctx<'_>, node: &Node, agents: Option<usize>) -> Option<Vec<Parameter>> {
    let table = ctx.table(
        "agent.parameters",
        node,
        "a table { name = value, ... } of numbers, lists of N numbers or { csv = \"file.csv\" }",
    )?;
    let mut out = Vec::with_capacity(table.entries.len());
    let mut ok = true;
    for (key, value) in &table.entries {
        let name = key.name.as_str();
        let field = format!("agent.parameters.{name}");
        if !is_identifier(name) || RESERVED.contains(&name) || is_state_name(name) {
            let msg = format!("`{name}` cannot name a parameter");
            let hint = "a parameter name is a letter or _ followed by letters, digits or _, and not x, t, pi, x1, x2, ... or a function name";
            ctx.error_key(&field, key, msg, Some(hint.to_string()));
            ok = false;
            continue;
        }
        match parameter_values(ctx, &field, value, agents) {
            Some(values) => out.push(Parameter {
                name: name.to_string(),
                values,
            }),
            None => ok = false,
        }
    }
    ok.then_some(out)
}

fn parameter_values(
    ctx: &mut Ctx<'_>,
    field: &str,
    node: &Node,
    agents: Option<usize>,
) -> Option<ParameterValues> {
    match &node.value {
        Value::Int(_) | Value::Float(_) => ctx.number(field, node).map(ParameterValues::Every),
        Value::Array(items) => {
            let n = agents?;
            if items.len() != n {
                let msg = format!(
                    "{field} has {} values but the network has {n} agents; give one number (every agent) or one per agent",
                    items.len()
                );
                ctx.error(field, node, msg, None);
                return None;
            }
            let values: Option<Vec<f64>> = items
                .iter()
                .enumerate()
                .map(|(i, item)| ctx.number(&format!("{field}[{i}]"), item))
                .collect::<Vec<_>>()
                .into_iter()
                .collect();
            values.map(ParameterValues::PerAgent)
        }
        Value::Table(_) => {
            let (path, shown) = ctx.csv_file(field, node)?;
            let n = agents?;
            match super::csv::read_column(&path, &shown, n) {
                Ok(column) => {
                    for (i, (_, enclosure)) in column.iter().enumerate() {
                        ctx.decimals.record(&format!("{field}[{i}]"), *enclosure);
                    }
                    Some(ParameterValues::PerAgent(
                        column.into_iter().map(|(v, _)| v).collect(),
                    ))
                }
                Err(e) => {
                    let hint = format!("a column of {n} numbers, one per agent");
                    ctx.error(field, node, e.to_string(), Some(hint));
                    None
                }
            }
        }
        _ => {
            ctx.wrong_type(
                field,
                node,
                "a number, a list of one number per agent, or { csv = \"file.csv\" }",
            );
            None
        }
    }
}

fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// x1, x2, ...: the state's components.
fn is_state_name(name: &str) -> bool {
    name.strip_prefix('x')
        .is_some_and(|d| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit()))
}

/// The checks that need the other tables: what the desired solution and the coupling form
/// need of the protocol and the dynamics.
pub(crate) fn check_with(
    ctx: &mut Ctx<'_>,
    agent: &CustomAgent,
    table: &Table,
    node: &Node,
    layers: usize,
    agents: usize,
) {
    if agent.state_box.is_none() {
        unbounded_jacobian(ctx, agent, table, layers, agents);
    }
    let at = table.get("desired").unwrap_or(node);
    match agent.desired {
        Desired::Equilibrium => {
            if layers > 0 {
                let msg = format!(
                    "agent.desired = \"equilibrium\" needs protocol.layers = 0, found {layers}"
                );
                let hint = "with integral layers an equilibrium must make every agent's coupling sum zero, which has no isolated solution in general; use layers = 0, or desired = \"zero\" with f_i(0, t) = 0";
                ctx.error("agent.desired", at, msg, Some(hint.to_string()));
            }
            if let Some(k) = agent.dynamics.iter().position(|f| f.depends_on(Var::T)) {
                let msg = format!(
                    "agent.desired = \"equilibrium\" needs dynamics that do not depend on t, but agent.dynamics[{k}] does"
                );
                ctx.error("agent.desired", at, msg, None);
            }
        }
        Desired::Zero => {
            if let Some((k, i, range)) = nonzero_at_origin(agent, agents, &ctx.decimals) {
                let msg = format!(
                    "agent.desired = \"zero\" needs f_i(0, t) = 0 for every t, but component {} of agent {i}'s dynamics is {range} at x = 0",
                    k + 1
                );
                let hint = "use desired = \"equilibrium\" (computed and verified), or dynamics that vanish at 0";
                ctx.error("agent.desired", at, msg, Some(hint.to_string()));
            }
        }
    }
}

/// The first component k and agent i with f_i(0, t) not proven 0 for every t >= 0, with the
/// enclosure found.
fn nonzero_at_origin(
    agent: &CustomAgent,
    agents: usize,
    decimals: &super::Decimals,
) -> Option<(usize, usize, String)> {
    let n = agent.dynamics.len();
    let mut env = vec![crate::interval::Interval::ZERO; 2 + n];
    env[1] = crate::interval::Interval::new(0.0, f64::INFINITY);
    let (_, first) = agent.groups(agents, decimals);
    for i in first {
        for (k, f) in agent.dynamics_of(i, decimals).iter().enumerate() {
            let range = f.tight_range_env(&env, crate::expr::Tolerance::default());
            match range {
                Ok(r) if r.enclosure.is_point() && r.enclosure.contains(0.0) => {}
                Ok(r) => return Some((k, i, expression::show(r.enclosure))),
                Err(e) => return Some((k, i, format!("not known ({e})"))),
            }
        }
    }
    None
}

/// Without a state box the Jacobian of f_i is enclosed over all of R^n, whatever x*: an entry
/// unbounded there (the certifier's rule, [`crate::jacobian::dynamics_jacobian`]) is bad
/// input, reported at its expression. One check per set of parameter values.
fn unbounded_jacobian(
    ctx: &mut Ctx<'_>,
    agent: &CustomAgent,
    table: &Table,
    layers: usize,
    agents: usize,
) {
    let n = agent.dynamics.len();
    let (_, first) = agent.groups(agents, &ctx.decimals);
    let everywhere = vec![crate::interval::Interval::ENTIRE; n];
    for i in first {
        let fs = agent.dynamics_of(i, &ctx.decimals);
        if let Err(crate::jacobian::JacobianError::Dynamics {
            component,
            entry,
            expression,
            agent,
            enclosure,
            ..
        }) = crate::jacobian::dynamics_jacobian(&fs, &everywhere, i, None, layers)
        {
            let field = format!("agent.dynamics[{component}]");
            let at = match table.get("dynamics").map(|d| &d.value) {
                Some(Value::Array(items)) => items.get(component),
                _ => None,
            };
            let Some(at) = at.or_else(|| table.get("dynamics")) else {
                return;
            };
            let msg = format!(
                "the Jacobian entry {entry} = {expression} of agent {agent}'s dynamics is unbounded or undefined on all of R^n (enclosure {enclosure}); the certificate needs it bounded"
            );
            let hint = "set agent.state_box to certify locally, where it is bounded".to_string();
            ctx.error(&field, at, msg, Some(hint));
            return;
        }
    }
}
