//! The sweep across N (the seed's Fig. 3, for every family): simulate the instances of a
//! family (circles, ring, path, square grid) for every size in a range, in parallel, and
//! flag amplification.
//!
//! Two rules compare groups of agents by their distance from the disturbance:
//! - along the graph, for every topology: agents grouped by their graph distance d = 0, 1, ...
//!   from the nearest disturbed agent along the flow of information
//!   ([`crate::network::distances_from`]);
//! - per circle, for the circles family (the seed's Fig. 3): circle c at distance
//!   |c - c_d| from the nearest disturbed circle c_d.
//!
//! For each group g, `M_g` is the largest maximum deviation over all simulations that contain
//! it, and `a_g` the largest integration allowance of those simulations (the bound (5)
//! check's allowance: the true maximum lies within it of the computed one). A rule finds
//! amplification when a group farther from the disturbance has a larger maximum than a nearer
//! one beyond the tolerances, M_far > M_near (1 + REL_TOL) + ABS_TOL, with REL_TOL = 1e-3 and
//! ABS_TOL = 1e-9 (groups the disturbance never reaches measurably). Each comparison is
//! resolved against the allowances:
//! - amplified: M_far - a_far > (M_near + a_near) (1 + REL_TOL) + ABS_TOL;
//! - not amplified: M_far + a_far <= (M_near - a_near) (1 + REL_TOL) + ABS_TOL;
//! - otherwise below the integrator's resolution: the run cannot tell, and says so.
//!
//! A sweep is amplified when either rule finds amplification.

use super::growth::Growth;
use super::run::{simulate, RunError, SimOptions, Simulation};
use crate::certify::Certificate;
use crate::network::{Family, Network, NetworkError, Sizing};
use crate::spec::Spec;
use rayon::prelude::*;

pub const REL_TOL: f64 = 1e-3;
pub const ABS_TOL: f64 = 1e-9;

/// What a sweep keeps of one simulation: everything its conclusions use and its JSON shows,
/// so that shards of a sweep merge into exactly the unsharded result.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SweepRun {
    /// The instance's size in its family's [`Sizing`] (circles, agents or side); 0 for a
    /// network that is not a family's instance.
    pub size: usize,
    pub agents: usize,
    /// The largest deviation on each circle (circle 1 first; circles family only). A value
    /// that is not finite (a simulation that diverged) is stored as +inf, so it dominates
    /// every maximum.
    #[serde(with = "crate::json::unbounded_vec")]
    pub max_deviation_per_circle: Vec<f64>,
    /// The 1-based circles of the disturbed agents, ascending, without repeats (circles
    /// family only).
    pub disturbed_circles: Vec<usize>,
    /// The largest deviation over the agents at each graph distance 0, 1, ... from the
    /// nearest disturbed agent along the flow of information
    /// ([`crate::network::distances_from`]); +inf for a diverged run, as above.
    #[serde(with = "crate::json::unbounded_vec")]
    pub max_deviation_per_distance: Vec<f64>,
    pub bound_holds: bool,
    /// Whether the deviation keeps growing ([`crate::sim::growth`]).
    pub growth: Growth,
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
        SweepRun {
            size: Family::of(&spec.topology.kind).map_or(0, Family::size),
            agents: sim.agents,
            max_deviation_per_circle: per_circle,
            disturbed_circles: disturbed,
            max_deviation_per_distance: per_distance,
            bound_holds: sim.bound_holds(),
            growth: sim.growth.clone(),
            resolution: sim.max_allowance,
            steps: sim.steps,
            rhs_evaluations: sim.rhs_evaluations,
        }
    }
}

