//! `[topology]`: the graph family or explicit edge list, geometry scale and leader links.

use std::collections::{HashMap, HashSet};

use super::csv::CsvMatrix;
use super::reader::{nearest, Ctx};
use super::tree::{Node, Table, Value};
use super::types::{LeaderLinks, Topology, TopologyKind};

/// Largest number of agents a spec may describe (a circles family of K = 4999 circles holds
/// 2K(K+1) = 49,990,000 agents).
pub const MAX_AGENTS: usize = 50_000_000;

const ALL_FIELDS: &[&str] = &[
    "kind", "circles", "agents", "rows", "cols", "edges", "weights", "delays", "spacing", "leader",
];

const KINDS: &[(&str, &[&str])] = &[
    (
        "circles",
        &["kind", "circles", "spacing", "leader", "delays"],
    ),
    ("ring", &["kind", "agents", "spacing", "leader", "delays"]),
    ("path", &["kind", "agents", "spacing", "leader", "delays"]),
    (
        "grid",
        &["kind", "rows", "cols", "spacing", "leader", "delays"],
    ),
    (
        "edges",
        &[
            "kind", "agents", "edges", "weights", "delays", "spacing", "leader",
        ],
    ),
];

const KIND_HINT: &str = "kind = \"circles\" | \"ring\" | \"path\" | \"grid\" | \"edges\"";

/// Default `spacing`, metres.
pub const DEFAULT_SPACING: f64 = 1.0;

/// What [`read`] returns: the topology, its agent count, and the links' delays when
/// `topology.delays` is given (completed once `protocol.delay` is known).
pub(crate) type Read<'n> = (Topology, usize, Option<super::delays::Pending<'n>>);

/// Reads `[topology]` (`node` is the table). Returns the topology (without its links'
/// delays), its agent count and the pending delays.
pub(crate) fn read<'n>(ctx: &mut Ctx<'_>, node: &'n Node) -> Option<Read<'n>> {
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
    let (kind, weights) = match kind {
        Some((k, w)) => (Some(k), w),
        None => (None, None),
    };
    let agents = kind.as_ref().map(agent_count);
    let leader = match (table.get("leader"), agents) {
        (None, _) => Some(LeaderLinks::All),
        (Some(n), agents) => leader(ctx, n, agents),
    };
    let (kind, spacing, agents) = (kind?, spacing?, agents?);
    let delays = match table.get("delays") {
        Some(n) => {
            let links = links(&kind, spacing)?;
            let explicit = matches!(kind, TopologyKind::Edges { .. });
            Some(super::delays::read(ctx, n, links, agents, explicit)?)
        }
        None => None,
    };
    Some((
        Topology {
            kind,
            spacing,
            leader: leader?,
            weights,
            delays: None,
        },
        agents,
        delays,
    ))
}

