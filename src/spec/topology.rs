//! `[topology]`: the graph family or explicit edge list, geometry scale and leader links.

use std::collections::{HashMap, HashSet};

use super::reader::{nearest, Ctx};
use super::tree::{Node, Table, Value};
use super::types::{LeaderLinks, Topology, TopologyKind};

/// Largest number of agents a spec may describe (a circles family of K = 4999 circles holds
/// 2K(K+1) = 49,990,000 agents).
pub const MAX_AGENTS: usize = 50_000_000;

const ALL_FIELDS: &[&str] = &[
    "kind", "circles", "agents", "rows", "cols", "edges", "spacing", "leader",
];

const KINDS: &[(&str, &[&str])] = &[
    ("circles", &["kind", "circles", "spacing", "leader"]),
    ("ring", &["kind", "agents", "spacing", "leader"]),
    ("path", &["kind", "agents", "spacing", "leader"]),
    ("grid", &["kind", "rows", "cols", "spacing", "leader"]),
    ("edges", &["kind", "agents", "edges", "spacing", "leader"]),
];

const KIND_HINT: &str = "kind = \"circles\" | \"ring\" | \"path\" | \"grid\" | \"edges\"";

/// Default `spacing`, metres.
pub const DEFAULT_SPACING: f64 = 1.0;

/// Reads `[topology]` (`node` is the table). Returns the topology and its agent count.
pub(crate) fn read(ctx: &mut Ctx<'_>, node: &Node) -> Option<(Topology, usize)> {
    let table = ctx.table("topology", node, "a table ([topology])")?;
    ctx.check_fields("topology", "in [topology]", table, ALL_FIELDS);

    let kind_name = match ctx.require("topology", "in [topology]", table, node, "kind", KIND_HINT) {
        Some(k) => kind_name(ctx, k),
        None => None,
    };
    let spacing = match table.get("spacing") {
        Some(n) => ctx.number_where("topology.spacing", n, "> 0 (metres)", |v| v > 0.0, None),
        None => Some(DEFAULT_SPACING),
    };
    let (kind_name, valid) = kind_name?;
    for (key, _) in &table.entries {
        let name = key.name.as_str();
        if ALL_FIELDS.contains(&name) && !valid.contains(&name) {
            ctx.error_key(
                &format!("topology.{name}"),
                key,
                format!("field `{name}` does not apply to kind = \"{kind_name}\""),
                Some(format!(
                    "kind = \"{kind_name}\" takes: {}",
                    valid.join(", ")
                )),
            );
        }
    }
    let kind = read_kind(ctx, kind_name, table, node);
    let agents = kind.as_ref().map(agent_count);
    let leader = match (table.get("leader"), agents) {
        (None, _) => Some(LeaderLinks::All),
        (Some(n), agents) => leader(ctx, n, agents),
    };
    Some((
        Topology {
            kind: kind?,
            spacing: spacing?,
            leader: leader?,
        },
        agents?,
    ))
}

fn kind_name(ctx: &mut Ctx<'_>, node: &Node) -> Option<(&'static str, &'static [&'static str])> {
    let choices: Vec<(&str, usize)> = KINDS
        .iter()
        .enumerate()
        .map(|(i, (n, _))| (*n, i))
        .collect();
    let i = ctx.choice("topology.kind", node, &choices)?;
    Some(KINDS[i])
}

/// Number of agents of a topology.
pub(crate) fn agent_count(kind: &TopologyKind) -> usize {
    match kind {
        TopologyKind::Circles { circles } => 2 * circles * (circles + 1),
        TopologyKind::Ring { agents } | TopologyKind::Path { agents } => *agents,
        TopologyKind::Grid { rows, cols } => rows * cols,
        TopologyKind::Edges { agents, .. } => *agents,
    }
}