/// What the comparisons of one rule conclude (see the module documentation). `near` and
/// `far` name the groups: 1-based circles, or graph distances.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Amplification {
    /// Every farther group stays below every nearer one, beyond the allowances.
    NotAmplified,
    /// No comparison shows amplification beyond the allowances, but some (the worst) cannot
    /// be told apart from it.
    BelowResolution { near: usize, far: usize },
    /// The worst amplification beyond the allowances.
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

    /// The (nearer, farther) pair of a resolved amplification.
    pub fn amplified(self) -> Option<(usize, usize)> {
        match self {
            Amplification::Amplified { near, far } => Some((near, far)),
            _ => None,
        }
    }

    /// The (nearer, farther) pair the run cannot resolve.
    pub fn unresolved(self) -> Option<(usize, usize)> {
        match self {
            Amplification::BelowResolution { near, far } => Some((near, far)),
            _ => None,
        }
    }
}

/// One sweep.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// How the family is sized; `None` for a single network that is no family's instance.
    pub sizing: Option<Sizing>,
    /// The sizes, in the order of `runs`.
    pub sizes: Vec<usize>,
    /// The largest deviation on each circle (circles family; empty otherwise).
    pub per_circle_max: Vec<f64>,
    /// The largest integration allowance on each circle's maximum (0 where none is claimed).
    pub per_circle_resolution: Vec<f64>,
    /// The largest deviation at each graph distance from the disturbance, over every run
    /// that reaches that distance.
    pub per_distance_max: Vec<f64>,
    /// The largest integration allowance on each of those maxima (0 where none is claimed):
    /// a maximum below its allowance is not resolved.
    pub per_distance_resolution: Vec<f64>,
    /// The per-circle rule (circles family only); groups are 1-based circles.
    pub circle_verdict: Option<Amplification>,
    /// The rule along graph distance; groups are distances.
    pub distance_verdict: Amplification,
    /// Either rule found amplification beyond the allowances.
    pub amplified: bool,
    /// The simulations, in the order of `sizes`.
    pub runs: Vec<SweepRun>,
    /// Whether every simulation kept the bound (5) (false also when it does not apply).
    pub bound_holds: bool,
    /// The sizes whose simulation the growth check flags, and those it fails (a subset).
    pub growth_flagged: Vec<usize>,
    pub growth_failed: Vec<usize>,
}

#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error(
        "a run across sizes needs a family: topology.kind = \"circles\", \"ring\", \"path\" \
         or a square \"grid\"; this spec's topology is {0}"
    )]
    NotAFamily(String),
    #[error("{flag} needs {needs}; this spec's topology is {found}{hint}")]
    WrongSizing {
        flag: &'static str,
        needs: &'static str,
        found: String,
        /// The flag that fits the spec, as advice.
        hint: String,
    },
    #[error("{flag} {size}: {why}")]
    BadSize {
        flag: &'static str,
        size: usize,
        why: String,
    },
    #[error("a sweep needs at least one size")]
    Empty,
    #[error(transparent)]
    Network(#[from] NetworkError),
    #[error("{instance}: {source}")]
    Run { instance: String, source: RunError },
}

/// How the topology of `spec` is written, for messages: `ring 50`, `grid 10 x 12`, `edges`.
fn written(spec: &Spec) -> String {
    use crate::spec::TopologyKind as K;
    match &spec.topology.kind {
        K::Circles { circles } => format!("circles ({circles})"),
        K::Ring { agents } => format!("ring ({agents} agents)"),
        K::Path { agents } => format!("path ({agents} agents)"),
        K::Grid { rows, cols } => format!("grid ({rows} x {cols})"),
        K::Edges { .. } => "explicit edges".into(),
    }
}

/// The family of `spec` and how it is sized; refuses a spec that is none (explicit edges, a
/// grid that is not square).
pub fn sizing_of(spec: &Spec) -> Result<(Family, Sizing), SweepError> {
    let family =
        Family::of(&spec.topology.kind).ok_or_else(|| SweepError::NotAFamily(written(spec)))?;
    let sizing = family
        .sizing()
        .ok_or_else(|| SweepError::NotAFamily(written(spec)))?;
    Ok((family, sizing))
}

