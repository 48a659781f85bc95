//! Topologies and families: the communication graph (who hears whom), the leader links l_i,
//! the desired positions x_i* of the formation, and the local neighbourhood classes that make a
//! certificate hold for every number of agents.
//!
//! A [`Network`] is built once from the validated [`Topology`]; the graph is stored as
//! in-neighbour lists N_i in [`Csr`] form, with no allocation per agent.

mod classes;
mod csr;
mod distance;
mod families;
mod order;
mod sizing;

pub use classes::{family_classes, AgentClass, ClassInfo};
pub use csr::{Csr, DegreeStats};
pub use distance::{distances_from, max_per_distance};
pub use families::circles_ties;
pub use order::{bandwidth, reverse_cuthill_mckee, Order};
pub use sizing::{Sizing, MAX_CIRCLES, MAX_FAMILY_AGENTS, MAX_SIDE};

use std::collections::HashMap;

use crate::spec::{Delay, LeaderLinks, LinkDelays, Topology, TopologyKind};

/// Largest number of agents [`Network::build`] accepts. At 3 edges per agent a network costs
/// roughly 50 bytes per agent (graph, positions, circle index), so this cap keeps one network
/// in the low gigabytes.
pub const MAX_AGENTS: usize = 50_000_000;

/// What the spec's validation cannot know about a topology (its size against memory), and a
/// defensive re-check of the validated invariants for callers that bypass `spec`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum NetworkError {
    /// More agents than [`MAX_AGENTS`].
    #[error(
        "topology `{topology}` has {agents} agents, more than the {max} this tool builds in \
         memory; a family certificate (circles, ring, path, grid) already holds for every \
         number of agents, so certify a smaller instance of the family"
    )]
    TooManyAgents {
        /// The family and its size, e.g. "grid 10000 x 10000".
        topology: String,
        /// Number of agents asked for (saturated at `u128::MAX`).
        agents: u128,
        /// [`MAX_AGENTS`].
        max: usize,
    },
    /// A topology without agents (0 circles, 0 rows, ...).
    #[error("topology `{topology}` has no agents; it needs at least one")]
    NoAgents {
        /// The family and its size.
        topology: String,
    },
    /// Weights that are not one per explicit edge.
    #[error("{weights} weights for a network with {edges} edges; weights are given one per explicit edge")]
    Weights {
        /// Number of weights given.
        weights: usize,
        /// Number of edges.
        edges: usize,
    },
    /// Link delays that are not one per edge of this network (the spec's for another size).
    #[error("{links} link delays for a network with {edges} edges; topology.delays gives one delay per link of the network it was written for")]
    Delays {
        /// Number of links given.
        links: usize,
        /// Number of edges.
        edges: usize,
    },
    /// A ring needs N >= 3 so that i-1, i and i+1 are distinct.
    #[error(
        "a ring needs at least 3 agents, got {agents}: with fewer, agent i's neighbours i-1 and \
         i+1 coincide or are i itself; use kind = \"path\" instead"
    )]
    RingTooSmall {
        /// N as given.
        agents: usize,
    },
    /// `spacing` must be a finite number > 0.
    #[error("topology spacing must be a finite number > 0, got {spacing}")]
    BadSpacing {
        /// The value given.
        spacing: f64,
    },
    /// An explicit edge names an agent that does not exist.
    #[error("edge [{i}, {j}] names an agent outside 0..{agents}")]
    EdgeOutOfRange {
        /// The hearing agent of the edge.
        i: usize,
        /// The heard agent of the edge.
        j: usize,
        /// N.
        agents: usize,
    },
    /// An explicit edge `[i, i]`.
    #[error("edge [{i}, {i}] is a self-loop; an agent does not hear itself")]
    SelfLoop {
        /// The agent.
        i: usize,
    },
    /// The same edge listed twice.
    #[error("edge [{i}, {j}] is listed more than once")]
    DuplicateEdge {
        /// The hearing agent of the edge.
        i: usize,
        /// The heard agent of the edge.
        j: usize,
    },
    /// A leader link to an agent that does not exist.
    #[error("leader link to agent {agent}, outside 0..{agents}")]
    LeaderOutOfRange {
        /// The index given.
        agent: usize,
        /// N.
        agents: usize,
    },
}

