//! `check`: the CI gate across N. For each instance of the family (each size in its
//! [`Sizing`]: circles, agents or side; or the spec's own network), five checks:
//!
//! - `certificate`: C1-C3 per agent on the instance's explicit graph, at the uniform
//!   certificate's transform (the reduced matrices of Lemma 1, [`explicit_check`]);
//! - `uniform`: the per-agent maxima agree with the per-class evaluation of the instance and
//!   do not exceed the uniform certificate (equal when the instance has the worst class);
//! - `bound`: the simulation keeps the bound (5) with the uniform certificate's constants;
//! - `amplification`: within the simulation, no agent farther from the disturbance along the
//!   graph (and, for circles, no circle farther) has a larger maximum deviation than a nearer
//!   one (the sweep's rules and tolerances, [`crate::sim::compare_groups`]);
//! - `growth`: the simulated deviation does not keep growing ([`crate::sim::growth`]: it
//!   fails as it fails `simulate`);
//!
//! and, for a family, one check of the whole range, `non-amplification` across every
//! simulation (the sweep's conclusion). The report concludes from per-instance records, so
//! shards of a check merge into exactly the unsharded report ([`super::shard`]).

use super::outcome::{Check, FailureType, Instance, Outcome, Status};
use crate::certify::{
    agent_check, certificate_problem, explicit_check, rows_check, same_sum, Certificate,
    ExplicitCheck, Problem, Verdict,
};
use crate::interval::Interval;
use crate::network::{Family, Network, Sizing, MAX_CIRCLES};
use crate::numfmt::{self, Rounding};
use crate::sim::{
    check_sizes, conclude, instance, simulate, Amplification, SimOptions, Sweep, SweepError,
    SweepRun,
};
use crate::spec::Spec;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

/// Why a check could not run at all (bad input).
#[derive(Debug, thiserror::Error)]
pub enum CheckError {
    #[error(transparent)]
    Sizes(#[from] SweepError),
    #[error("{0}")]
    Instance(String),
    #[error(
        "topology.circles = {0}: check covers at most {MAX_CIRCLES} circles; give --circles A..=B"
    )]
    TooMany(usize),
    #[error("certificate.weights weighs the agents with a per-agent eta, so the certificate holds for the spec's own network only and {0} would check sizes it does not cover; drop {0}, or set certificate.weights = \"uniform\" to check a range")]
    EtaSizes(&'static str),
}

/// The instances a check or a sweep covers: sizes of a family, or the spec's own network
/// (no sizing, the one size 0).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Scope {
    pub sizing: Option<Sizing>,
    pub sizes: Vec<usize>,
}

impl Scope {
    /// The sizes given with a flag, checked against the family of `spec`.
    pub fn of(spec: &Spec, sizing: Sizing, sizes: Vec<usize>) -> Result<Scope, SweepError> {
        check_sizes(spec, sizing, &sizes)?;
        Ok(Scope {
            sizing: Some(sizing),
            sizes,
        })
    }
}

/// The instances to check: `requested` (a flag's sizing and sizes), or without one: circles
/// 1..=topology.circles for the circles family, the spec's own size for the other families,
/// the spec's own network for explicit edges or a grid that is not square.
///
/// A per-agent eta (`certificate.weights`) certifies the spec's own network only: its check
/// covers that one size, and a requested sizing is refused.
pub fn instances(
    spec: &Spec,
    requested: Option<(Sizing, Vec<usize>)>,
) -> Result<Scope, CheckError> {
    let own_only = crate::certify::eta::per_agent(spec);
    if let Some((sizing, sizes)) = requested {
        if own_only {
            return Err(CheckError::EtaSizes(sizing.flag()));
        }
        return Ok(Scope::of(spec, sizing, sizes)?);
    }
    let family = Family::of(&spec.topology.kind);
    Ok(match family.and_then(|f| f.sizing().map(|z| (f, z))) {
        Some((f, sizing)) if own_only => Scope {
            sizing: Some(sizing),
            sizes: vec![f.size()],
        },
        Some((Family::Circles { circles }, sizing)) if circles <= MAX_CIRCLES => Scope {
            sizing: Some(sizing),
            sizes: (1..=circles).collect(),
        },
        Some((Family::Circles { circles }, _)) => return Err(CheckError::TooMany(circles)),
        Some((f, sizing)) => Scope {
            sizing: Some(sizing),
            sizes: vec![f.size()],
        },
        None => Scope {
            sizing: None,
            sizes: vec![0],
        },
    })
}