/// Checks that `sizes`, given with the flag of `sizing`, fit the family of `spec`.
pub fn check_sizes(spec: &Spec, sizing: Sizing, sizes: &[usize]) -> Result<(), SweepError> {
    let (family, own) = match sizing_of(spec) {
        Ok(f) => f,
        Err(SweepError::NotAFamily(found)) => {
            let hint = if matches!(spec.topology.kind, crate::spec::TopologyKind::Edges { .. }) {
                ": an edge list is one network, not a family of sizes; `scalecert check SPEC` simulates it and judges non-amplification along graph distance"
            } else {
                ""
            };
            return Err(SweepError::WrongSizing {
                flag: sizing.flag(),
                needs: sizing.topologies(),
                found,
                hint: hint.to_string(),
            });
        }
        Err(e) => return Err(e),
    };
    if own != sizing {
        return Err(SweepError::WrongSizing {
            flag: sizing.flag(),
            needs: sizing.topologies(),
            found: written(spec),
            hint: format!("; give {} A..=B", own.flag()),
        });
    }
    let own_size = family.size();
    if let Some(p) = spec.agent.custom().and_then(|c| {
        c.parameters
            .iter()
            .find(|p| matches!(p.values, crate::spec::ParameterValues::PerAgent(_)))
    }) {
        if let Some(&size) = sizes.iter().find(|&&k| k != own_size) {
            return Err(SweepError::BadSize {
                flag: sizing.flag(),
                size,
                why: format!(
                    "agent.parameters.{} gives one value per agent of this spec's network, so only its own size {own_size} can be simulated; give one number for every agent to run other sizes",
                    p.name
                ),
            });
        }
    }
    if let Some(d) = &spec.topology.delays {
        if let Some(&size) = sizes.iter().find(|&&k| k != own_size) {
            let source = d.file.as_deref().unwrap_or("topology.delays");
            return Err(SweepError::BadSize {
                flag: sizing.flag(),
                size,
                why: format!(
                    "{source} gives one delay per link of this spec's network, so only its own size {own_size} can be simulated; give protocol.delay alone to run other sizes"
                ),
            });
        }
    }
    if let Some(&size) = sizes.iter().find(|&&k| k < family.smallest()) {
        let least = family.smallest();
        return Err(SweepError::BadSize {
            flag: sizing.flag(),
            size,
            why: match family {
                Family::Grid { .. } => format!(
                    "a grid has a side of at least {least} (a network has at least 2 agents); start the range at {least}"
                ),
                f => format!(
                    "a {} has at least {least} agents; start the range at {least}",
                    f.kind()
                ),
            },
        });
    }
    Ok(())
}

/// The instance of the family of `spec` with `size` (circles, agents or side).
pub fn instance(spec: &Spec, size: usize) -> Result<(Spec, Network), SweepError> {
    let (family, _) = sizing_of(spec)?;
    let mut s = spec.clone();
    s.topology.kind = family.resized(size);
    let net = Network::build(&s.topology)?;
    Ok((s, net))
}

/// Simulate every size in `sizes` (in parallel) and keep the sweep's record of each, in the
/// order of `sizes`; `done` is called once per finished simulation (for a progress bar;
/// any thread). A shard of a sweep is this on its share of the sizes.
pub fn simulate_instances(
    spec: &Spec,
    cert: &Certificate,
    sizes: &[usize],
    opts: &SimOptions,
    done: &(dyn Fn() + Sync),
) -> Result<Vec<SweepRun>, SweepError> {
    let (_, sizing) = sizing_of(spec)?;
    sizes
        .par_iter()
        .map(|&k| {
            let (s, net) = instance(spec, k)?;
            let sim = simulate(&s, &net, cert, opts, None).map_err(|e| SweepError::Run {
                instance: sizing.label(k, net.agents()),
                source: e,
            })?;
            done();
            Ok(SweepRun::new(&s, &net, &sim))
        })
        .collect()
}