/// A graph family, with its size. `None` in [`Network::family`] means explicit edges.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Family {
    /// K concentric circles (the seed formation).
    Circles {
        /// K.
        circles: usize,
    },
    /// N agents on a cycle.
    Ring {
        /// N.
        agents: usize,
    },
    /// N agents on a line.
    Path {
        /// N.
        agents: usize,
    },
    /// rows x cols lattice.
    Grid {
        /// Number of rows.
        rows: usize,
        /// Number of columns.
        cols: usize,
    },
}

/// One concrete network: graph N_i, leader links l_i and desired positions x_i*.
#[derive(Clone, Debug)]
pub struct Network {
    graph: Csr,
    /// Bit i of word i / 64 is l_i.
    leader: Vec<u64>,
    leader_count: usize,
    positions: Vec<[f64; 2]>,
    circle: Option<Vec<u32>>,
    family: Option<Family>,
    weights: Option<Weights>,
    delays: Option<Delays>,
}

/// The links' delays tau_ij of a network with `topology.delays`, in the order of the graph's
/// storage (entry s belongs to the s-th stored in-neighbour, as for [`Weights`]), as indices
/// into the distinct delays: a ring of N agents may have 2N links but one delay per link,
/// or a handful shared by all.
#[derive(Clone, Debug, PartialEq)]
pub struct Delays {
    /// The distinct delays: the constants ascending, then the time-varying ones in the
    /// order of their first link (two links share one when they write the same tau(t) and
    /// bound).
    pub distinct: Vec<Delay>,
    /// The index into `distinct` of each stored edge's delay.
    pub of_slot: Vec<u32>,
    /// The index k of the stored edge in the spec's links (`topology.delays[k]`).
    pub spec_index: Vec<usize>,
}

impl Delays {
    /// Orders the links' delays as `graph` stores its edges; `None` when the links are not
    /// exactly the graph's edges.
    fn arrange(graph: &Csr, links: &LinkDelays) -> Option<Delays> {
        let (offsets, cols) = graph.raw_parts();
        if links.links.len() != cols.len() {
            return None;
        }
        // The distinct delays, constants by their bits.
        let mut constants: Vec<f64> = links
            .delays
            .iter()
            .filter_map(|d| match d {
                Delay::Constant(v) => Some(*v),
                Delay::Varying { .. } => None,
            })
            .collect();
        constants.sort_by(f64::total_cmp);
        constants.dedup_by(|a, b| a.to_bits() == b.to_bits());
        let mut distinct: Vec<Delay> = constants.iter().map(|&v| Delay::Constant(v)).collect();
        let mut varying: HashMap<(String, u64), u32> = HashMap::new();
        let mut class = Vec::with_capacity(links.delays.len());
        for d in &links.delays {
            let c = match d {
                Delay::Constant(v) => constants.partition_point(|c| c.total_cmp(v).is_lt()),
                Delay::Varying { expr, max } => {
                    let next = distinct.len();
                    let c = *varying
                        .entry((expr.to_string(), max.to_bits()))
                        .or_insert(next as u32);
                    if c as usize == next {
                        distinct.push(d.clone());
                    }
                    c as usize
                }
            };
            class.push(u32::try_from(c).ok()?);
        }
        let mut of_slot = vec![u32::MAX; cols.len()];
        let mut spec_index = vec![0; cols.len()];
        for (k, &(i, j)) in links.links.iter().enumerate() {
            let row = cols.get(*offsets.get(i)?..*offsets.get(i + 1)?)?;
            let p = row.binary_search(&u32::try_from(j).ok()?).ok()?;
            of_slot[offsets[i] + p] = class[k];
            spec_index[offsets[i] + p] = k;
        }
        of_slot.iter().all(|&c| c != u32::MAX).then_some(Delays {
            distinct,
            of_slot,
            spec_index,
        })
    }

    /// tau_max, the largest bound of the distinct delays.
    pub fn max(&self) -> f64 {
        self.distinct.iter().map(Delay::max).fold(0.0, f64::max)
    }
}

/// The weights w_ij of a weighted network, in the order of the graph's storage: entry s
/// belongs to the s-th stored in-neighbour (`Csr::raw_parts`), row by row.
#[derive(Clone, Debug, PartialEq)]
pub struct Weights {
    /// w_ij per stored edge.
    pub values: Vec<f64>,
    /// The index k of the stored edge in the spec's edge list (`topology.weights[k]`).
    pub spec_index: Vec<usize>,
}