fn read_kind(ctx: &mut Ctx<'_>, kind: &str, table: &Table, at: &Node) -> Option<TopologyKind> {
    let label = "in [topology]";
    let field = |ctx: &mut Ctx<'_>, name: &str, min: u64, hint: &str| -> Option<u64> {
        let n = ctx.require("topology", label, table, at, name, hint)?;
        ctx.count(&format!("topology.{name}"), n, min)
    };
    match kind {
        "circles" => {
            let k = field(
                ctx,
                "circles",
                1,
                "circles = K, the number of circles (K >= 1)",
            )?;
            // 2K(K+1) <= MAX_AGENTS  <=>  K <= 4999.
            let agents = k.checked_add(1).and_then(|k1| k1.checked_mul(2 * k));
            let node = table.get("circles")?;
            let circles = usize::try_from(k).ok();
            match (agents, circles) {
                (Some(a), Some(circles)) if a <= MAX_AGENTS as u64 => {
                    Some(TopologyKind::Circles { circles })
                }
                _ => {
                    too_many(
                        ctx,
                        "topology.circles",
                        node,
                        &format!(
                            "{k} circles hold 2K(K+1) = {} agents",
                            display_product(agents)
                        ),
                    );
                    None
                }
            }
        }
        "ring" | "path" => {
            let min = if kind == "ring" { 3 } else { 2 };
            let hint = format!("agents = N, the number of agents (N >= {min})");
            let n = field(ctx, "agents", min, &hint)?;
            let agents = capped(ctx, "topology.agents", table.get("agents")?, n)?;
            Some(if kind == "ring" {
                TopologyKind::Ring { agents }
            } else {
                TopologyKind::Path { agents }
            })
        }
        "grid" => {
            let rows = field(ctx, "rows", 1, "rows = R, cols = C with R*C >= 2");
            let cols = field(ctx, "cols", 1, "rows = R, cols = C with R*C >= 2");
            let (rows, cols) = (rows?, cols?);
            let product = rows.checked_mul(cols);
            match product {
                Some(p) if p < 2 => {
                    ctx.error(
                        "topology.rows",
                        table.get("rows")?,
                        "a 1 x 1 grid has a single agent; a network needs at least 2 (rows * cols >= 2)",
                        None,
                    );
                    None
                }
                Some(p) if p <= MAX_AGENTS as u64 => Some(TopologyKind::Grid {
                    rows: usize::try_from(rows).ok()?,
                    cols: usize::try_from(cols).ok()?,
                }),
                _ => {
                    let msg = format!(
                        "a {rows} x {cols} grid holds {} agents",
                        display_product(product)
                    );
                    too_many(ctx, "topology.cols", table.get("cols")?, &msg);
                    None
                }
            }
        }
        _ => edges(ctx, table, at),
    }
}

fn display_product(p: Option<u64>) -> String {
    p.map_or("more than 2^64".to_string(), |p| p.to_string())
}

fn too_many(ctx: &mut Ctx<'_>, field: &str, node: &Node, what: &str) {
    ctx.error(
        field,
        node,
        format!("{what}, more than the limit of {MAX_AGENTS}"),
        None,
    );
}

fn capped(ctx: &mut Ctx<'_>, field: &str, node: &Node, n: u64) -> Option<usize> {
    if n > MAX_AGENTS as u64 {
        too_many(ctx, field, node, &format!("{n} agents"));
        return None;
    }
    usize::try_from(n).ok()
}