/// Run the checks of the instances of `scope` (from [`instances`]; without a sizing, the
/// spec's own network `net`) against the uniform certificate `cert` of `spec` on `net`, in
/// parallel, in the order of `sizes`, a subset of the scope's (a shard). `done` is called
/// once per finished instance (any thread).
pub fn check_instances(
    spec: &Spec,
    net: &Network,
    cert: &Certificate,
    (sizing, sizes): (Option<Sizing>, &[usize]),
    opts: &SimOptions,
    done: &(dyn Fn() + Sync),
) -> Result<Vec<Instance>, CheckError> {
    // The problem (slopes, gains, the family's classes) and the transform are the same for
    // every instance; only the graph changes.
    let p =
        certificate_problem(spec, net, cert).map_err(|e| CheckError::Instance(e.to_string()))?;
    let alpha: Vec<Interval> = cert.transform.iter().map(|&a| Interval::point(a)).collect();
    sizes
        .par_iter()
        .map(|&k| {
            let i = match sizing {
                None => check_one(spec, net, cert, (&p, &alpha), (sizing, k), opts),
                Some(z) => {
                    let (s, n) = instance(spec, k)
                        .map_err(|e| CheckError::Instance(format!("{} {k}: {e}", z.flag())))?;
                    check_one(&s, &n, cert, (&p, &alpha), (sizing, k), opts)
                }
            };
            done();
            Ok(i)
        })
        .collect()
}

fn check_one(
    spec: &Spec,
    net: &Network,
    cert: &Certificate,
    (p, alpha): (&Problem, &[Interval]),
    (sizing, k): (Option<Sizing>, usize),
    opts: &SimOptions,
) -> Instance {
    let explicit = match &p.general {
        // Rows weighed by a per-agent eta: the certificate's own, on its own network.
        Some(g) if g.agents.is_some() => rows_check(p, net, alpha),
        Some(_) => agent_check(spec, net, alpha, cert.norm),
        None => explicit_check(p, net, alpha),
    };
    let mut outcomes = vec![
        certificate_outcome(cert, explicit.as_ref(), net.agents()),
        uniform_outcome(cert, explicit.as_ref(), net),
    ];
    let (bound, run, evidence_bound, growth) = match simulate(spec, net, cert, opts, None) {
        Ok(sim) => {
            let ev = match &sim.eq5 {
                Ok(b) => json!({
                    "holds": b.holds, "verdict": b.verdict.as_str(), "tightness": b.tightness,
                    "t": b.worst.0, "deviation": b.worst.1, "bound": b.worst.2,
                    "allowance": b.allowance,
                }),
                Err(why) => json!({ "applicable": false, "reason": why.to_string() }),
            };
            let outcome = match &sim.eq5 {
                Ok(b) if b.verdict == crate::sim::Eq5Verdict::Holds => Outcome::passed(Check::Bound, format!(
                        "max_i |x_i - x_i*|_{p} / bound (5) <= {} over [0, {} s] (largest at t = {} s), beyond the integration allowance",
                        numfmt::format(b.tightness, 4, Rounding::Up), sim.horizon, b.worst.0, p = cert.norm.as_str()
                    ),
                ),
                Ok(b) if b.verdict == crate::sim::Eq5Verdict::BelowResolution => Outcome::passed(Check::Bound, format!(
                        "the bound (5) is nowhere exceeded by more than the integration allowance over [0, {} s]; at t = {} s the deviation {} and the bound {} differ by less than the allowance {}: below the integrator's resolution",
                        sim.horizon, b.worst.0,
                        numfmt::format(b.worst.1, 4, Rounding::Nearest),
                        numfmt::format(b.worst.2, 4, Rounding::Up),
                        numfmt::format(b.allowance, 2, Rounding::Up)
                    ),
                ),
                Ok(b) => Outcome::failed(Check::Bound, FailureType::Bound5, format!(
                        "at t = {} s the deviation {} exceeds the bound (5) {} by more than the integration allowance {}",
                        b.worst.0,
                        numfmt::format(b.worst.1, 7, Rounding::Nearest),
                        numfmt::format(b.worst.2, 7, Rounding::Up),
                        numfmt::format(b.allowance, 3, Rounding::Up)
                    ),
                ),
                // Without the uniform certificate nothing is proven for this instance's
                // simulation: a failure, so an uncertified spec never passes a check.
                Err(why) if !cert.certified() => Outcome::failed(Check::Bound, FailureType::NotCertified, format!("the bound (5) does not apply: {why}"),
                ),
                Err(why) => Outcome::failed(Check::Bound, FailureType::Bound5, format!("the bound (5) could not be checked: {why}"),
                ),
            };
            let run = Some(SweepRun::new(spec, net, &sim));
            let growth = growth_outcome(&sim, cert);
            (outcome, run, ev, growth)
        }
        Err(e) => (
            Outcome::failed(
                Check::Bound,
                FailureType::Simulation,
                format!("the simulation failed: {e}"),
            ),
            None,
            json!({ "error": e.to_string() }),
            Outcome::failed(
                Check::Growth,
                FailureType::Simulation,
                "no simulation to check (it failed)".into(),
            ),
        ),
    };
    outcomes.push(bound);
    outcomes.push(match &run {
        Some(r) => amplification_outcome(Check::Amplification, &conclude(sizing, vec![r.clone()])),
        None => Outcome::failed(
            Check::Amplification,
            FailureType::Simulation,
            "no simulation to check (it failed)".into(),
        ),
    });
    outcomes.push(growth);
    Instance {
        sizing,
        size: k,
        agents: net.agents(),
        outcomes,
        evidence: json!({
            "explicit": explicit.as_ref().map(ExplicitCheck::to_json),
            "bound": evidence_bound,
        }),
        run,
    }
}