impl Weights {
    /// Orders the per-edge weights of `edges` as `graph` stores its edges.
    fn arrange(graph: &Csr, edges: &[(usize, usize)], weights: &[f64]) -> Weights {
        let (offsets, cols) = graph.raw_parts();
        let mut values = vec![0.0; cols.len()];
        let mut spec_index = vec![0; cols.len()];
        for (k, (&(i, j), &w)) in edges.iter().zip(weights).enumerate() {
            let row = &cols[offsets[i]..offsets[i + 1]];
            // Rows are sorted and edges unique (checked by `build`).
            if let Ok(p) = row.binary_search(&(j as u32)) {
                values[offsets[i] + p] = w;
                spec_index[offsets[i] + p] = k;
            }
        }
        Weights { values, spec_index }
    }
}

impl Network {
    /// Builds the network of a (validated) topology. O(N + E) time, memory linear in N + E.
    ///
    /// # Errors
    /// [`NetworkError::TooManyAgents`] above [`MAX_AGENTS`]; the other variants only for
    /// input that `spec` validation would have rejected.
    ///
    /// # Examples
    /// ```
    /// let spec = scalecert::spec::parse(include_str!("../../examples/seed.toml"), "seed.toml", &[])?;
    /// let net = scalecert::network::Network::build(&spec.topology)?;
    /// // The seed's 10 circles hold 2K(K+1) = 220 agents.
    /// assert_eq!(net.agents(), 220);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn build(t: &Topology) -> Result<Network, NetworkError> {
        if !(t.spacing.is_finite() && t.spacing > 0.0) {
            return Err(NetworkError::BadSpacing { spacing: t.spacing });
        }
        let (family, agents) = size(&t.kind)?;
        let layout = match &t.kind {
            TopologyKind::Circles { circles } => families::circles(*circles, t.spacing),
            TopologyKind::Ring { agents } => {
                if *agents < 3 {
                    return Err(NetworkError::RingTooSmall { agents: *agents });
                }
                families::ring(*agents, t.spacing)
            }
            TopologyKind::Path { agents } => families::path(*agents, t.spacing),
            TopologyKind::Grid { rows, cols } => families::grid(*rows, *cols, t.spacing),
            TopologyKind::Edges { agents, edges } => {
                check_edges(*agents, edges)?;
                let layout = families::edges(*agents, edges, t.spacing);
                check_duplicates(&layout.graph)?;
                layout
            }
        };
        debug_assert_eq!(layout.graph.agents(), agents);
        let (leader, leader_count) = leader_bits(agents, &t.leader)?;
        let weights = match (&t.kind, &t.weights) {
            (TopologyKind::Edges { edges, .. }, Some(w)) if w.len() == edges.len() => {
                Some(Weights::arrange(&layout.graph, edges, w))
            }
            (_, None) => None,
            (_, Some(w)) => {
                return Err(NetworkError::Weights {
                    weights: w.len(),
                    edges: layout.graph.edges(),
                })
            }
        };
        let delays = match &t.delays {
            Some(d) => Some(
                Delays::arrange(&layout.graph, d).ok_or(NetworkError::Delays {
                    links: d.links.len(),
                    edges: layout.graph.edges(),
                })?,
            ),
            None => None,
        };
        Ok(Network {
            weights,
            delays,
            graph: layout.graph,
            leader,
            leader_count,
            positions: layout.positions,
            circle: layout.circle,
            family,
        })
    }

    /// N, the number of agents.
    pub fn agents(&self) -> usize {
        self.graph.agents()
    }

    /// The in-neighbour graph: row i is N_i.
    pub fn graph(&self) -> &Csr {
        &self.graph
    }

    /// l_i: does agent i hear the leader?
    ///
    /// # Panics
    /// If `i >= agents()`.
    pub fn hears_leader(&self, i: usize) -> bool {
        assert!(i < self.agents(), "agent {i} out of range");
        self.leader[i / 64] >> (i % 64) & 1 == 1
    }

    /// Number of agents that hear the leader, sum_i l_i.
    pub fn leader_count(&self) -> usize {
        self.leader_count
    }

    /// Desired positions x_i* in the plane, relative to the leader at the origin, metres.
    pub fn positions(&self) -> &[[f64; 2]] {
        &self.positions
    }

    /// For circles, the circle k = 1..K of each agent (1-based, as the paper counts);
    /// `None` for other topologies.
    pub fn circle_indices(&self) -> Option<&[u32]> {
        self.circle.as_deref()
    }

    /// The family this network is an instance of, `None` for explicit edges.
    pub fn family(&self) -> Option<Family> {
        self.family
    }

    /// The weights w_ij, `None` when every weight is 1.
    pub fn weights(&self) -> Option<&Weights> {
        self.weights.as_ref()
    }

    /// The links' delays, `None` when every link has `protocol.delay`.
    pub fn delays(&self) -> Option<&Delays> {
        self.delays.as_ref()
    }

    /// max_i |N_i|.
    pub fn max_in_degree(&self) -> usize {
        self.graph.in_degrees().max().unwrap_or(0)
    }
}