/// `kind = "edges"`: `edges = [[i, j], ...]` (i hears j), `agents` optional.
fn edges(ctx: &mut Ctx<'_>, table: &Table, at: &Node) -> Option<TopologyKind> {
    let hint = "edges = [[i, j], ...], where [i, j] means agent i hears agent j";
    let given = match table.get("agents") {
        Some(n) => {
            let count = ctx.count("topology.agents", n, 2)?;
            Some(capped(ctx, "topology.agents", n, count)?)
        }
        None => None,
    };
    let list_node = ctx.require("topology", "in [topology]", table, at, "edges", hint)?;
    let list = ctx.array("topology.edges", list_node, "an array of [i, j] pairs")?;
    if list.is_empty() {
        ctx.error(
            "topology.edges",
            list_node,
            "topology.edges is empty; a network needs at least one edge",
            Some(hint.to_string()),
        );
        return None;
    }
    let mut pairs: Vec<(usize, usize, &Node)> = Vec::with_capacity(list.len());
    let mut ok = true;
    for (e, item) in list.iter().enumerate() {
        let field = format!("topology.edges[{e}]");
        match pair(ctx, &field, item) {
            Some((i, j)) => pairs.push((i, j, item)),
            None => ok = false,
        }
    }
    let max_index = pairs.iter().map(|(i, j, _)| *i.max(j)).max().unwrap_or(0);
    let agents = match given {
        Some(a) => a,
        None if max_index >= MAX_AGENTS => {
            let (_, _, node) = pairs.iter().find(|(i, j, _)| *i.max(j) == max_index)?;
            too_many(
                ctx,
                "topology.edges",
                node,
                &format!(
                    "agent index {max_index} implies {} agents",
                    max_index as u128 + 1
                ),
            );
            return None;
        }
        None => max_index + 1,
    };
    let mut first_seen: HashMap<(usize, usize), usize> = HashMap::new();
    for (e, (i, j, node)) in pairs.iter().enumerate() {
        let field = format!("topology.edges[{e}]");
        if let Some(missing) = [*i, *j].into_iter().find(|&a| a >= agents) {
            let msg = format!(
                "edge [{i}, {j}]: agent {missing} does not exist; agents are 0..={}",
                agents - 1
            );
            let hint = "raise topology.agents or fix the edge".to_string();
            ctx.error(&field, node, msg, Some(hint));
            ok = false;
        } else if i == j {
            ctx.error(
                &field,
                node,
                format!("edge [{i}, {j}] is a self-loop; an agent does not hear itself"),
                None,
            );
            ok = false;
        } else if let Some(first) = first_seen.get(&(*i, *j)) {
            let msg = format!("edge [{i}, {j}] is listed twice (first as topology.edges[{first}])");
            ctx.error(&field, node, msg, None);
            ok = false;
        } else {
            first_seen.insert((*i, *j), e);
        }
    }
    ok.then(|| TopologyKind::Edges {
        agents,
        edges: pairs.iter().map(|(i, j, _)| (*i, *j)).collect(),
    })
}

/// One edge `[i, j]`.
fn pair(ctx: &mut Ctx<'_>, field: &str, node: &Node) -> Option<(usize, usize)> {
    match &node.value {
        Value::Array(ij) if ij.len() == 2 => {
            let i = ctx.index(&format!("{field}[0]"), &ij[0]);
            let j = ctx.index(&format!("{field}[1]"), &ij[1]);
            Some((i?, j?))
        }
        Value::Array(ij) => {
            let msg = format!(
                "{field} must be a pair [i, j] of agent indices, found {} entries",
                ij.len()
            );
            ctx.error(field, node, msg, None);
            None
        }
        _ => {
            ctx.wrong_type(field, node, "a pair [i, j] of agent indices");
            None
        }
    }
}

/// `leader = "all" | "none" | [indices]`, indices checked against the agent count when known.
fn leader(ctx: &mut Ctx<'_>, node: &Node, agents: Option<usize>) -> Option<LeaderLinks> {
    let expected = "\"all\", \"none\" or an array of agent indices";
    match &node.value {
        Value::Str(s) if s == "all" => Some(LeaderLinks::All),
        Value::Str(s) if s == "none" => Some(LeaderLinks::None),
        Value::Str(s) => {
            let hint = nearest(s, &["all", "none"]).map(|n| format!("did you mean \"{n}\"?"));
            ctx.error(
                "topology.leader",
                node,
                format!("topology.leader must be {expected}, found \"{s}\""),
                hint,
            );
            None
        }
        Value::Array(items) => {
            let mut out = Vec::with_capacity(items.len());
            let mut seen = HashSet::new();
            let mut ok = true;
            for (k, item) in items.iter().enumerate() {
                let field = format!("topology.leader[{k}]");
                let Some(i) = ctx.agent(&field, item, agents) else {
                    ok = false;
                    continue;
                };
                if !seen.insert(i) {
                    ctx.error(
                        &field,
                        item,
                        format!("topology.leader lists agent {i} twice"),
                        None,
                    );
                    ok = false;
                } else {
                    out.push(i);
                }
            }
            out.sort_unstable();
            (ok && agents.is_some()).then_some(if out.is_empty() {
                LeaderLinks::None
            } else {
                LeaderLinks::Agents(out)
            })
        }
        _ => {
            ctx.wrong_type("topology.leader", node, expected);
            None
        }
    }
}
