//! One simulation of the closed loop: integrate, observe the deviations over the continuous
//! solution, check the bound (5) along the trajectory and whether the deviation keeps growing
//! ([`super::growth`]).
//!
//! # The integration allowance
//!
//! A simulated deviation is the true one up to the integrator's error, so every comparison
//! with the bound (5) and every printed deviation carries an allowance A(t) for it:
//!
//! ```text
//! delta_k = max_i ( |le_{x,i}|_p + sum_{k'=1..q} |le_{r,i,k'}|_p )        (step k, local)
//! G_k     = e^{-lambda_hat h_k} G_{k-1} + delta_k,  G_0 = 0
//! A(t)    = 2 kappa (G_{k-1} + delta_k) + R(t)                           (t in step k)
//! ```
//!
//! with le the local error estimate of the step (the difference of the 5th- and 4th-order
//! solutions that the step-size control accepted the step on), each entry enlarged by one ulp
//! of the stored value for the rounding of the update; for the unicycle le_{x,i} is the hand's,
//! |le_p|_p + sqrt(2) l |le_theta|. R(t) is the rounding of the deviation's evaluation (for the
//! unicycle, 4 ulps of the hand and x_i*(t), which are absolute positions) plus 4 ulps of the
//! deviation's norm.
//!
//! Why: the computed solution is the exact solution perturbed, at each step t_k, by that
//! step's local error (Lady Windermere's fan). C1-C3 bound the slopes of psi, not psi itself,
//! so the estimate behind (5) applies to the difference of two solutions of the same closed
//! loop (same disturbance, W = 0): a perturbation of size delta_k in the history norm
//! (|x|_p + sum_k |zeta_k|_p, the perturbation of r is that of zeta) at t_k is at most
//! kappa e^{-lambda_hat (t - t_k)} delta_k at t. Summing over the steps gives kappa G. The
//! factor 2 covers what the local estimate does not see: the continuous extension between
//! step points (the samples and the located peaks, of the same order as the local error) and
//! the interpolated delayed values each step reads (of the same order again, entering the step
//! multiplied by h times a gain). The estimate over-estimates the local error of the 5th-order
//! solution the integrator continues with. For a local certificate the argument holds while
//! the trajectory stays in the coupling box, which `stayed_in_box` reports.
//!
//! Without C1-C3 there is no contraction to damp the errors, so no allowance: the deviations
//! of an uncertified run are printed without a resolution.

use super::dde::{integrate, DdeSettings, SimError};
use super::eq5::{terms, DisturbanceTerms, Eq5Terms, NotApplicable};
use super::growth::{Growth, GrowthRecorder};
use super::model::{ClosedLoop, ModelError, ModelOptions};
use super::record::{max_keeping_nan, Recorder};
use crate::certify::Certificate;
use crate::network::Network;
use crate::spec::{Norm, Spec};
use std::sync::atomic::AtomicBool;

/// Knobs of one simulation.
#[derive(Clone, Debug)]
pub struct SimOptions {
    pub horizon: f64,
    pub rtol: f64,
    pub atol: f64,
    /// Largest step (seconds).
    pub h_max: f64,
    /// Record deviation norms on a uniform grid of this spacing (for CSV output and figures).
    pub record_every: Option<f64>,
    pub model: ModelOptions,
}

impl SimOptions {
    /// The spec's `[simulation]` settings; atol = rtol * 1e-3. The tolerances act on error
    /// coordinates ([`DdeSystem::tolerance_origin`](crate::sim::DdeSystem::tolerance_origin)):
    /// deviations e_i, zeta_{i,k} = r_{i,k} + dbar_i^{(k-1)}, which are O(1e-2..1) in the
    /// transient and go to 0, not the absolute positions or the ramp. A deviation far below
    /// atol is not resolved; the allowance (module docs) says how far it is.
    pub fn from_spec(spec: &Spec) -> SimOptions {
        SimOptions {
            horizon: spec.simulation.horizon,
            rtol: spec.simulation.rtol,
            atol: spec.simulation.rtol * 1e-3,
            h_max: f64::INFINITY,
            record_every: None,
            model: ModelOptions::default(),
        }
    }
}