fn certificate_outcome(cert: &Certificate, e: Option<&ExplicitCheck>, agents: usize) -> Outcome {
    let fail = |failure: FailureType, m: String| Outcome::failed(Check::Certificate, failure, m);
    if let Verdict::Inconclusive { reason } = &cert.verdict {
        if !cert.c1.holds {
            return fail(FailureType::Inconclusive, reason.clone());
        }
    }
    if !cert.c1.holds {
        return fail(
            FailureType::C1,
            format!(
                "C1 fails: psi(0) != 0 (|psi(0)| >= {}), the desired positions are not an equilibrium",
                numfmt::lower(cert.c1.value)
            ),
        );
    }
    let Some(e) = e else {
        return fail(
            FailureType::Inconclusive,
            "a verified bound failed on the explicit graph; C2 and C3 are undecided".into(),
        );
    };
    let (sigma_bar, sigma_under) = (-e.c2_max, e.c3_max);
    // NaN (an overflowed sum) fails rather than passes.
    if e.c2_max.is_nan() || e.c2_max >= 0.0 {
        fail(
            FailureType::C2,
            format!(
                "C2 fails at agent {}: mu_{p}(T_i A_ii T_i^-1) + sum_j ||T_i A_ij T_j^-1||_{p} <= {} is not negative",
                e.c2_worst_agent, numfmt::upper(e.c2_max), p = cert.norm.as_str()
            ),
        )
    } else if sigma_under.is_nan() || sigma_under >= sigma_bar || !e.certified {
        fail(
            FailureType::C3,
            format!(
                "C3 fails at agent {}: sum_j ||T_i B_ij T_j^-1||_{p} <= {} is not below sigma_bar >= {} (agent {})",
                e.c3_worst_agent, numfmt::upper(sigma_under), numfmt::lower(sigma_bar), e.c2_worst_agent, p = cert.norm.as_str()
            ),
        )
    } else {
        Outcome::passed(Check::Certificate, format!(
                "C1-C3 hold for all {agents} agents: sigma_bar >= {} (agent {}) > sigma_under <= {} (agent {}), margin >= {}",
                numfmt::lower(sigma_bar),
                e.c2_worst_agent,
                numfmt::upper(sigma_under),
                e.c3_worst_agent,
                numfmt::lower(crate::interval::sub_down(sigma_bar, sigma_under))
            ),
        )
    }
}

