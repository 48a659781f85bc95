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

/// One sweep.
#[derive(Clone, Debug)]
pub struct Sweep {
    pub circles: Vec<usize>,
    pub per_circle_max: Vec<f64>,
    pub amplified: bool,
    /// (nearer circle, farther circle) of the worst amplification, 1-based.
    pub amplification: Option<(usize, usize)>,
    /// The simulations, in the order of `circles`.
    pub runs: Vec<Simulation>,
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

/// The 1-based circle of every disturbed agent.
fn disturbed_circles(spec: &Spec, net: &Network) -> Vec<usize> {
    let circ = net.circle_indices().unwrap_or(&[]);
    spec.disturbances
        .iter()
        .filter_map(|d| circ.get(d.agent).map(|&c| c as usize))
        .collect()
}

/// Simulate every K in `circles`; `done` is called once per finished simulation (for a
/// progress bar; any thread).
pub fn sweep(
    spec: &Spec,
    cert: &Certificate,
    circles: &[usize],
    opts: &SimOptions,
    done: &(dyn Fn() + Sync),
) -> Result<Sweep, SweepError> {
    if !matches!(spec.topology.kind, TopologyKind::Circles { .. }) {
        return Err(SweepError::NotCircles);
    }
    if circles.is_empty() {
        return Err(SweepError::Empty);
    }
    let runs: Vec<Result<(Simulation, Vec<usize>), SweepError>> = circles
        .par_iter()
        .map(|&k| {
            let mut s = spec.clone();
            s.topology.kind = TopologyKind::Circles { circles: k };
            let net = Network::build(&s.topology)?;
            let sim = simulate(&s, &net, cert, opts, None).map_err(|e| SweepError::Run {
                circles: k,
                source: e,
            })?;
            let dist = disturbed_circles(&s, &net);
            done();
            Ok((sim, dist))
        })
        .collect();
    let mut sims = Vec::with_capacity(runs.len());
    let mut disturbed = Vec::new();
    for r in runs {
        let (sim, d) = r?;
        disturbed.extend(d);
        sims.push(sim);
    }
    disturbed.sort_unstable();
    disturbed.dedup();
    let kmax = circles.iter().copied().max().unwrap_or(0);
    let mut per = vec![0.0_f64; kmax];
    for sim in &sims {
        if let Some(m) = &sim.max_deviation_per_circle {
            for (c, v) in m.iter().enumerate() {
                per[c] = per[c].max(*v);
            }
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
    let bound_holds = sims.iter().all(|s| matches!(&s.bound, Ok(b) if b.holds));
    Ok(Sweep {
        circles: circles.to_vec(),
        per_circle_max: per,
        amplified: worst.is_some(),
        amplification: worst.map(|w| (w.0, w.1)),
        runs: sims,
        bound_holds,
    })
}
