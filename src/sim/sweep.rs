//! The sweep across N (the seed's Fig. 3): simulate the circles family for every number of
//! circles K in a range, in parallel, and flag amplification.
//!
//! For circle c, `per_circle_max[c]` is the largest maximum deviation on circle c over all
//! simulations that contain it. A formation amplifies when a circle farther from the
//! disturbed circles has a larger maximum than a nearer one: per_circle_max[far] >
//! per_circle_max[near] (1 + REL_TOL) + ABS_TOL. The tolerances absorb integration error:
//! the deviations are computed at rtol (default 1e-8), far below REL_TOL = 1e-3, and
//! ABS_TOL = 1e-9 ignores circles the disturbance never reaches measurably.

use super::run::{simulate, RunError, SimOptions, Simulation};
use crate::certify::Certificate;
use crate::network::{Network, NetworkError};
use crate::spec::{Spec, TopologyKind};
use rayon::prelude::*;

pub const REL_TOL: f64 = 1e-3;
pub const ABS_TOL: f64 = 1e-9;

/// What a sweep keeps of one simulation: everything its conclusions use and its JSON shows,
/// so that shards of a sweep merge into exactly the unsharded result.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepRun {
    pub circles: usize,
    pub agents: usize,
    /// The largest deviation on each circle (circle 1 first). A value that is not finite (a
    /// simulation that diverged) is stored as +inf, so it dominates every maximum.
    pub max_deviation_per_circle: Vec<f64>,
    /// The 1-based circles of the disturbed agents, ascending, without repeats.
    pub disturbed_circles: Vec<usize>,
    pub bound_holds: bool,
    pub steps: usize,
    pub rhs_evaluations: usize,
}

impl SweepRun {
    /// The record of `sim`, a simulation of the instance `net` of `spec`.
    pub fn new(spec: &Spec, net: &Network, sim: &Simulation) -> SweepRun {
        let circ = net.circle_indices().unwrap_or(&[]);
        let mut disturbed: Vec<usize> = spec
            .disturbances
            .iter()
            .filter_map(|d| circ.get(d.agent).map(|&c| c as usize))
            .collect();
        disturbed.sort_unstable();
        disturbed.dedup();
        let per_circle = sim
            .max_deviation_per_circle
            .iter()
            .flatten()
            .map(|&x| if x.is_finite() { x } else { f64::INFINITY })
            .collect();
        let circles = match spec.topology.kind {
            TopologyKind::Circles { circles } => circles,
            _ => 0,
        };
        SweepRun {
            circles,
            agents: sim.agents,
            max_deviation_per_circle: per_circle,
            disturbed_circles: disturbed,
            bound_holds: matches!(&sim.bound, Ok(b) if b.holds),
            steps: sim.steps,
            rhs_evaluations: sim.rhs_evaluations,
        }
    }
}

/// One sweep.
#[derive(Clone, Debug)]
pub struct Sweep {
    pub circles: Vec<usize>,
    pub per_circle_max: Vec<f64>,
    pub amplified: bool,
    /// (nearer circle, farther circle) of the worst amplification, 1-based.
    pub amplification: Option<(usize, usize)>,
    /// The simulations, in the order of `circles`.
    pub runs: Vec<SweepRun>,
    /// Whether every simulation kept the bound (5) (false also when it does not apply).
    pub bound_holds: bool,
}

#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("sweep needs topology.kind = \"circles\"")]
    NotCircles,
    #[error("sweep needs at least one number of circles")]
    Empty,
    #[error(transparent)]
    Network(#[from] NetworkError),
    #[error("{circles} circles: {source}")]
    Run { circles: usize, source: RunError },
}

/// The instance of the circles family of `spec` with `k` circles.
pub fn instance(spec: &Spec, k: usize) -> Result<(Spec, Network), SweepError> {
    if !matches!(spec.topology.kind, TopologyKind::Circles { .. }) {
        return Err(SweepError::NotCircles);
    }
    let mut s = spec.clone();
    s.topology.kind = TopologyKind::Circles { circles: k };
    let net = Network::build(&s.topology)?;
    Ok((s, net))
}

/// Simulate every K in `circles` (in parallel) and keep the sweep's record of each, in the
/// order of `circles`; `done` is called once per finished simulation (for a progress bar;
/// any thread). A shard of a sweep is this on its share of the circles.
pub fn simulate_instances(
    spec: &Spec,
    cert: &Certificate,
    circles: &[usize],
    opts: &SimOptions,
    done: &(dyn Fn() + Sync),
) -> Result<Vec<SweepRun>, SweepError> {
    if !matches!(spec.topology.kind, TopologyKind::Circles { .. }) {
        return Err(SweepError::NotCircles);
    }
    circles
        .par_iter()
        .map(|&k| {
            let (s, net) = instance(spec, k)?;
            let sim = simulate(&s, &net, cert, opts, None).map_err(|e| SweepError::Run {
                circles: k,
                source: e,
            })?;
            done();
            Ok(SweepRun::new(&s, &net, &sim))
        })
        .collect()
}

/// Simulate every K in `circles` and conclude; see [`simulate_instances`] and [`conclude`].
pub fn sweep(
    spec: &Spec,
    cert: &Certificate,
    circles: &[usize],
    opts: &SimOptions,
    done: &(dyn Fn() + Sync),
) -> Result<Sweep, SweepError> {
    if circles.is_empty() {
        return Err(SweepError::Empty);
    }
    let runs = simulate_instances(spec, cert, circles, opts, done)?;
    Ok(conclude(runs))
}

/// The sweep's conclusions from its runs (in the order they are to be reported): the largest
/// deviation per circle over all runs, amplification and the bound. The unsharded sweep and
/// `merge` both conclude here, so their results are the same.
pub fn conclude(runs: Vec<SweepRun>) -> Sweep {
    let mut disturbed: Vec<usize> = runs
        .iter()
        .flat_map(|r| r.disturbed_circles.iter().copied())
        .collect();
    disturbed.sort_unstable();
    disturbed.dedup();
    let kmax = runs
        .iter()
        .map(|r| r.circles.max(r.max_deviation_per_circle.len()))
        .max()
        .unwrap_or(0);
    let mut per = vec![0.0_f64; kmax];
    for r in &runs {
        for (c, v) in r.max_deviation_per_circle.iter().enumerate() {
            per[c] = per[c].max(*v);
        }
    }
    let dist = |c: usize| {
        disturbed
            .iter()
            .map(|&d| c.abs_diff(d))
            .min()
            .unwrap_or(c - 1)
    };
    let mut worst: Option<(usize, usize, f64)> = None;
    for near in 1..=kmax {
        for far in 1..=kmax {
            if dist(far) > dist(near) {
                let excess = per[far - 1] - (per[near - 1] * (1.0 + REL_TOL) + ABS_TOL);
                if excess > 0.0 && worst.is_none_or(|w| excess > w.2) {
                    worst = Some((near, far, excess));
                }
            }
        }
    }
    Sweep {
        circles: runs.iter().map(|r| r.circles).collect(),
        per_circle_max: per,
        amplified: worst.is_some(),
        amplification: worst.map(|w| (w.0, w.1)),
        bound_holds: runs.iter().all(|r| r.bound_holds),
        runs,
    }
}
