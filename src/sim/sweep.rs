//! The sweep across N (the seed's Fig. 3): simulate the circles family for every number of
//! circles K in a range, in parallel, and flag amplification.
//!
//! For circle c, `per_circle_max[c]` is the largest maximum deviation on circle c over all
//! simulations that contain it, and `per_circle_resolution[c]` the largest integration
//! allowance of those simulations (the bound (5) check's allowance: the true maximum lies
//! within it of the computed one). A formation amplifies when a circle farther from the
//! disturbed circles has a larger maximum than a nearer one beyond the tolerances,
//! M_far > M_near (1 + REL_TOL) + ABS_TOL, with REL_TOL = 1e-3 and ABS_TOL = 1e-9 (circles the
//! disturbance never reaches measurably). Each comparison is resolved against the
//! allowances a_far, a_near:
//! - amplified: M_far - a_far > (M_near + a_near) (1 + REL_TOL) + ABS_TOL;
//! - not amplified: M_far + a_far <= (M_near - a_near) (1 + REL_TOL) + ABS_TOL;
//! - otherwise below the integrator's resolution: the run cannot tell, and says so.

use super::run::{simulate, RunError, SimOptions, Simulation};
use crate::certify::Certificate;
use crate::network::{Network, NetworkError};
use crate::spec::{Spec, TopologyKind};
use rayon::prelude::*;

pub const REL_TOL: f64 = 1e-3;
pub const ABS_TOL: f64 = 1e-9;

/// What a sweep keeps of one simulation: everything its conclusions use and its JSON shows,
/// so that shards of a sweep merge into exactly the unsharded result.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SweepRun {
    pub circles: usize,
    pub agents: usize,
    /// The largest deviation on each circle (circle 1 first). A value that is not finite (a
    /// simulation that diverged) is stored as +inf, so it dominates every maximum.
    #[serde(with = "crate::json::unbounded_vec")]
    pub max_deviation_per_circle: Vec<f64>,
    /// The 1-based circles of the disturbed agents, ascending, without repeats.
    pub disturbed_circles: Vec<usize>,
    /// The largest deviation over the agents at each graph distance 0, 1, ... from the
    /// nearest disturbed agent along the flow of information
    /// ([`crate::network::distances_from`]); +inf for a diverged run, as above.
    #[serde(with = "crate::json::unbounded_vec")]
    pub max_deviation_per_distance: Vec<f64>,
    pub bound_holds: bool,
    /// The simulation's integration allowance on its maximum deviations (`None` when none is
    /// claimed: an uncertified spec).
    #[serde(with = "crate::json::finite_option")]
    pub resolution: Option<f64>,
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
        let sources: Vec<usize> = spec.disturbances.iter().map(|d| d.agent).collect();
        let distances = crate::network::distances_from(net.graph(), &sources);
        let per_distance = crate::network::max_per_distance(&distances, &sim.max_deviation);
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
            max_deviation_per_distance: per_distance,
            bound_holds: matches!(&sim.eq5, Ok(b) if b.holds),
            resolution: sim.max_allowance,
            steps: sim.steps,
            rhs_evaluations: sim.rhs_evaluations,
        }
    }
}

/// What the comparisons of circles conclude (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Amplification {
    /// Every farther circle stays below every nearer one, beyond the allowances.
    NotAmplified,
    /// No comparison shows amplification beyond the allowances, but some (the worst:
    /// nearer, farther, 1-based) cannot be told apart from it.
    BelowResolution { near: usize, far: usize },
    /// The worst amplification beyond the allowances (nearer, farther, 1-based).
    Amplified { near: usize, far: usize },
}

impl Amplification {
    pub fn as_str(self) -> &'static str {
        match self {
            Amplification::NotAmplified => "not-amplified",
            Amplification::BelowResolution { .. } => "below-resolution",
            Amplification::Amplified { .. } => "amplified",
        }
    }
}