fn uniform_outcome(cert: &Certificate, e: Option<&ExplicitCheck>, net: &Network) -> Outcome {
    let Some(e) = e else {
        return Outcome::failed(
            Check::Uniform,
            FailureType::Inconclusive,
            "no explicit check to compare with the uniform certificate".into(),
        );
    };
    // Upper bounds compared with each other: 17 significant digits rounded up, so two
    // different doubles never print alike.
    let up = |x: f64| numfmt::format(x, 17, Rounding::Up);
    let (u2, u3) = (up(cert.c2.value), up(cert.c3.value));
    let (c2u, c3u) = (cert.c2.value, cert.c3.value);
    let within = |x: f64, u: f64| x <= u || same_sum(x, u);
    let (c2, c3) = (up(e.c2_max), up(e.c3_max));
    let what = if cert.uniform_in_n {
        "the uniform certificate"
    } else {
        "the certificate of the spec's network"
    };
    if !e.consistent {
        Outcome::failed(Check::Uniform, FailureType::Uniform, format!(
                "the per-agent maxima (C2 {c2}, C3 {c3}) disagree with the per-class evaluation of this instance"
            ),
        )
    } else if !within(e.c2_max, c2u) || !within(e.c3_max, c3u) {
        Outcome::failed(
            Check::Uniform,
            FailureType::Uniform,
            format!("the per-agent maxima exceed {what}: C2 {c2} vs {u2}, C3 {c3} vs {u3}"),
        )
    } else if same_sum(e.c2_max, c2u) && same_sum(e.c3_max, c3u) {
        Outcome::passed(
            Check::Uniform,
            format!("per-agent maxima equal {what}: C2 {c2}, C3 {c3}"),
        )
    } else {
        // Below the uniform values: right only when the instance lacks the class that
        // attains them (the per-class values are the same in every instance).
        let present = net.classes();
        let lacks =
            |w: Option<crate::network::AgentClass>| w.is_some_and(|c| !present.contains_key(&c));
        let c2_ok = same_sum(e.c2_max, c2u) || lacks(cert.c2.worst_class);
        let c3_ok = same_sum(e.c3_max, c3u) || lacks(cert.c3.worst_class);
        if c2_ok && c3_ok {
            Outcome::passed(Check::Uniform, format!(
                    "per-agent maxima are within {what} (this instance lacks its worst class): C2 {c2} <= {u2}, C3 {c3} <= {u3}"
                ),
            )
        } else {
            Outcome::failed(Check::Uniform, FailureType::Uniform, format!(
                    "the instance has the worst class of {what} but its maxima differ: C2 {c2} vs {u2}, C3 {c3} vs {u3}"
                ),
            )
        }
    }
}

/// The growth check of a simulation ([`crate::sim::growth`]): it fails as `simulate` does;
/// a flagged run that does not fail (no decay under a bound (5) that holds) passes, saying so.
fn growth_outcome(sim: &crate::sim::Simulation, cert: &Certificate) -> Outcome {
    let message = sim.growth.describe(sim.bound_holds(), cert.norm.as_str());
    if sim.growth_fails() {
        Outcome::failed(Check::Growth, FailureType::Growth, message)
    } else if sim.growth.flagged() {
        Outcome::flagged(Check::Growth, message)
    } else {
        Outcome::passed(Check::Growth, message)
    }
}