/// The links (i hears j) of a topology: the listed edges in their order, a family's row by
/// row.
fn links(kind: &TopologyKind, spacing: f64) -> Option<Vec<(usize, usize)>> {
    if let TopologyKind::Edges { edges, .. } = kind {
        return Some(edges.clone());
    }
    let topology = Topology {
        kind: kind.clone(),
        spacing,
        leader: LeaderLinks::None,
        weights: None,
        delays: None,
    };
    let net = crate::network::Network::build(&topology).ok()?;
    let graph = net.graph();
    Some(
        (0..graph.agents())
            .flat_map(|i| graph.neighbours(i).iter().map(move |&j| (i, j as usize)))
            .collect(),
    )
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

/// The kind and, for explicit edges, the weights (one per edge, `None` for unit weights).
fn read_kind(
    ctx: &mut Ctx<'_>,
    kind: &str,
    table: &Table,
    at: &Node,
) -> Option<(TopologyKind, Option<Vec<f64>>)> {
    match kind {
        "edges" => edges(ctx, table, at),
        _ => family(ctx, kind, table, at).map(|k| (k, None)),
    }
}

fn family(ctx: &mut Ctx<'_>, kind: &str, table: &Table, at: &Node) -> Option<TopologyKind> {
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
        // "grid"
        _ => {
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

/// `kind = "edges"`: `edges = [[i, j], ...]` (i hears j), `agents` optional, and `weights`:
/// one number per edge, or `{ csv = "w.csv" }`, an N x N matrix whose nonzero entries are
/// the edges (then `edges` may be omitted; when given, it must list exactly those).
fn edges(ctx: &mut Ctx<'_>, table: &Table, at: &Node) -> Option<(TopologyKind, Option<Vec<f64>>)> {
    let hint = "edges = [[i, j], ...], where [i, j] means agent i hears agent j";
    let given = match table.get("agents") {
        Some(n) => {
            let count = ctx.count("topology.agents", n, 2)?;
            Some(capped(ctx, "topology.agents", n, count)?)
        }
        None => None,
    };
    let matrix = match table.get("weights") {
        Some(n) if matches!(n.value, Value::Table(_)) => {
            Some((n, weight_matrix(ctx, n, given, at)?))
        }
        _ => None,
    };
    if let Some((node, m)) = &matrix {
        if table.get("edges").is_none() {
            // The edges are the nonzero entries row by row; so are the weights' fields.
            for (k, e) in m.entries.iter().enumerate() {
                ctx.decimals
                    .record(&format!("topology.weights[{k}]"), e.enclosure);
            }
            let kind = TopologyKind::Edges {
                agents: m.size,
                edges: m.entries.iter().map(|e| (e.row, e.col)).collect(),
            };
            return Some((kind, Some(m.entries.iter().map(|e| e.value).collect())))
                .filter(|_| !no_edges(ctx, node, m));
        }
    }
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
    let agents = match (given, &matrix) {
        (_, Some((_, m))) => m.size,
        (Some(a), None) => a,
        (None, None) if max_index >= MAX_AGENTS => {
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
        (None, None) => max_index + 1,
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
    let weights = match (&matrix, table.get("weights")) {
        (Some((node, m)), _) => matrix_weights(ctx, node, m, &pairs),
        (None, Some(n)) => inline_weights(ctx, n, pairs.len()),
        (None, None) => Some(None),
    };
    let weights = weights?;
    ok.then(|| {
        let edges = pairs.iter().map(|(i, j, _)| (*i, *j)).collect();
        (TopologyKind::Edges { agents, edges }, weights)
    })
}

/// `weights = { csv = "w.csv" }`: the matrix, `expected` x `expected` when `topology.agents`
/// is given. Its inexact decimals are recorded as `topology.weights[k]`, k counting the
/// nonzero entries row by row (the order of the edges it defines).
fn weight_matrix(
    ctx: &mut Ctx<'_>,
    node: &Node,
    expected: Option<usize>,
    at: &Node,
) -> Option<CsvMatrix> {
    let (path, shown) = ctx.csv_file("topology.weights", node)?;
    let Some(expected) = expected else {
        let msg = "topology.weights = { csv = ... } needs topology.agents = N: the matrix is N x N";
        ctx.error("topology.agents", at, msg, None);
        return None;
    };
    match super::csv::read_matrix(&path, &shown, expected) {
        Ok(m) => Some(m),
        Err(e) => {
            let hint = "an N x N matrix, entry (row i, column j) = w_ij, 0 for no edge; comma-separated as MATLAB's writematrix writes it";
            ctx.error(
                "topology.weights",
                node,
                e.to_string(),
                Some(hint.to_string()),
            );
            None
        }
    }
}

/// A matrix without a nonzero entry defines no network: reported, `true`.
fn no_edges(ctx: &mut Ctx<'_>, node: &Node, m: &CsvMatrix) -> bool {
    if m.entries.is_empty() {
        let msg = "topology.weights has no nonzero entry; a network needs at least one edge";
        ctx.error("topology.weights", node, msg, None);
    }
    m.entries.is_empty()
}

/// The matrix's weights in the order of the listed edges, which must be exactly its nonzero
/// entries.
fn matrix_weights(
    ctx: &mut Ctx<'_>,
    node: &Node,
    m: &CsvMatrix,
    pairs: &[(usize, usize, &Node)],
) -> Option<Option<Vec<f64>>> {
    let by_edge: HashMap<(usize, usize), usize> = m
        .entries
        .iter()
        .enumerate()
        .map(|(k, e)| ((e.row, e.col), k))
        .collect();
    let mut weights = Vec::with_capacity(pairs.len());
    let mut ok = true;
    for (e, (i, j, item)) in pairs.iter().enumerate() {
        match by_edge.get(&(*i, *j)) {
            Some(&k) => weights.push(m.entries[k].value),
            None => {
                let msg = format!("edge [{i}, {j}] has weight 0 in the matrix topology.weights (row {}, column {})", i + 1, j + 1);
                let hint = "omit topology.edges: the matrix's nonzero entries are the edges";
                ctx.error(
                    &format!("topology.edges[{e}]"),
                    item,
                    msg,
                    Some(hint.to_string()),
                );
                ok = false;
            }
        }
    }
    if ok && pairs.len() != m.entries.len() {
        let listed: HashSet<(usize, usize)> = pairs.iter().map(|(i, j, _)| (*i, *j)).collect();
        let extra = m
            .entries
            .iter()
            .find(|e| !listed.contains(&(e.row, e.col)))?;
        let msg = format!(
            "the matrix topology.weights has the nonzero entry (row {}, column {}) = {}, but topology.edges does not list [{}, {}]",
            extra.row + 1,
            extra.col + 1,
            extra.value,
            extra.row,
            extra.col
        );
        let hint = "omit topology.edges: the matrix's nonzero entries are the edges";
        ctx.error("topology.weights", node, msg, Some(hint.to_string()));
        ok = false;
    }
    // Record the enclosures in the listed order.
    for (k, (i, j, _)) in pairs.iter().enumerate() {
        if let Some(&e) = by_edge.get(&(*i, *j)) {
            ctx.decimals
                .record(&format!("topology.weights[{k}]"), m.entries[e].enclosure);
        }
    }
    ok.then_some(Some(weights))
}

/// `weights = [w, ...]`: one nonzero number per listed edge.
fn inline_weights(ctx: &mut Ctx<'_>, node: &Node, edges: usize) -> Option<Option<Vec<f64>>> {
    let list = ctx.array(
        "topology.weights",
        node,
        "an array with one weight per edge, or { csv = \"w.csv\" }",
    )?;
    if list.len() != edges {
        let msg = format!(
            "topology.weights has {} entries but topology.edges lists {edges} edges; give one weight per edge",
            list.len()
        );
        ctx.error("topology.weights", node, msg, None);
        return None;
    }
    let mut out = Vec::with_capacity(list.len());
    let mut ok = true;
    for (k, item) in list.iter().enumerate() {
        let field = format!("topology.weights[{k}]");
        match ctx.number(&field, item) {
            Some(w) if w != 0.0 => out.push(w),
            Some(_) => {
                let msg = format!("{field} is 0; a weight of 0 means no edge");
                ctx.error(
                    &field,
                    item,
                    msg,
                    Some("remove the edge, or give it a nonzero weight".to_string()),
                );
                ok = false;
            }
            None => ok = false,
        }
    }
    ok.then_some(Some(out))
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
