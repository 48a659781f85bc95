//! `topology.delays`: a delay tau_ij per communication link (DESIGN.md, "General networks:
//! spec version 2 additions"). Either inline, one per listed edge of `kind = "edges"`, each a
//! number of seconds or `{ expr, max }`, or `{ csv = "tau.csv" }`, an N x N matrix for any
//! topology: entry (row i, column j) = tau_ij of the link on which agent i hears agent j,
//! 0 for a link that takes `protocol.delay`.
//!
//! Links whose delays are all the same constant are the single-delay protocol: the spec then
//! holds that delay as `protocol.delay` and no per-link delays, so its output is that of the
//! single-delay spec, byte for byte.

use std::collections::HashMap;

use super::reader::Ctx;
use super::tree::{Node, Value};
use super::types::{Delay, LinkDelays, Protocol};
use crate::interval::Interval;

const MATRIX_HINT: &str = "an N x N matrix, entry (row i, column j) = tau_ij in seconds for the link on which agent i hears agent j, 0 for a link that takes protocol.delay; comma-separated as MATLAB's writematrix writes it";

/// The links' delays as read, before the default `protocol.delay` is known.
pub(crate) struct Pending<'n> {
    node: &'n Node,
    links: Vec<(usize, usize)>,
    /// `None`: the link takes `protocol.delay`.
    delays: Vec<Option<Delay>>,
    file: Option<String>,
}

/// Reads `topology.delays` (`node`) for the network's links (i hears j) in their order;
/// `explicit` when they are the spec's own edge list (an inline list needs one).
pub(crate) fn read<'n>(
    ctx: &mut Ctx<'_>,
    node: &'n Node,
    links: Vec<(usize, usize)>,
    agents: usize,
    explicit: bool,
) -> Option<Pending<'n>> {
    match &node.value {
        Value::Array(items) if explicit => inline(ctx, node, items, links),
        Value::Array(_) => {
            let msg = "an inline topology.delays lists one delay per edge of kind = \"edges\"; a family's links have no list order";
            let hint = "give { csv = \"tau.csv\" }, an N x N matrix of the link delays";
            ctx.error("topology.delays", node, msg, Some(hint.to_string()));
            None
        }
        Value::Table(_) => matrix(ctx, node, links, agents),
        _ => {
            ctx.wrong_type(
                "topology.delays",
                node,
                "an array with one delay per edge, or { csv = \"tau.csv\" }",
            );
            None
        }
    }
}

/// `delays = [0.04, { expr = "...", max = 0.3 }, ...]`: one per listed edge.
fn inline<'n>(
    ctx: &mut Ctx<'_>,
    node: &'n Node,
    items: &[Node],
    links: Vec<(usize, usize)>,
) -> Option<Pending<'n>> {
    if items.len() != links.len() {
        let msg = format!(
            "topology.delays has {} entries but the network has {} edges; give one delay per edge, in the order of topology.edges",
            items.len(),
            links.len()
        );
        ctx.error("topology.delays", node, msg, None);
        return None;
    }
    let mut delays = Vec::with_capacity(items.len());
    for (k, item) in items.iter().enumerate() {
        delays.push(super::protocol::delay(
            ctx,
            &format!("topology.delays[{k}]"),
            item,
        ));
    }
    let delays: Option<Vec<Option<Delay>>> = delays.into_iter().map(|d| d.map(Some)).collect();
    Some(Pending {
        node,
        links,
        delays: delays?,
        file: None,
    })
}

