//! Local neighbourhood classes: what conditions C2 and C3 of Proposition 1 see of an agent.
//!
//! Row i of the Jacobian of the closed loop (in the error coordinates of DESIGN.md, "The
//! model") has the diagonal block A_bar_ii, which depends on the agent's own dynamics, on
//! l_i (through the leader gains a_k) and on the number |N_i| of psi terms (the sums over
//! j in N_i of the instant and delayed couplings contribute -b_k psi' and -c_k psi' once per
//! neighbour), and the off-diagonal blocks A_bar_ij, B_bar_ij for j in N_i, which are the same
//! interval enclosure for every neighbour because every edge carries the same psi and the
//! same gains. Enclosed over all states (or the whole coupling box) the blocks therefore do not
//! depend on which agents j are the neighbours, and with the same transform T_i = T for every
//! agent the row quantities
//!
//!   mu_p(T A_bar_ii T^-1) + sum_{j != i} ||T A_bar_ij T^-1||_p  and
//!   sum_j ||T B_bar_ij T^-1||_p
//!
//! are functions of the pair (l_i, |N_i|) alone: an [`AgentClass`]. The maxima over i in C2
//! and C3 are maxima over the classes present, so a certificate checked on a set of classes
//! holds for every network whose classes lie in that set, whatever its number of agents.

use super::Network;
use crate::spec::{LeaderLinks, Topology, TopologyKind};
use std::collections::{BTreeMap, BTreeSet};

/// The local neighbourhood class of an agent: l_i and |N_i|. C2 and C3 values of agent i are
/// functions of this pair only (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
pub struct AgentClass {
    /// l_i = 1: agent i hears the leader.
    pub hears_leader: bool,
    /// |N_i|, the number of agents i hears.
    pub in_degree: usize,
}

/// How often a class occurs in one network, and a representative agent (for `worst_agent`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ClassInfo {
    /// Number of agents in the class.
    pub count: usize,
    /// The lowest-numbered agent in the class.
    pub first_agent: usize,
}

impl Network {
    /// The class of agent i.
    ///
    /// # Panics
    /// If `i >= agents()`.
    pub fn class_of(&self, i: usize) -> AgentClass {
        AgentClass {
            hears_leader: self.hears_leader(i),
            in_degree: self.graph().in_degree(i),
        }
    }

    /// The classes present in this network, with counts and first agents. O(N log C) for C
    /// classes (C is small: at most 2 (max in-degree + 1)).
    pub fn classes(&self) -> BTreeMap<AgentClass, ClassInfo> {
        let mut classes = BTreeMap::new();
        for i in 0..self.agents() {
            classes
                .entry(self.class_of(i))
                .or_insert(ClassInfo {
                    count: 0,
                    first_agent: i,
                })
                .count += 1;
        }
        classes
    }
}

/// The classes that occur in any instance of the topology's family, or `None` for explicit
/// edges (which form no family).
///
/// A certificate checked over this set holds for every number of agents (module
/// documentation). In-degrees, for any size of the family:
/// - circles: 2 on circle 1 (two circle neighbours), 3 on circles k >= 2 (two circle neighbours
///   and one inner robot; inner robots never hear outer ones, so no robot gains more);
/// - ring (N >= 3): 2;
/// - path: 1 at the two ends, 2 inside;
/// - grid with rows, cols >= 2: 2 at corners, 3 on the border, 4 inside. A grid with a
///   dimension 1 is a path (degrees 1, 2; 0 for 1 x 1).
///
/// Leader flags: `All` gives every degree with l_i = 1, `None` every degree with l_i = 0,
/// `Agents(list)` every degree with both flags: a listed agent may have any of the family's
/// in-degrees in some instance (a path's end agent is interior in a longer path), so only
/// the pessimistic union covers every N.
///
/// The result is always united with the given instance's own classes, so it is a superset of
/// `Network::build(t)?.classes()`. The instance's degrees are computed here in closed form,
/// without building the graph, so this works for any size.
pub fn family_classes(t: &Topology) -> Option<BTreeSet<AgentClass>> {
    let (family, instance): (&[usize], BTreeSet<usize>) = match &t.kind {
        TopologyKind::Circles { circles } => {
            let instance = match circles {
                0 => BTreeSet::new(),
                1 => BTreeSet::from([2]),
                _ => BTreeSet::from([2, 3]),
            };
            (&[2, 3], instance)
        }
        TopologyKind::Ring { .. } => (&[2], BTreeSet::from([2])),
        TopologyKind::Path { agents } => (&[1, 2], line_degrees(*agents)),
        TopologyKind::Grid { rows, cols } => {
            let (r, c) = (line_degrees(*rows), line_degrees(*cols));
            let sums = r
                .iter()
                .flat_map(|a| c.iter().map(move |b| a + b))
                .collect();
            (&[2, 3, 4], sums)
        }
        TopologyKind::Edges { .. } => return None,
    };
    let degrees: BTreeSet<usize> = family.iter().copied().chain(instance).collect();
    let with = |hears_leader: bool| {
        degrees.iter().map(move |&in_degree| AgentClass {
            hears_leader,
            in_degree,
        })
    };
    let classes = match &t.leader {
        LeaderLinks::All => with(true).collect(),
        LeaderLinks::None => with(false).collect(),
        LeaderLinks::Agents(_) => with(false).chain(with(true)).collect(),
    };
    Some(classes)
}

/// In-degrees occurring on a path of n agents (also the per-axis part of a grid's degree):
/// each agent counts the neighbours it has before and after it.
fn line_degrees(n: usize) -> BTreeSet<usize> {
    match n {
        0 => BTreeSet::new(),
        1 => BTreeSet::from([0]),
        2 => BTreeSet::from([1]),
        _ => BTreeSet::from([1, 2]),
    }
}
