//! Per-link delays tau_ij(t) in the closed loop (`topology.delays`): which delayed states
//! each distinct delay reads, and where each link finds its two arguments among them.
//!
//! The integrator evaluates the history once per distinct delay k at t - tau_k(t), for the
//! agents some link with that delay needs: for link i <- j, agent j and (difference form)
//! agent i, both at t - tau_ij(t), as the protocol's h_{i,k}^tau takes them. Those reads are
//! numbered delay by delay, agent by agent ascending; z holds `width` values per read (the
//! delayed components of the agent: e_i, or the unicycle's p_i and theta_i).

use crate::network::Delays;
use crate::spec::{CouplingForm, Delay};

use super::DelayFn;
use crate::sim::dde::DelayedReads;

/// The reads of the distinct delays and the links' places among them.
#[derive(Clone, Debug)]
pub(super) struct LinkReads {
    /// tau_k(t), one per distinct delay.
    pub taus: Vec<DelayFn>,
    /// tau_max, the largest bound of the distinct delays.
    pub tau_max: f64,
    /// What the integrator reads at each delay: the `width` delayed components of each
    /// read's agent.
    pub lists: DelayedReads,
    /// The agent of each read.
    pub read_agent: Vec<u32>,
    /// Per stored link s (CSR order): the read of x_j(t - tau_s).
    pub from: Vec<u32>,
    /// Per stored link s: the read of x_i(t - tau_s) (difference form; empty for the
    /// neighbour form, which does not read x_i).
    pub own: Vec<u32>,
    /// The distinct delay of each read.
    pub read_delay: Vec<u32>,
}

impl LinkReads {
    /// The reads of the links' `delays` on the graph with row offsets `offsets` and
    /// in-neighbours `cols`, for agents with `width` delayed components each.
    pub fn new(
        delays: &Delays,
        offsets: &[usize],
        cols: &[u32],
        form: CouplingForm,
        width: usize,
    ) -> LinkReads {
        let d = delays.distinct.len();
        // (delay, agent) pairs needed, deduplicated and ordered delay by delay.
        let mut pairs: Vec<(u32, u32)> = Vec::with_capacity(2 * cols.len());
        for i in 0..offsets.len() - 1 {
            let slots = offsets[i]..offsets[i + 1];
            for (&k, &j) in delays.of_slot[slots.clone()].iter().zip(&cols[slots]) {
                pairs.push((k, j));
                if form == CouplingForm::Difference {
                    pairs.push((k, i as u32));
                }
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
        let mut read_offsets = vec![0; d + 1];
        for &(k, _) in &pairs {
            read_offsets[k as usize + 1] += 1;
        }
        for k in 0..d {
            read_offsets[k + 1] += read_offsets[k];
        }
        let read_of = |k: u32, agent: u32| -> u32 {
            let range = read_offsets[k as usize]..read_offsets[k as usize + 1];
            let p = pairs[range.clone()]
                .binary_search(&(k, agent))
                .expect("internal: every link's read was listed");
            (range.start + p) as u32
        };
        let mut from = Vec::with_capacity(cols.len());
        let mut own = Vec::new();
        for i in 0..offsets.len() - 1 {
            let slots = offsets[i]..offsets[i + 1];
            for (&k, &j) in delays.of_slot[slots.clone()].iter().zip(&cols[slots]) {
                from.push(read_of(k, j));
                if form == CouplingForm::Difference {
                    own.push(read_of(k, i as u32));
                }
            }
        }
        let positions = pairs
            .iter()
            .flat_map(|&(_, a)| (0..width).map(move |c| (a as usize * width + c) as u32))
            .collect();
        let agents = offsets.len() - 1;
        let lists = DelayedReads::new(
            agents * width,
            read_offsets.iter().map(|&o| o * width).collect(),
            positions,
        )
        .expect("internal: the reads are ascending per delay and within the agents");
        LinkReads {
            taus: delays.distinct.iter().map(DelayFn::of).collect(),
            tau_max: delays.max(),
            lists,
            read_agent: pairs.iter().map(|&(_, a)| a).collect(),
            read_delay: pairs.iter().map(|&(k, _)| k).collect(),
            from,
            own,
        }
    }

    /// Whether every distinct delay is constant.
    pub fn constant(&self) -> bool {
        self.taus.iter().all(|t| matches!(t, DelayFn::Constant(_)))
    }

    /// Number of reads.
    pub fn reads(&self) -> usize {
        self.read_agent.len()
    }
}

impl DelayFn {
    /// The evaluable form of a spec's delay.
    pub(super) fn of(delay: &Delay) -> DelayFn {
        match delay {
            Delay::Constant(v) => DelayFn::Constant(*v),
            Delay::Varying { expr, max } => DelayFn::Varying {
                tau: expr.compile(),
                max: *max,
            },
        }
    }

    /// tau(t), clamped to [0, tau_max].
    pub(super) fn at(&self, t: f64) -> f64 {
        match self {
            DelayFn::Constant(v) => *v,
            DelayFn::Varying { tau, max } => tau.eval(0.0, t).clamp(0.0, *max),
        }
    }

    /// tau_max.
    pub(super) fn max(&self) -> f64 {
        match self {
            DelayFn::Constant(v) => *v,
            DelayFn::Varying { max, .. } => *max,
        }
    }
}