/// `delays = { csv = "tau.csv" }`: every nonzero entry lies on a link.
fn matrix<'n>(
    ctx: &mut Ctx<'_>,
    node: &'n Node,
    links: Vec<(usize, usize)>,
    agents: usize,
) -> Option<Pending<'n>> {
    let (path, shown) = ctx.csv_file("topology.delays", node)?;
    let m = match super::csv::read_matrix(&path, &shown, agents) {
        Ok(m) => m,
        Err(e) => {
            ctx.error(
                "topology.delays",
                node,
                e.to_string(),
                Some(MATRIX_HINT.to_string()),
            );
            return None;
        }
    };
    let index: HashMap<(usize, usize), usize> =
        links.iter().enumerate().map(|(k, &l)| (l, k)).collect();
    let mut delays = vec![None; links.len()];
    for e in &m.entries {
        let at = format!("{shown}, row {}, column {}", e.row + 1, e.col + 1);
        let Some(&k) = index.get(&(e.row, e.col)) else {
            let msg = format!(
                "{at}: a delay of {} s on a pair that is no link: agent {} does not hear agent {}",
                e.value, e.row, e.col
            );
            let hint = "write 0 where there is no link, or add the edge to the topology";
            ctx.error("topology.delays", node, msg, Some(hint.to_string()));
            return None;
        };
        if e.value < 0.0 {
            let msg = format!("{at}: the delay {} s is negative", e.value);
            ctx.error(
                "topology.delays",
                node,
                msg,
                Some("a delay is a number of seconds >= 0".to_string()),
            );
            return None;
        }
        ctx.decimals
            .record(&format!("topology.delays[{k}]"), e.enclosure);
        delays[k] = Some(Delay::Constant(e.value));
    }
    Some(Pending {
        node,
        links,
        delays,
        file: Some(shown),
    })
}

/// Gives every link without its own delay `protocol.delay` (an error when the spec omits
/// it), and returns the links' delays, or `None` when they are all one constant: that
/// constant becomes `protocol.delay`, as the single-delay spec writes it. Without
/// `protocol.delay`, the protocol's delay is set to the links' tau_max.
pub(crate) fn complete(
    ctx: &mut Ctx<'_>,
    pending: Pending<'_>,
    protocol: &mut Protocol,
    delay_given: bool,
) -> Option<Option<LinkDelays>> {
    let Pending {
        node,
        links,
        delays,
        file,
    } = pending;
    let default_field = match protocol.delay {
        Delay::Constant(_) => "protocol.delay",
        Delay::Varying { .. } => "protocol.delay.max",
    };
    let default_enclosure = ctx.decimals.enclose(default_field, protocol.delay.max());
    let mut complete = Vec::with_capacity(delays.len());
    for (k, d) in delays.into_iter().enumerate() {
        match d {
            Some(d) => complete.push(d),
            None if delay_given => {
                let field = match protocol.delay {
                    Delay::Constant(_) => format!("topology.delays[{k}]"),
                    Delay::Varying { .. } => format!("topology.delays[{k}].max"),
                };
                ctx.decimals.record(&field, default_enclosure);
                complete.push(protocol.delay.clone());
            }
            None => {
                let (i, j) = links[k];
                let msg = format!(
                    "the link on which agent {i} hears agent {j} has no delay: its entry (row {}, column {}) is 0 and protocol.delay is not set",
                    i + 1,
                    j + 1
                );
                let hint = "give it a positive entry, or set protocol.delay, the delay of every link without its own";
                ctx.error("topology.delays", node, msg, Some(hint.to_string()));
                return None;
            }
        }
    }
    let delays = LinkDelays {
        links,
        delays: complete,
        file,
    };
    if let Some(v) = single_constant(&delays.delays) {
        let mut hull: Option<Interval> = None;
        for k in 0..delays.delays.len() {
            let e = ctx.decimals.enclose(&delays.field(k), v);
            hull = Some(hull.map_or(e, |h| h.hull(e)));
        }
        ctx.decimals.remove_prefix("topology.delays[");
        ctx.decimals.remove("protocol.delay");
        ctx.decimals.remove("protocol.delay.max");
        ctx.decimals
            .record("protocol.delay", hull.unwrap_or(Interval::point(v)));
        protocol.delay = Delay::Constant(v);
        return Some(None);
    }
    if !delay_given {
        protocol.delay = Delay::Constant(delays.max());
    }
    Some(Some(delays))
}

/// The one value of delays that are all the same constant (bit for bit).
fn single_constant(delays: &[Delay]) -> Option<f64> {
    let mut value = None;
    for d in delays {
        match (d, value) {
            (Delay::Constant(v), None) => value = Some(*v),
            (Delay::Constant(v), Some(w)) if v.to_bits() == f64::to_bits(w) => {}
            _ => return None,
        }
    }
    value
}