/// The sweep's rules as an outcome: it fails when either finds amplification, naming the
/// groups and their numbers.
fn amplification_outcome(check: Check, s: &Sweep) -> Outcome {
    let tol = format!(
        "the relative tolerance {:e} and the integration allowances",
        crate::sim::REL_TOL
    );
    // An uncertified run claims no integration allowance: its numbers carry no error bound,
    // and the message says so rather than print an allowance of 0.
    let claimed = s.runs.iter().any(|r| r.resolution.is_some());
    let allowance = |a: f64| {
        if claimed {
            format!("allowance {a:.1e}")
        } else {
            "no allowance".to_string()
        }
    };
    let unbounded = if claimed {
        ""
    } else {
        " (without C1-C3 no integration allowance is claimed: the deviations carry no error bound)"
    };
    let mut failures = Vec::new();
    let mut passes = Vec::new();
    if let Some(v) = s.circle_verdict {
        let per = &s.per_circle_max;
        let res = &s.per_circle_resolution;
        match v {
            Amplification::Amplified { near, far } => failures.push(format!(
                "circle {far} reaches {:.6e} ({}), more than the nearer circle {near} ({:.6e}, {}), beyond {tol}{unbounded}",
                per[far - 1], allowance(res[far - 1]), per[near - 1], allowance(res[near - 1]),
            )),
            Amplification::BelowResolution { near, far } => passes.push(format!(
                "no circle exceeds a nearer one beyond {tol}; below the integrator's resolution: circle {far} ({:.3e}) against the nearer circle {near} ({:.3e}) is within the allowance {:.1e}",
                per[far - 1], per[near - 1], res[far - 1].max(res[near - 1]),
            )),
            Amplification::NotAmplified => passes.push(match (per.first(), per.last()) {
                (Some(a), Some(b)) if per.len() > 1 => format!(
                    "no circle exceeds a nearer one beyond {tol}: {a:.3e} on circle 1 to {b:.3e} on circle {}",
                    per.len()
                ),
                (Some(a), _) => format!("one circle: {a:.3e}"),
                _ => "no circles".into(),
            }),
        }
    }
    let per = &s.per_distance_max;
    let res = &s.per_distance_resolution;
    match s.distance_verdict {
        Amplification::Amplified { near, far } => failures.push(format!(
            "the agents at distance {far} from the disturbance reach {:.6e} ({}), more than those at the nearer distance {near} ({:.6e}, {}), beyond {tol}{unbounded}",
            per[far], allowance(res[far]), per[near], allowance(res[near]),
        )),
        Amplification::BelowResolution { near, far } => passes.push(format!(
            "along the graph no distance exceeds a nearer one beyond {tol}; below the integrator's resolution: distance {far} ({:.3e}) against the nearer distance {near} ({:.3e}) is within the allowance {:.1e}",
            per[far], per[near], res[far].max(res[near]),
        )),
        Amplification::NotAmplified => passes.push(match (per.first(), per.last()) {
            (Some(a), Some(b)) if per.len() > 1 => format!(
                "along the graph no agent farther from the disturbance exceeds a nearer one beyond {tol}: {a:.3e} at distance 0 to {b:.3e} at distance {}",
                per.len() - 1
            ),
            (Some(a), _) => format!("along the graph: the disturbance reaches only distance 0 ({a:.3e})"),
            _ => "along the graph: no disturbed agent, nothing to compare".into(),
        }),
    }
    if failures.is_empty() {
        Outcome::passed(check, passes.join("; "))
    } else {
        Outcome::failed(check, FailureType::Amplification, failures.join("; "))
    }
}

/// A whole check: the instances and the family's conclusion.
#[derive(Clone, Debug)]
pub struct CheckRun {
    pub name: String,
    /// The uniform certificate's JSON (`certify --json`).
    pub certificate: Value,
    /// How the instances are sized (`None`: the spec's own network).
    pub sizing: Option<Sizing>,
    pub instances: Vec<Instance>,
    /// The family check and the sweep it concludes from (families only).
    pub family: Option<(Outcome, Sweep)>,
}