/// What the comparison of the simulated deviation with the bound (5) shows, given the
/// integration allowance A(t) (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Eq5Verdict {
    /// deviation + A <= bound at every time checked: the bound holds beyond integration error.
    Holds,
    /// Never violated beyond integration error, but somewhere |deviation - bound| is within
    /// the allowance (e.g. a zero bound and a deviation that is zero to rounding): the run
    /// cannot tell, at the integrator's resolution, whether the bound is met there.
    BelowResolution,
    /// deviation - A > bound somewhere (or a deviation was NaN): the violation is resolved
    /// beyond integration error.
    Violated,
}

impl Eq5Verdict {
    /// `holds`, `below-resolution` or `violated` (the JSON `bound.verdict`).
    pub fn as_str(self) -> &'static str {
        match self {
            Eq5Verdict::Holds => "holds",
            Eq5Verdict::BelowResolution => "below-resolution",
            Eq5Verdict::Violated => "violated",
        }
    }
}

/// The check of the bound (5) along the simulation. It is evaluated at every step's samples
/// and end and at the located peak of the agent largest in each step, each at its own time.
#[derive(Clone, Debug, PartialEq)]
pub struct Eq5Check {
    pub verdict: Eq5Verdict,
    /// Not violated: the verdict is `Holds` or `BelowResolution` (the JSON `bound.holds`).
    pub holds: bool,
    /// max over the times checked of deviation(t) / bound(t), deviation = max_i |x_i - x_i*|_p,
    /// over the times where the deviation exceeds the allowance (elsewhere the ratio is
    /// integration noise); 0 when there is none.
    pub tightness: f64,
    /// (t, deviation, bound): the first violation; for `BelowResolution` the unresolved
    /// time where deviation - bound is largest; for `Holds` where the ratio was largest.
    pub worst: (f64, f64, f64),
    /// The integration allowance A at `worst`.
    pub allowance: f64,
    pub terms: Eq5Terms,
}

/// Deviation norms on a uniform time grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    pub times: Vec<f64>,
    /// Row-major: one row per time, one column per agent: |x_i - x_i*|_2.
    pub deviations: Vec<f64>,
    /// Per time: max_i |x_i - x_i*|_p in the certificate's norm p, the left side of (5).
    pub max_norm: Vec<f64>,
    /// Per time: the integration allowance on `max_norm` (the bound check's A(t), without
    /// the evaluation's rounding); meaningful only where the run claims one
    /// ([`Simulation::max_allowance`] is `Some`).
    pub allowance: Vec<f64>,
}

/// The outcome of one simulation.
#[derive(Clone, Debug)]
pub struct Simulation {
    pub agents: usize,
    pub horizon: f64,
    /// sup_t |x_i(t) - x_i*(t)|_2 per agent.
    pub max_deviation: Vec<f64>,
    /// For the circles topology: max over each circle's agents (circle 1 first).
    pub max_deviation_per_circle: Option<Vec<f64>>,
    /// max_i |x_i - x_i*|_2 at the horizon.
    pub final_deviation: f64,
    /// The integration allowance (module docs) at the horizon: `final_deviation` is the true
    /// value to within this. `None` without C1-C3 (no contraction damps the errors).
    pub final_allowance: Option<f64>,
    /// The largest allowance over the run: every `max_deviation` (and per-circle maximum) is
    /// the true sup to within this. `None` without C1-C3.
    pub max_allowance: Option<f64>,
    /// The check of (5), or why it does not apply.
    pub eq5: Result<Eq5Check, NotApplicable>,
    /// For a local certificate: whether every argument of psi stayed in the coupling box.
    pub stayed_in_box: Option<bool>,
    /// For custom agents with a state box: whether every agent stayed within it (every
    /// component of x_i - x_i* in [-box, box]) at every sample.
    pub stayed_in_state_box: Option<bool>,
    /// The equilibrium the deviations are measured from, when the spec asks for one.
    pub equilibrium: Option<crate::equilibrium::Equilibrium>,
    /// The unit of the deviations in words: " m" for the formations' positions, empty for
    /// custom agents, whose states have the user's units.
    pub unit: &'static str,
    /// Whether the deviation keeps growing over the last third of the horizon, or exceeds
    /// the bound's initial value ([`crate::sim::growth`]).
    pub growth: Growth,
    pub steps: usize,
    pub rejected_steps: usize,
    pub rhs_evaluations: usize,
    pub history_peak_bytes: usize,
    /// With a delay per link (`topology.delays`): the number of distinct delays, each read
    /// at its own t - tau_k(t).
    pub distinct_delays: Option<usize>,
    pub trajectory: Option<Trajectory>,
}