/// Family and agent count of a topology, checked against 1..=MAX_AGENTS.
fn size(kind: &TopologyKind) -> Result<(Option<Family>, usize), NetworkError> {
    let (family, topology, agents) = match kind {
        TopologyKind::Circles { circles } => {
            let k = *circles as u128;
            let n = k.saturating_mul(k + 1).saturating_mul(2);
            (
                Some(Family::Circles { circles: *circles }),
                format!("circles {circles}"),
                n,
            )
        }
        TopologyKind::Ring { agents } => {
            let f = Family::Ring { agents: *agents };
            (Some(f), format!("ring {agents}"), *agents as u128)
        }
        TopologyKind::Path { agents } => {
            let f = Family::Path { agents: *agents };
            (Some(f), format!("path {agents}"), *agents as u128)
        }
        TopologyKind::Grid { rows, cols } => {
            let f = Family::Grid {
                rows: *rows,
                cols: *cols,
            };
            let n = (*rows as u128).saturating_mul(*cols as u128);
            (Some(f), format!("grid {rows} x {cols}"), n)
        }
        TopologyKind::Edges { agents, .. } => (None, format!("edges {agents}"), *agents as u128),
    };
    if agents == 0 {
        return Err(NetworkError::NoAgents { topology });
    }
    if agents > MAX_AGENTS as u128 {
        return Err(NetworkError::TooManyAgents {
            topology,
            agents,
            max: MAX_AGENTS,
        });
    }
    Ok((family, agents as usize))
}

/// Re-checks what `spec` validates for explicit edges: indices in range, no self-loops.
fn check_edges(agents: usize, edges: &[(usize, usize)]) -> Result<(), NetworkError> {
    for &(i, j) in edges {
        if i >= agents || j >= agents {
            return Err(NetworkError::EdgeOutOfRange { i, j, agents });
        }
        if i == j {
            return Err(NetworkError::SelfLoop { i });
        }
    }
    Ok(())
}

/// No edge twice: rows are sorted, so a repeat shows as two equal neighbours side by side.
fn check_duplicates(graph: &Csr) -> Result<(), NetworkError> {
    for i in 0..graph.agents() {
        if let Some(w) = graph.neighbours(i).windows(2).find(|w| w[0] == w[1]) {
            let j = w[0] as usize;
            return Err(NetworkError::DuplicateEdge { i, j });
        }
    }
    Ok(())
}

/// The leader flags l_i as a bitset, and their count.
fn leader_bits(agents: usize, links: &LeaderLinks) -> Result<(Vec<u64>, usize), NetworkError> {
    let words = agents.div_ceil(64);
    match links {
        LeaderLinks::All => {
            let mut bits = vec![u64::MAX; words];
            if !agents.is_multiple_of(64) {
                bits[words - 1] = (1u64 << (agents % 64)) - 1;
            }
            Ok((bits, agents))
        }
        LeaderLinks::None => Ok((vec![0; words], 0)),
        LeaderLinks::Agents(list) => {
            let mut bits = vec![0u64; words];
            let mut count = 0;
            for &agent in list {
                if agent >= agents {
                    return Err(NetworkError::LeaderOutOfRange { agent, agents });
                }
                let (w, b) = (agent / 64, agent % 64);
                count += usize::from(bits[w] >> b & 1 == 0);
                bits[w] |= 1 << b;
            }
            Ok((bits, count))
        }
    }
}