/// One sweep.
#[derive(Clone, Debug)]
pub struct Sweep {
    pub circles: Vec<usize>,
    pub per_circle_max: Vec<f64>,
    /// The largest integration allowance on each circle's maximum (0 where none is claimed).
    pub per_circle_resolution: Vec<f64>,
    /// The largest deviation at each graph distance from the disturbance, over every run
    /// that reaches that distance.
    pub per_distance_max: Vec<f64>,
    /// The largest integration allowance on each of those maxima (0 where none is claimed):
    /// a maximum below its allowance is not resolved.
    pub per_distance_resolution: Vec<f64>,
    /// `verdict` is [`Amplification::Amplified`].
    pub amplified: bool,
    /// (nearer circle, farther circle) of the worst amplification, 1-based.
    pub amplification: Option<(usize, usize)>,
    pub verdict: Amplification,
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

/// Entry k: the largest `values(r)[k]` over the runs, and the largest allowance of those runs
/// (0 where none is claimed); at least `len(r)` entries for every run.
fn max_over_runs(
    runs: &[SweepRun],
    len: impl Fn(&SweepRun) -> usize,
    values: impl Fn(&SweepRun) -> &Vec<f64>,
) -> (Vec<f64>, Vec<f64>) {
    let n = runs
        .iter()
        .map(|r| len(r).max(values(r).len()))
        .max()
        .unwrap_or(0);
    let mut per = vec![0.0_f64; n];
    let mut res = vec![0.0_f64; n];
    for r in runs {
        for (k, v) in values(r).iter().enumerate() {
            per[k] = per[k].max(*v);
            res[k] = res[k].max(r.resolution.unwrap_or(0.0));
        }
    }
    (per, res)
}

/// The sweep's conclusions from its runs (in the order they are to be reported): the largest
/// deviation per circle and per graph distance over all runs, amplification and the bound.
/// The unsharded sweep and `merge` both conclude here, so their results are the same.
pub fn conclude(runs: Vec<SweepRun>) -> Sweep {
    let mut disturbed: Vec<usize> = runs
        .iter()
        .flat_map(|r| r.disturbed_circles.iter().copied())
        .collect();
    disturbed.sort_unstable();
    disturbed.dedup();
    let (per, res) = max_over_runs(&runs, |r| r.circles, |r| &r.max_deviation_per_circle);
    let kmax = per.len();
    let dist = |c: usize| {
        disturbed
            .iter()
            .map(|&d| c.abs_diff(d))
            .min()
            .unwrap_or(c - 1)
    };
    // The largest excess of a farther circle over a nearer one: resolved (beyond both
    // allowances) and unresolved (beyond the computed values only).
    let mut resolved: Option<(usize, usize, f64)> = None;
    let mut unresolved: Option<(usize, usize, f64)> = None;
    let keep = |w: &mut Option<(usize, usize, f64)>, near, far, excess: f64| {
        if excess > 0.0 && w.is_none_or(|w| excess > w.2) {
            *w = Some((near, far, excess));
        }
    };
    for near in 1..=kmax {
        for far in 1..=kmax {
            if dist(far) > dist(near) {
                let (f, n) = (far - 1, near - 1);
                let limit = |m: f64| m * (1.0 + REL_TOL) + ABS_TOL;
                keep(
                    &mut resolved,
                    near,
                    far,
                    (per[f] - res[f]) - limit(per[n] + res[n]),
                );
                keep(
                    &mut unresolved,
                    near,
                    far,
                    (per[f] + res[f]) - limit(per[n] - res[n]),
                );
            }
        }
    }
    let verdict = match (resolved, unresolved) {
        (Some((near, far, _)), _) => Amplification::Amplified { near, far },
        (None, Some((near, far, _))) => Amplification::BelowResolution { near, far },
        (None, None) => Amplification::NotAmplified,
    };
    let (per_distance, per_distance_res) =
        max_over_runs(&runs, |_| 0, |r| &r.max_deviation_per_distance);
    Sweep {
        circles: runs.iter().map(|r| r.circles).collect(),
        per_circle_max: per,
        per_circle_resolution: res,
        per_distance_max: per_distance,
        per_distance_resolution: per_distance_res,
        amplified: resolved.is_some(),
        amplification: resolved.map(|w| (w.0, w.1)),
        verdict,
        bound_holds: runs.iter().all(|r| r.bound_holds),
        runs,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(circles: usize, per: &[f64], resolution: f64) -> SweepRun {
        SweepRun {
            circles,
            agents: 6 * circles,
            max_deviation_per_circle: per.to_vec(),
            disturbed_circles: vec![1],
            max_deviation_per_distance: per.to_vec(),
            bound_holds: true,
            resolution: Some(resolution),
            steps: 1,
            rhs_evaluations: 1,
        }
    }

    #[test]
    fn a_decay_resolved_everywhere_is_not_amplified() {
        let s = conclude(vec![run(3, &[1e-2, 1e-3, 1e-4], 1e-7)]);
        assert_eq!(s.verdict, Amplification::NotAmplified);
        assert!(!s.amplified);
        assert_eq!(s.per_circle_resolution, [1e-7; 3]);
    }

    #[test]
    fn a_growth_within_the_allowance_is_below_resolution_not_amplification() {
        // Circle 3 exceeds circle 2 by 5e-8 (far beyond 1e-3 relative and 1e-9 absolute),
        // but both are known to 1e-7 only.
        let s = conclude(vec![run(3, &[1e-2, 1e-7, 1.5e-7], 1e-7)]);
        assert_eq!(
            s.verdict,
            Amplification::BelowResolution { near: 2, far: 3 }
        );
        assert!(!s.amplified);
        assert_eq!(s.amplification, None);
        // The same numbers without an allowance are an amplification.
        let s = conclude(vec![run(3, &[1e-2, 1e-7, 1.5e-7], 0.0)]);
        assert_eq!(s.verdict, Amplification::Amplified { near: 2, far: 3 });
        assert_eq!(s.amplification, Some((2, 3)));
    }

    #[test]
    fn a_growth_beyond_the_allowance_is_amplification() {
        // 1e-5 + 1e-7 on circle 2 against at least 1e-3 - 1e-7 on circle 3.
        let s = conclude(vec![run(3, &[1e-2, 1e-5, 1e-3], 1e-7)]);
        assert_eq!(s.verdict, Amplification::Amplified { near: 2, far: 3 });
        assert!(s.amplified);
    }

    #[test]
    fn each_circle_takes_the_largest_allowance_of_the_runs_that_contain_it() {
        let s = conclude(vec![run(1, &[1e-2], 1e-9), run(2, &[5e-3, 1e-4], 1e-6)]);
        assert_eq!(s.per_circle_max, [1e-2, 1e-4]);
        assert_eq!(s.per_circle_resolution, [1e-6, 1e-6]);
        assert_eq!(s.verdict, Amplification::NotAmplified);
    }
}