impl Simulation {
    /// Whether the bound (5) holds along the run (not violated beyond the allowance); false
    /// when it does not apply.
    pub fn bound_holds(&self) -> bool {
        matches!(&self.eq5, Ok(b) if b.holds)
    }

    /// Whether the growth check fails the run ([`Growth::fails`] given [`Self::bound_holds`]).
    pub fn growth_fails(&self) -> bool {
        self.growth.fails(self.bound_holds())
    }
}

/// What a caller watches of a simulation in progress.
#[derive(Clone, Copy, Default)]
pub struct Watch<'a> {
    /// Raised, the simulation stops before its next step with
    /// [`SimError::Cancelled`](super::SimError::Cancelled).
    pub cancel: Option<&'a AtomicBool>,
    /// Told the simulated time after every accepted step (a progress bar).
    pub progress: Option<&'a (dyn Fn(f64) + Sync)>,
}

/// Why a simulation could not run.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error("the integrator stopped: {0}")]
    Integrator(#[from] SimError),
}

/// Simulate the closed loop of `spec` on `net`; `cert` (same spec) supplies the constants of
/// the bound (5).
///
/// # Examples
/// ```
/// use scalecert::certify::{certify, CertifyOptions};
/// use scalecert::sim::{simulate, SimOptions};
///
/// let seed = include_str!("../../examples/seed.toml");
/// let spec = scalecert::spec::parse(seed, "seed.toml", &["simulation.horizon=5".parse()?])?;
/// let net = scalecert::network::Network::build(&spec.topology)?;
/// let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec))?;
/// let sim = simulate(&spec, &net, &cert, &SimOptions::from_spec(&spec), None)?;
/// assert_eq!(sim.max_deviation.len(), 220);
/// // The certified bound (5) holds along the simulated trajectory.
/// assert!(sim.eq5.as_ref().is_ok_and(|b| b.holds));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn simulate(
    spec: &Spec,
    net: &Network,
    cert: &Certificate,
    opts: &SimOptions,
    watch: Option<&Watch<'_>>,
) -> Result<Simulation, RunError> {
    let watch = watch.copied().unwrap_or_default();
    // The certificate's equilibrium, when it is this network's (same number of agents: a
    // family's instance of another size has its own).
    let known = cert
        .general
        .as_ref()
        .and_then(|g| g.equilibrium.as_ref())
        .filter(|_| cert.agents == net.agents());
    let model = ClosedLoop::around(spec, net, &opts.model, known)?.in_local_order(net);
    let n = spec.dimension;
    let offsets = spec
        .simulation
        .offsets
        .iter()
        .map(|(_, v)| {
            crate::measure::vec_norm_upper(
                &v.iter()
                    .map(|&x| super::eq5::written(x))
                    .collect::<Vec<_>>(),
                cert.norm,
            )
        })
        .fold(0.0, f64::max);
    let dist: Vec<DisturbanceTerms<'_>> = spec
        .disturbances
        .iter()
        .map(|d| DisturbanceTerms {
            agent: d.agent,
            polynomial: if opts.model.polynomial {
                &d.polynomial
            } else {
                &[]
            },
            residual: if opts.model.residual {
                &d.residual
            } else {
                &[]
            },
        })
        .collect();
    let bound_terms = terms(
        cert,
        spec.protocol.layers,
        n,
        spec.tau_max(),
        opts.horizon,
        offsets,
        &dist,
    );
    let agents = net.agents();
    let bound_copy = bound_terms.clone();
    let bound_ref = bound_copy.as_ref().ok();
    let mut rec = Recorder::new(
        &model,
        cert.norm,
        bound_ref,
        GrowthRecorder::new(opts.horizon, bound_ref.map(|b| b.at(0.0))),
        match (cert.certified(), cert.lambda_hat) {
            (true, Some(lambda)) => Some((cert.kappa, lambda)),
            _ => None,
        },
        spec.certificate.coupling_box,
        opts.record_every,
    );
    let settings = DdeSettings {
        t0: 0.0,
        t_end: opts.horizon,
        rtol: opts.rtol,
        atol: opts.atol,
        h_max: opts.h_max,
        h_init: None,
        max_steps: 10_000_000,
    };
    rec.progress = watch.progress;
    let stats = super::par::in_pool(|| integrate(&model, &settings, &mut rec, watch.cancel))?;
    let bound = bound_terms.map(|t| rec.judge.conclude(t));
    // The allowance is in the certificate's p-norm; the printed deviations are 2-norms, and
    // |v|_2 <= |v|_1, |v|_2 <= sqrt(n) |v|_inf.
    let to_two = match cert.norm {
        Norm::Inf => (n as f64).sqrt(),
        Norm::One | Norm::Two => 1.0,
    };
    let growth = rec.growth.finish(to_two, rec.contraction.is_some());
    let (final_allowance, max_allowance) = match rec.contraction {
        Some(_) => (
            Some(rec.final_allowance * to_two),
            Some(rec.max_allowance * to_two),
        ),
        None => (None, None),
    };
    // Per agent in the network's numbering.
    let mut max_deviation: Vec<f64> = rec.track.iter().map(|t| t.max).collect();
    let mut trajectory = rec.record.map(|(_, _, t)| t);
    if let Some(order) = model.order() {
        max_deviation = order.scatter(&max_deviation, 1);
        if let Some(t) = &mut trajectory {
            t.deviations = t
                .deviations
                .chunks_exact(agents)
                .flat_map(|row| order.scatter(row, 1))
                .collect();
        }
    }
    let per_circle = net.circle_indices().map(|circ| {
        let k = circ.iter().copied().max().unwrap_or(0) as usize;
        let mut m = vec![0.0_f64; k];
        for (i, &c) in circ.iter().enumerate() {
            let c = c as usize - 1;
            m[c] = max_keeping_nan(m[c], max_deviation[i]);
        }
        m
    });
    Ok(Simulation {
        agents,
        horizon: opts.horizon,
        max_deviation,
        max_deviation_per_circle: per_circle,
        final_deviation: rec.final_dev,
        final_allowance,
        max_allowance,
        eq5: bound,
        stayed_in_box: spec.certificate.coupling_box.map(|_| !rec.left_box),
        stayed_in_state_box: rec.state_limit.map(|_| !rec.left_state_box),
        equilibrium: model.equilibrium().cloned(),
        unit: if spec.agent.custom().is_some() {
            ""
        } else {
            " m"
        },
        growth,
        steps: stats.steps,
        rejected_steps: stats.rejected_steps,
        rhs_evaluations: stats.rhs_evaluations,
        history_peak_bytes: stats.history_peak_bytes,
        distinct_delays: net.delays().map(|d| d.distinct.len()),
        trajectory,
    })
}