/// Simulate every size in `sizes` and conclude; see [`simulate_instances`] and
/// [`conclude`].
pub fn sweep(
    spec: &Spec,
    cert: &Certificate,
    sizes: &[usize],
    opts: &SimOptions,
    done: &(dyn Fn() + Sync),
) -> Result<Sweep, SweepError> {
    if sizes.is_empty() {
        return Err(SweepError::Empty);
    }
    let (_, sizing) = sizing_of(spec)?;
    let runs = simulate_instances(spec, cert, sizes, opts, done)?;
    Ok(conclude(Some(sizing), runs))
}

/// Entry k: the largest `values(r)[k]` over the runs, and the largest allowance of those runs
/// (0 where none is claimed).
fn max_over_runs(
    runs: &[SweepRun],
    values: impl Fn(&SweepRun) -> &Vec<f64>,
) -> (Vec<f64>, Vec<f64>) {
    let n = runs.iter().map(|r| values(r).len()).max().unwrap_or(0);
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

/// One rule of the module documentation: group g has the maximum `per[g]`, the allowance
/// `res[g]` and the distance `distance[g]` from the disturbance; `name(g)` is how the verdict
/// names it. Of the comparisons beyond the tolerances, the one with the largest excess is
/// reported (ties: the smallest (nearer, farther) names).
///
/// O(G log G): a farther group is compared with the nearer group of the smallest limit
/// (M_near ± a_near) (1 + REL_TOL) + ABS_TOL, which decides every comparison it is in.
pub fn compare_groups(
    per: &[f64],
    res: &[f64],
    distance: &[usize],
    name: impl Fn(usize) -> usize,
) -> Amplification {
    let limit = |m: f64| m * (1.0 + REL_TOL) + ABS_TOL;
    let mut order: Vec<usize> = (0..per.len()).collect();
    order.sort_by_key(|&g| (distance[g], name(g)));
    // The worst excess so far: (excess, nearer name, farther name).
    type Worst = Option<(f64, usize, usize)>;
    // The smallest limit so far and its group's name.
    type Least = Option<(f64, usize)>;
    let keep = |w: &mut Worst, excess: f64, near: usize, far: usize| {
        let better = match *w {
            None => true,
            Some((e, n, f)) => excess
                .total_cmp(&e)
                .then_with(|| (n, f).cmp(&(near, far)))
                .is_gt(),
        };
        if excess > 0.0 && better {
            *w = Some((excess, near, far));
        }
    };
    // The smallest limits over the groups strictly nearer: (limit, name) for the resolved
    // comparison (M + a) and the unresolved one (M - a).
    let smaller = |best: &mut Least, v: f64, g: usize| {
        if best.is_none_or(|(b, n)| v.total_cmp(&b).then_with(|| g.cmp(&n)).is_lt()) {
            *best = Some((v, g));
        }
    };
    let (mut high, mut low): (Least, Least) = (None, None);
    let (mut resolved, mut unresolved): (Worst, Worst) = (None, None);
    let mut i = 0;
    while i < order.len() {
        let d = distance[order[i]];
        let batch: Vec<usize> = order[i..]
            .iter()
            .copied()
            .take_while(|&g| distance[g] == d)
            .collect();
        for &far in &batch {
            if let Some((l, near)) = high {
                keep(&mut resolved, (per[far] - res[far]) - l, near, name(far));
            }
            if let Some((l, near)) = low {
                keep(&mut unresolved, (per[far] + res[far]) - l, near, name(far));
            }
        }
        for &g in &batch {
            smaller(&mut high, limit(per[g] + res[g]), name(g));
            smaller(&mut low, limit(per[g] - res[g]), name(g));
        }
        i += batch.len();
    }
    match (resolved, unresolved) {
        (Some((_, near, far)), _) => Amplification::Amplified { near, far },
        (None, Some((_, near, far))) => Amplification::BelowResolution { near, far },
        (None, None) => Amplification::NotAmplified,
    }
}

/// The sweep's conclusions from its runs (in the order they are to be reported): the largest
/// deviation per circle and per graph distance over all runs, both rules and the bound. The
/// unsharded sweep and `merge` both conclude here, so their results are the same.
pub fn conclude(sizing: Option<Sizing>, runs: Vec<SweepRun>) -> Sweep {
    let (per_distance, per_distance_res) = max_over_runs(&runs, |r| &r.max_deviation_per_distance);
    let distances: Vec<usize> = (0..per_distance.len()).collect();
    let distance_verdict = compare_groups(&per_distance, &per_distance_res, &distances, |d| d);
    let (per_circle, per_circle_res, circle_verdict) = if sizing == Some(Sizing::Circles) {
        let mut disturbed: Vec<usize> = runs
            .iter()
            .flat_map(|r| r.disturbed_circles.iter().copied())
            .collect();
        disturbed.sort_unstable();
        disturbed.dedup();
        let (mut per, mut res) = max_over_runs(&runs, |r| &r.max_deviation_per_circle);
        let kmax = runs
            .iter()
            .map(|r| r.size)
            .max()
            .unwrap_or(0)
            .max(per.len());
        per.resize(kmax, 0.0);
        res.resize(kmax, 0.0);
        // Circle c (1-based) is |c - c_d| from the nearest disturbed circle c_d; with no
        // disturbance, c - 1 from the centre.
        let dist: Vec<usize> = (1..=kmax)
            .map(|c| {
                disturbed
                    .iter()
                    .map(|&d| c.abs_diff(d))
                    .min()
                    .unwrap_or(c - 1)
            })
            .collect();
        let verdict = compare_groups(&per, &res, &dist, |g| g + 1);
        (per, res, Some(verdict))
    } else {
        (Vec::new(), Vec::new(), None)
    };
    let amplified = distance_verdict.amplified().is_some()
        || circle_verdict.is_some_and(|v| v.amplified().is_some());
    Sweep {
        sizing,
        sizes: runs.iter().map(|r| r.size).collect(),
        per_circle_max: per_circle,
        per_circle_resolution: per_circle_res,
        per_distance_max: per_distance,
        per_distance_resolution: per_distance_res,
        circle_verdict,
        distance_verdict,
        amplified,
        bound_holds: runs.iter().all(|r| r.bound_holds),
        growth_flagged: runs
            .iter()
            .filter(|r| r.growth.flagged())
            .map(|r| r.size)
            .collect(),
        growth_failed: runs
            .iter()
            .filter(|r| r.growth.fails(r.bound_holds))
            .map(|r| r.size)
            .collect(),
        runs,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(size: usize, per: &[f64], resolution: f64) -> SweepRun {
        SweepRun {
            size,
            agents: 2 * size * (size + 1),
            max_deviation_per_circle: per.to_vec(),
            disturbed_circles: vec![1],
            max_deviation_per_distance: per.to_vec(),
            bound_holds: true,
            growth: crate::sim::Growth::decayed(80.0, 1e-3, 1e-6),
            resolution: Some(resolution),
            steps: 1,
            rhs_evaluations: 1,
        }
    }

    #[test]
    fn a_decay_resolved_everywhere_is_not_amplified() {
        let s = conclude(
            Some(Sizing::Circles),
            vec![run(3, &[1e-2, 1e-3, 1e-4], 1e-7)],
        );
        assert_eq!(s.circle_verdict, Some(Amplification::NotAmplified));
        assert!(!s.amplified);
        assert_eq!(s.per_circle_resolution, [1e-7; 3]);
    }

    #[test]
    fn a_growth_within_the_allowance_is_below_resolution_not_amplification() {
        // Circle 3 exceeds circle 2 by 5e-8 (far beyond 1e-3 relative and 1e-9 absolute),
        // but both are known to 1e-7 only.
        let s = conclude(
            Some(Sizing::Circles),
            vec![run(3, &[1e-2, 1e-7, 1.5e-7], 1e-7)],
        );
        assert_eq!(
            s.circle_verdict,
            Some(Amplification::BelowResolution { near: 2, far: 3 })
        );
        assert!(!s.amplified);
        assert_eq!(s.circle_verdict.and_then(Amplification::amplified), None);
        // The same numbers without an allowance are an amplification.
        let s = conclude(
            Some(Sizing::Circles),
            vec![run(3, &[1e-2, 1e-7, 1.5e-7], 0.0)],
        );
        assert_eq!(
            s.circle_verdict,
            Some(Amplification::Amplified { near: 2, far: 3 })
        );
        assert_eq!(
            s.circle_verdict.and_then(Amplification::amplified),
            Some((2, 3))
        );
    }

    #[test]
    fn a_growth_beyond_the_allowance_is_amplification() {
        // 1e-5 + 1e-7 on circle 2 against at least 1e-3 - 1e-7 on circle 3.
        let s = conclude(
            Some(Sizing::Circles),
            vec![run(3, &[1e-2, 1e-5, 1e-3], 1e-7)],
        );
        assert_eq!(
            s.circle_verdict,
            Some(Amplification::Amplified { near: 2, far: 3 })
        );
        assert!(s.amplified);
    }

    #[test]
    fn each_circle_takes_the_largest_allowance_of_the_runs_that_contain_it() {
        let s = conclude(
            Some(Sizing::Circles),
            vec![run(1, &[1e-2], 1e-9), run(2, &[5e-3, 1e-4], 1e-6)],
        );
        assert_eq!(s.per_circle_max, [1e-2, 1e-4]);
        assert_eq!(s.per_circle_resolution, [1e-6, 1e-6]);
        assert_eq!(s.circle_verdict, Some(Amplification::NotAmplified));
    }

    /// The O(G log G) rule against the definition: every pair (nearer, farther), the largest
    /// excess, ties by the smallest names.
    #[test]
    fn the_grouped_comparison_matches_every_pair() {
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        for _ in 0..2000 {
            let g = 1 + (next() % 9) as usize;
            // Few distinct values, so ties happen.
            let per: Vec<f64> = (0..g)
                .map(|_| [1e-3, 2e-3, 5e-3, 0.0][(next() % 4) as usize])
                .collect();
            let res: Vec<f64> = (0..g).map(|_| [0.0, 1e-3][(next() % 2) as usize]).collect();
            let dist: Vec<usize> = (0..g).map(|_| (next() % 4) as usize).collect();
            let limit = |m: f64| m * (1.0 + REL_TOL) + ABS_TOL;
            type Pair = Option<(f64, usize, usize)>;
            let (mut resolved, mut unresolved): (Pair, Pair) = (None, None);
            for near in 0..g {
                for far in 0..g {
                    if dist[far] > dist[near] {
                        let e = (per[far] - res[far]) - limit(per[near] + res[near]);
                        if e > 0.0 && resolved.is_none_or(|w| e > w.0) {
                            resolved = Some((e, near, far));
                        }
                        let e = (per[far] + res[far]) - limit(per[near] - res[near]);
                        if e > 0.0 && unresolved.is_none_or(|w| e > w.0) {
                            unresolved = Some((e, near, far));
                        }
                    }
                }
            }
            let expected = match (resolved, unresolved) {
                (Some((_, near, far)), _) => Amplification::Amplified { near, far },
                (None, Some((_, near, far))) => Amplification::BelowResolution { near, far },
                (None, None) => Amplification::NotAmplified,
            };
            assert_eq!(
                compare_groups(&per, &res, &dist, |g| g),
                expected,
                "{per:?} {res:?} {dist:?}"
            );
        }
    }

    #[test]
    fn growth_along_the_graph_is_amplification_for_every_family() {
        let mut r = run(5, &[], 1e-9);
        r.max_deviation_per_distance = vec![1e-2, 2e-3, 5e-3];
        let s = conclude(Some(Sizing::Agents), vec![r]);
        assert_eq!(
            s.distance_verdict,
            Amplification::Amplified { near: 1, far: 2 }
        );
        assert_eq!(s.circle_verdict, None);
        assert!(s.amplified);
    }
}