/// Conclude a check from its instances (in the order they are to be reported). The unsharded
/// check and `merge` both conclude here.
pub fn conclude_check(
    name: String,
    certificate: Value,
    sizing: Option<Sizing>,
    instances: Vec<Instance>,
) -> CheckRun {
    let family = sizing.map(|z| {
        let failed: Vec<String> = instances
            .iter()
            .filter(|i| i.run.is_none())
            .map(|i| i.size.to_string())
            .collect();
        let runs: Vec<SweepRun> = instances.iter().filter_map(|i| i.run.clone()).collect();
        let sweep = conclude(sizing, runs);
        let outcome = if failed.is_empty() {
            amplification_outcome(Check::NonAmplification, &sweep)
        } else {
            Outcome::failed(
                Check::NonAmplification,
                FailureType::Simulation,
                format!(
                    "the simulations of {} {} failed, so the family is not checked",
                    z.name(),
                    failed.join(", ")
                ),
            )
        };
        (outcome, sweep)
    });
    CheckRun {
        name,
        certificate,
        sizing,
        instances,
        family,
    }
}

impl CheckRun {
    pub(super) fn all(&self) -> impl Iterator<Item = &Outcome> {
        self.instances
            .iter()
            .flat_map(|i| i.outcomes.iter())
            .chain(self.family.iter().map(|f| &f.0))
    }

    /// (tests, failures, skipped).
    pub fn counts(&self) -> (usize, usize, usize) {
        let n = |s: Status| self.all().filter(|o| o.status == s).count();
        (self.all().count(), n(Status::Failed), n(Status::Skipped))
    }

    /// Every check holds (skipped checks do not fail a check run; an uncertified spec fails
    /// its `certificate` checks).
    pub fn passed(&self) -> bool {
        self.counts().1 == 0
    }

    /// The range of sizes, for headings: `circles 1..=10`, `agents 2..=200`, or `the spec's
    /// network`.
    pub(super) fn scope(&self) -> String {
        let ks: Vec<usize> = self.instances.iter().map(|i| i.size).collect();
        match (self.sizing, ks.first(), ks.last()) {
            (Some(z), Some(&a), Some(&b)) => {
                if ks.len() as u64 == (b as u64).saturating_sub(a as u64) + 1 {
                    format!("{} {a}..={b}", z.name())
                } else {
                    format!(
                        "{} {}",
                        z.name(),
                        ks.iter()
                            .map(|k| k.to_string())
                            .collect::<Vec<_>>()
                            .join(",")
                    )
                }
            }
            (None, Some(_), _) => "the spec's network".into(),
            _ => "no instances (an empty shard)".into(),
        }
    }

    /// The object of `check --json` (and of `merge` on check parts).
    pub fn to_json(&self) -> Value {
        let (tests, failures, skipped) = self.counts();
        let nums = |v: &[f64]| {
            v.iter()
                .map(|&x| if x.is_finite() { json!(x) } else { Value::Null })
                .collect::<Vec<_>>()
        };
        let mut m = serde_json::Map::new();
        m.insert("name".into(), json!(self.name));
        m.insert("passed".into(), json!(self.passed()));
        m.insert("tests".into(), json!(tests));
        m.insert("failures".into(), json!(failures));
        m.insert("skipped".into(), json!(skipped));
        m.insert("sizing".into(), json!(self.sizing.map(Sizing::name)));
        if let Some(z) = self.sizing {
            m.insert(
                z.name().into(),
                json!(self.instances.iter().map(|i| i.size).collect::<Vec<_>>()),
            );
        }
        m.insert("certificate".into(), self.certificate.clone());
        m.insert(
            "instances".into(),
            json!(self
                .instances
                .iter()
                .map(Instance::to_json)
                .collect::<Vec<_>>()),
        );
        m.insert(
            "family".into(),
            json!(self.family.as_ref().map(|(o, sweep)| {
                let mut f = serde_json::Map::new();
                f.insert("checks".into(), json!([o]));
                if sweep.circle_verdict.is_some() {
                    f.insert("per_circle_max".into(), json!(nums(&sweep.per_circle_max)));
                }
                f.insert(
                    "per_distance_max".into(),
                    json!(nums(&sweep.per_distance_max)),
                );
                f.insert(
                    "per_distance_resolution".into(),
                    json!(nums(&sweep.per_distance_resolution)),
                );
                Value::Object(f)
            })),
        );
        Value::Object(m)
    }
}
