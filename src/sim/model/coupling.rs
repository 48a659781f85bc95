//! The protocol's couplings, shared by both agent models: one pass over the in-neighbour
//! lists computing, for every agent i, layer k and component c,
//!
//! ```text
//! h_{i,k} + h_{i,k}^tau = -a_k l_i e_i + b_k sum_{j in N_i} psi(e_j - e_i)
//!                                      + c_k sum_{j in N_i} psi(e_j(t - tau) - e_i(t - tau))
//! ```
//!
//! in error coordinates e_i = x_i - x_i* (the leader term a_k l_i (x_l - x_i - delta_li) is
//! -a_k l_i e_i because the leader sits on its own desired path, and
//! x_j - x_i - delta_ji = e_j - e_i), then writing u_i = h_{i,0} + h_{i,0}^tau + r_{i,1} and
//! r_{i,k}' = h_{i,k} + h_{i,k}^tau + r_{i,k+1} (r_{i,q+1} = 0).

use std::ops::Range;

use crate::network::Csr;
use crate::sim::par;

/// The gain vectors a, b, c (each of length q + 1) and which sums are needed at all.
#[derive(Clone, Debug)]
pub(super) struct Gains {
    pub leader: Vec<f64>,
    pub instant: Vec<f64>,
    pub delayed: Vec<f64>,
    /// Some b_k != 0: the delay-free neighbour sum is needed.
    pub any_instant: bool,
    /// Some c_k != 0: the delayed neighbour sum is needed.
    pub any_delayed: bool,
}

impl Gains {
    pub(super) fn new(leader: &[f64], instant: &[f64], delayed: &[f64]) -> Gains {
        Gains {
            leader: leader.to_vec(),
            instant: instant.to_vec(),
            delayed: delayed.to_vec(),
            any_instant: instant.iter().any(|b| b.abs() > 0.0),
            any_delayed: delayed.iter().any(|c| c.abs() > 0.0),
        }
    }
}

/// Where the error vectors are: e_i at `now[i * now_stride..][..n]`, e_i(t - tau) at
/// `delayed[i * delayed_stride..][..n]`; with per-link delays, `delayed` holds the reads
/// (`links::LinkReads`) and link s takes e_j(t - tau_s) - e_i(t - tau_s) from reads
/// `from[s]` and `own[s]`.
#[derive(Clone, Copy)]
pub(super) struct Errors<'a> {
    pub now: &'a [f64],
    pub now_stride: usize,
    pub delayed: &'a [f64],
    pub delayed_stride: usize,
    pub links: Option<LinkPlaces<'a>>,
}

/// The reads of each stored link's two delayed arguments.
#[derive(Clone, Copy)]
pub(super) struct LinkPlaces<'a> {
    pub from: &'a [u32],
    pub own: &'a [u32],
}

/// Where an agent's state sits: agent i owns `y[i * block..(i + 1) * block]`, u_i is written
/// to its first n entries of `dy`, and r_{i,k} (k = 1..q) is at `first_layer + (k - 1) n`.
#[derive(Clone, Copy)]
pub(super) struct Layout {
    pub n: usize,
    pub q: usize,
    pub block: usize,
    pub first_layer: usize,
}

/// Writes u_i into `dy[i * block..][..n]` and r_{i,k}' into the layer slots of `dy`, for
/// every agent. One pass over the graph, in parallel over chunks of agents
/// ([`crate::sim::par`]), each agent's entries computed as the sequential loop does; no
/// allocation.
#[allow(clippy::too_many_arguments)]
pub(super) fn couple(
    graph: &Csr,
    leader: &[bool],
    gains: &Gains,
    psi: impl Fn(f64) -> f64 + Sync,
    e: Errors<'_>,
    layout: Layout,
    y: &[f64],
    dy: &mut [f64],
) {
    par::for_chunks(dy, par::AGENTS * layout.block, |start, part| {
        let agents = start / layout.block..(start + part.len()) / layout.block;
        couple_agents(graph, leader, gains, &psi, e, layout, y, agents, part);
    });
}

/// [`couple`] for the agents in `agents`, whose blocks of dy are `dy` (from the first's).
#[allow(clippy::too_many_arguments)]
fn couple_agents(
    graph: &Csr,
    leader: &[bool],
    gains: &Gains,
    psi: &impl Fn(f64) -> f64,
    e: Errors<'_>,
    layout: Layout,
    y: &[f64],
    agents: Range<usize>,
    dy: &mut [f64],
) {
    let Layout {
        n,
        q,
        block,
        first_layer,
    } = layout;
    let offsets = graph.raw_parts().0;
    let first = agents.start;
    for i in agents {
        let hears = leader[i];
        let nbrs = graph.neighbours(i);
        let base = i * block;
        let local = (i - first) * block;
        for c in 0..n {
            let ei = e.now[i * e.now_stride + c];
            let mut sum = 0.0;
            if gains.any_instant {
                for &j in nbrs {
                    sum += psi(e.now[j as usize * e.now_stride + c] - ei);
                }
            }
            let mut sum_tau = 0.0;
            if gains.any_delayed {
                let (d, stride) = (e.delayed, e.delayed_stride);
                match e.links {
                    None => {
                        let zi = d[i * stride + c];
                        for &j in nbrs {
                            sum_tau += psi(d[j as usize * stride + c] - zi);
                        }
                    }
                    Some(l) => {
                        for s in offsets[i]..offsets[i + 1] {
                            let (rj, ri) = (l.from[s] as usize, l.own[s] as usize);
                            sum_tau += psi(d[rj * stride + c] - d[ri * stride + c]);
                        }
                    }
                }
            }
            let lead = if hears { -ei } else { 0.0 };
            for k in 0..=q {
                let h =
                    gains.leader[k] * lead + gains.instant[k] * sum + gains.delayed[k] * sum_tau;
                let next = if k < q {
                    y[base + first_layer + k * n + c]
                } else {
                    0.0
                };
                let slot = if k == 0 {
                    local + c
                } else {
                    local + first_layer + (k - 1) * n + c
                };
                dy[slot] = h + next;
            }
        }
    }
}
