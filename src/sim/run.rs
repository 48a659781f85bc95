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

use super::dde::{integrate, DdeSettings, Observer, SimError, StepView};
use super::eq5::{terms, DisturbanceTerms, Eq5Terms, NotApplicable};
use super::growth::{Growth, GrowthRecorder};
use super::model::{ClosedLoop, ModelError, ModelOptions};
use crate::certify::Certificate;
use crate::interval::{add_up, sub_down};
use crate::network::Network;
use crate::spec::{Norm, Spec};
use std::ops::ControlFlow;
use std::sync::atomic::AtomicBool;

/// Samples per step at which deviations and the bound are evaluated (besides the step end);
/// a local maximum between samples is then located by golden-section search on the
/// continuous extension, so `max_deviation` is the sup over the continuous solution to the
/// accuracy of the interpolant.
const SAMPLES: usize = 4;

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

/// Why a simulation could not run.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error("the integrator stopped: {0}")]
    Integrator(#[from] SimError),
}

/// The larger of `a` and `b`, NaN when either is: `f64::max` ignores NaN, which would hide
/// a diverged simulation's deviations.
fn max_keeping_nan(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// The three-way judgement of every time at which the bound (5) is compared.
#[derive(Default)]
struct Judge {
    /// (ratio, t, deviation, bound, allowance) with the largest ratio among the times whose
    /// deviation exceeds the allowance.
    worst: Option<(f64, f64, f64, f64, f64)>,
    /// The first (t, deviation, bound, allowance) violated beyond the allowance, or NaN.
    violation: Option<(f64, f64, f64, f64)>,
    /// (deviation - bound, t, deviation, bound, allowance): of the times the allowance
    /// cannot decide, the one closest to a violation.
    unresolved: Option<(f64, f64, f64, f64, f64)>,
    /// The first time judged, for a run with nothing else to show.
    first: Option<(f64, f64, f64, f64)>,
}

impl Judge {
    /// Violated when deviation - allowance > bound (rounded down), holding there when
    /// deviation + allowance <= bound (rounded up), undecided in between.
    fn judge(&mut self, t: f64, dev: f64, bound: f64, allowance: f64) {
        self.first.get_or_insert((t, dev, bound, allowance));
        if dev.is_nan() || bound.is_nan() || allowance.is_nan() {
            self.violation.get_or_insert((t, dev, bound, allowance));
            return;
        }
        if sub_down(dev, allowance) > bound {
            self.violation.get_or_insert((t, dev, bound, allowance));
        } else if add_up(dev, allowance) > bound {
            let excess = dev - bound;
            if self.unresolved.is_none_or(|u| excess > u.0) {
                self.unresolved = Some((excess, t, dev, bound, allowance));
            }
        }
        if dev > allowance {
            // bound > 0 unless this is a violation (then the ratio is +inf).
            let ratio = dev / bound;
            if self.worst.is_none_or(|w| ratio > w.0) {
                self.worst = Some((ratio, t, dev, bound, allowance));
            }
        }
    }

    fn conclude(&self, terms: Eq5Terms) -> Eq5Check {
        let tightness = self.worst.map_or(0.0, |w| w.0);
        let (verdict, (t, dev, bound, allowance)) = if let Some(v) = self.violation {
            (Eq5Verdict::Violated, v)
        } else if let Some(u) = self.unresolved {
            (Eq5Verdict::BelowResolution, (u.1, u.2, u.3, u.4))
        } else if let Some(w) = self.worst {
            (Eq5Verdict::Holds, (w.1, w.2, w.3, w.4))
        } else {
            (
                Eq5Verdict::Holds,
                self.first.unwrap_or((0.0, 0.0, terms.at(0.0), 0.0)),
            )
        };
        Eq5Check {
            verdict,
            holds: verdict != Eq5Verdict::Violated,
            tightness,
            worst: (t, dev, bound),
            allowance,
            terms,
        }
    }
}

/// The factor on kappa G in the allowance: the continuous extension and the interpolated
/// delayed values (module docs).
const ALLOWANCE_SAFETY: f64 = 2.0;

struct Recorder<'a> {
    model: &'a ClosedLoop,
    net: &'a Network,
    /// Deviations of all agents at the current sample (n per agent).
    all_dev: Vec<f64>,
    p: Norm,
    max_dev: Vec<f64>,
    final_dev: f64,
    bound: Option<&'a Eq5Terms>,
    judge: Judge,
    growth: GrowthRecorder,
    /// (kappa, lambda_hat) of a certificate whose C1-C3 hold: the allowance's contraction.
    contraction: Option<(f64, f64)>,
    /// G: the local error estimates so far, each damped by e^{-lambda_hat (t - t_k)}.
    global: f64,
    /// The integration part 2 kappa (G_{k-1} + delta_k) of the allowance in the current step.
    allowance: f64,
    /// The largest allowance (p-norm) used at any sample, and the one at the last sample.
    max_allowance: f64,
    final_allowance: f64,
    box_limit: Option<f64>,
    left_box: bool,
    state_limit: Option<f64>,
    left_state_box: bool,
    record: Option<(f64, usize, Trajectory)>,
    full: Vec<f64>,
    dev: Vec<f64>,
    sample_max: Vec<(f64, usize)>,
    /// |dev_i|_2 at the current step's samples 0..=SAMPLES, agent by agent.
    step_samples: Vec<f64>,
    /// |dev_i|_2 at the end of the previous step.
    prev: Vec<f64>,
}

fn norm_of(v: &[f64], p: Norm) -> f64 {
    match p {
        Norm::One => v.iter().map(|x| x.abs()).sum(),
        Norm::Two => v.iter().map(|x| x * x).sum::<f64>().sqrt(),
        Norm::Inf => v.iter().fold(0.0, |m, x| m.max(x.abs())),
    }
}

/// The state entries the deviation of agent i depends on: its position error (hand-position
/// model) or its position and heading (unicycle), at the start of its block.
fn deviation_support(model: &ClosedLoop, i: usize) -> std::ops::Range<usize> {
    let block = crate::sim::DdeSystem::dim(model) / model.agents();
    let len = if model.hand_offset().is_some() {
        3
    } else {
        model.dimension()
    };
    i * block..i * block + len
}

impl Recorder<'_> {
    /// The rounding of agent i's deviation as evaluated from `state` (its block, at least the
    /// deviation support) at t: none for the hand-position model, which integrates e_i; for
    /// the unicycle the hand p + l (cos, sin) and x_i*(t) are absolute positions, and each
    /// component of their difference is within 4 ulps of |p_c| + l + |x*_c| (a bound on the
    /// 1-norm, hence on every p-norm, of the error).
    fn rounding(&self, t: f64, i: usize, state: &[f64]) -> f64 {
        let Some(l) = self.model.hand_offset() else {
            return 0.0;
        };
        let mut star = [0.0; 2];
        self.model.desired(t, i, &mut star);
        let size = state[0].abs() + state[1].abs() + 2.0 * l + star[0].abs() + star[1].abs();
        4.0 * f64::EPSILON * size
    }

    /// The allowance at a time where the largest p-norm deviation is `dev` and the deviation
    /// rounds by `rounding`.
    fn allowance_at(&self, dev: f64, rounding: f64) -> f64 {
        self.allowance + rounding + 4.0 * f64::EPSILON * dev
    }

    /// delta_k of the step (module docs): the largest over agents of the local error
    /// estimate in the history norm |x|_p + sum_k |r_k|_p, each entry enlarged by one ulp of
    /// the stored value.
    fn step_error(&mut self, view: &StepView<'_>) -> f64 {
        let agents = self.model.agents();
        let n = self.model.dimension();
        let q = self.model.layers();
        let block = view.y().len() / agents;
        let y = view.y();
        let le = |c: usize| view.local_error(c).abs() + f64::EPSILON * y[c].abs();
        let mut worst = 0.0_f64;
        for i in 0..agents {
            let base = i * block;
            let (mut total, first) = match self.model.hand_offset() {
                None => {
                    for (c, d) in self.dev.iter_mut().enumerate() {
                        *d = le(base + c);
                    }
                    (norm_of(&self.dev, self.p), n)
                }
                Some(l) => {
                    // The hand moves by le_p + l (-sin, cos) le_theta to first order, and
                    // |(-sin, cos)|_p <= sqrt(2) in every p-norm.
                    let hand = norm_of(&[le(base), le(base + 1)], self.p);
                    (hand + std::f64::consts::SQRT_2 * l * le(base + 2), 3)
                }
            };
            for k in 0..q {
                for (c, d) in self.dev.iter_mut().enumerate() {
                    *d = le(base + first + k * n + c);
                }
                total += norm_of(&self.dev, self.p);
            }
            worst = max_keeping_nan(worst, total);
        }
        worst
    }

    /// Evaluate all agents at a state y(t): update maxima, the bound's judgement, the box
    /// check.
    fn sample(&mut self, t: f64, y: &[f64]) -> Vec<f64> {
        let agents = self.model.agents();
        let mut d2 = Vec::with_capacity(agents);
        let mut dp_max = 0.0_f64;
        let mut d2_max = 0.0_f64;
        let mut rounding = 0.0_f64;
        let n = self.dev.len();
        for i in 0..agents {
            self.model.deviation(t, y, i, &mut self.dev);
            let d = norm_of(&self.dev, Norm::Two);
            d2.push(d);
            d2_max = max_keeping_nan(d2_max, d);
            dp_max = max_keeping_nan(dp_max, norm_of(&self.dev, self.p));
            self.all_dev[i * n..(i + 1) * n].copy_from_slice(&self.dev);
            if self.contraction.is_some() {
                let r = deviation_support(self.model, i);
                rounding = rounding.max(self.rounding(t, i, &y[r]));
            }
        }
        let mut allowance = None;
        if self.contraction.is_some() {
            let a = self.allowance_at(dp_max, rounding);
            self.max_allowance = max_keeping_nan(self.max_allowance, a);
            self.final_allowance = a;
            if let Some(b) = self.bound {
                self.judge.judge(t, dp_max, b.at(t), a);
            }
            allowance = Some(a);
        }
        self.growth.observe(t, d2_max, dp_max, allowance);
        if let Some(limit) = self.box_limit.filter(|_| !self.left_box) {
            let g = self.net.graph();
            'agents: for i in 0..agents {
                for &j in g.neighbours(i) {
                    let j = j as usize;
                    for c in 0..n {
                        let arg = self.model.psi_argument(i, j, c, &self.all_dev);
                        if arg.abs() > limit {
                            self.left_box = true;
                            break 'agents;
                        }
                    }
                }
            }
        }
        if let Some(limit) = self.state_limit.filter(|_| !self.left_state_box) {
            self.left_state_box = self.all_dev.iter().any(|e| e.abs() > limit);
        }
        d2
    }

    /// |dev_i|_2 at time s from the step's continuous extension (leaves the deviation vector
    /// in `dev` and agent i's support of the state in `full`).
    fn dev_at(&mut self, view: &StepView<'_>, i: usize, s: f64) -> f64 {
        for c in deviation_support(self.model, i) {
            self.full[c] = view.dense_component(s, c);
        }
        self.model.deviation(s, &self.full, i, &mut self.dev);
        norm_of(&self.dev, Norm::Two)
    }

    /// Golden-section search for the maximum of |dev_i| on [a, b] (unimodal there): the
    /// value and where it is.
    fn refine(&mut self, view: &StepView<'_>, i: usize, a: f64, b: f64) -> (f64, f64) {
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut a, mut b) = (a, b);
        let mut c = b - g * (b - a);
        let mut d = a + g * (b - a);
        let (mut fc, mut fd) = (self.dev_at(view, i, c), self.dev_at(view, i, d));
        for _ in 0..60 {
            if (b - a) <= 1e-13 * (1.0 + b.abs()) {
                break;
            }
            if fc > fd {
                b = d;
                d = c;
                fd = fc;
                c = b - g * (b - a);
                fc = self.dev_at(view, i, c);
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + g * (b - a);
                fd = self.dev_at(view, i, d);
            }
        }
        if fc > fd {
            (fc, c)
        } else {
            (fd, d)
        }
    }
}

/// How far the vertex of the parabola through three equally spaced values rises above the
/// largest of them (0 when it opens upwards or its vertex is not above them).
fn parabola_gain(y0: f64, y1: f64, y2: f64) -> f64 {
    let curvature = y0 - 2.0 * y1 + y2;
    // Not opening downwards, or NaN.
    if curvature.is_nan() || curvature >= 0.0 {
        return 0.0;
    }
    let vertex = y1 - (y2 - y0) * (y2 - y0) / (8.0 * curvature);
    (vertex - y0.max(y1).max(y2)).max(0.0)
}

impl Recorder<'_> {
    /// Between samples: the agent largest in this step may peak between two samples; its
    /// peak is located on the continuous extension and judged at its own time, with its
    /// p-norm deviation there (a lower bound of the max over agents, so a violation found
    /// there is one).
    fn check_step(&mut self, view: &StepView<'_>, b: &Eq5Terms) {
        let (t0, t1) = (view.t_prev(), view.t());
        let h = t1 - t0;
        let Some((top, j)) = self
            .sample_max
            .iter()
            .enumerate()
            .max_by(|a, c| a.1 .0.total_cmp(&c.1 .0))
            .map(|(i, v)| (i, v.1))
        else {
            return;
        };
        if j < SAMPLES {
            let a = t0 + h * j.saturating_sub(1) as f64 / SAMPLES as f64;
            let c = (t0 + h * (j + 1) as f64 / SAMPLES as f64).min(t1);
            let (_, s) = self.refine(view, top, a, c);
            self.dev_at(view, top, s);
            let dp = norm_of(&self.dev, self.p);
            let r = deviation_support(self.model, top);
            let rounding = self.rounding(s, top, &self.full[r]);
            let a = self.allowance_at(dp, rounding);
            self.judge.judge(s, dp, b.at(s), a);
        }
    }
}

impl Observer for Recorder<'_> {
    fn start(&mut self, t0: f64, y0: &[f64]) {
        // The history is exact: no integration error yet.
        self.allowance = 0.0;
        let d = self.sample(t0, y0);
        for (m, v) in self.max_dev.iter_mut().zip(&d) {
            *m = max_keeping_nan(*m, *v);
        }
        self.prev.copy_from_slice(&d);
        if let Some((_, _, traj)) = &mut self.record {
            traj.times.push(t0);
            traj.deviations.extend_from_slice(&d);
            // `sample` left every agent's deviation vector in `all_dev`.
            let n = self.dev.len();
            let dp = self
                .all_dev
                .chunks_exact(n)
                .fold(0.0_f64, |m, v| m.max(norm_of(v, self.p)));
            traj.max_norm.push(dp);
            traj.allowance.push(0.0);
        }
    }

    fn step(&mut self, view: &StepView<'_>) -> ControlFlow<()> {
        let (t0, t1) = (view.t_prev(), view.t());
        let h = t1 - t0;
        let agents = self.model.agents();
        if let Some((kappa, lambda)) = self.contraction {
            let delta = self.step_error(view);
            self.allowance = ALLOWANCE_SAFETY * kappa * (self.global + delta);
            self.global = (-lambda * h).exp() * self.global + delta;
        }
        // Sample 0 is the step start, seen as the previous step's end.
        for (m, &v) in self.sample_max.iter_mut().zip(&self.prev) {
            *m = (v, 0);
        }
        for (i, &v) in self.prev.iter().enumerate() {
            self.step_samples[i * (SAMPLES + 1)] = v;
        }
        let mut full = std::mem::take(&mut self.full);
        for j in 1..=SAMPLES {
            let s = if j == SAMPLES {
                t1
            } else {
                t0 + h * j as f64 / SAMPLES as f64
            };
            if j == SAMPLES {
                full.copy_from_slice(view.y());
            } else {
                view.dense(s, &mut full);
            }
            let d = self.sample(s, &full);
            for (i, v) in d.iter().enumerate() {
                if *v > self.sample_max[i].0 {
                    self.sample_max[i] = (*v, j);
                }
                self.step_samples[i * (SAMPLES + 1) + j] = *v;
            }
            if j == SAMPLES {
                self.final_dev = d.iter().fold(0.0, |m: f64, v| m.max(*v));
                self.prev.copy_from_slice(&d);
            }
        }
        self.full = full;
        for i in 0..agents {
            let (v, j) = self.sample_max[i];
            let mut best = v;
            // The peak near the largest sample can exceed it by up to what a parabola through
            // it and its neighbours adds (samples h/4 apart, a peak up to h/8 from the
            // nearest); twice that, so that a peak rising above the running maximum between
            // samples that stay below it is still located.
            let row = &self.step_samples[i * (SAMPLES + 1)..(i + 1) * (SAMPLES + 1)];
            let centre = j.clamp(1, SAMPLES - 1);
            let gain = parabola_gain(row[centre - 1], row[centre], row[centre + 1]);
            if v + 2.0 * gain >= self.max_dev[i] * (1.0 - 1e-9) {
                if j < SAMPLES {
                    // A maximum inside the step: locate it on the continuous extension.
                    let a = t0 + h * j.saturating_sub(1) as f64 / SAMPLES as f64;
                    let b = t0 + h * (j + 1) as f64 / SAMPLES as f64;
                    best = best.max(self.refine(view, i, a, b.min(t1)).0);
                } else if self.dev_at(view, i, t1 - h / 64.0) > v {
                    // Largest at the end but falling there: the peak lies in the last
                    // sample interval (the next step cannot see it).
                    let a = t0 + h * (SAMPLES - 1) as f64 / SAMPLES as f64;
                    best = best.max(self.refine(view, i, a, t1).0);
                }
            }
            if best > self.max_dev[i] {
                self.max_dev[i] = best;
            }
            self.sample_max[i].0 = best;
        }
        if let Some(b) = self.bound {
            self.check_step(view, b);
        }
        let allowance = self.allowance;
        if let Some((every, next, traj)) = &mut self.record {
            while (*next as f64) * *every <= t1 + 1e-12 * t1.abs() {
                let s = (*next as f64) * *every;
                *next += 1;
                if s <= t0 {
                    continue;
                }
                let mut y = vec![0.0; view.y().len()];
                view.dense(s.min(t1), &mut y);
                traj.times.push(s);
                let mut dp = 0.0_f64;
                for i in 0..agents {
                    self.model.deviation(s, &y, i, &mut self.dev);
                    traj.deviations.push(norm_of(&self.dev, Norm::Two));
                    dp = dp.max(norm_of(&self.dev, self.p));
                }
                traj.max_norm.push(dp);
                traj.allowance.push(allowance);
            }
        }
        ControlFlow::Continue(())
    }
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
    cancel: Option<&AtomicBool>,
) -> Result<Simulation, RunError> {
    // The certificate's equilibrium, when it is this network's (same number of agents: a
    // family's instance of another size has its own).
    let known = cert
        .general
        .as_ref()
        .and_then(|g| g.equilibrium.as_ref())
        .filter(|_| cert.agents == net.agents());
    let model = ClosedLoop::around(spec, net, &opts.model, known)?;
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
    let mut rec = Recorder {
        model: &model,
        net,
        all_dev: vec![0.0; agents * n],
        p: cert.norm,
        max_dev: vec![0.0; agents],
        final_dev: 0.0,
        bound: bound_ref,
        judge: Judge::default(),
        growth: GrowthRecorder::new(opts.horizon, bound_ref.map(|b| b.at(0.0))),
        contraction: match (cert.certified(), cert.lambda_hat) {
            (true, Some(lambda)) => Some((cert.kappa, lambda)),
            _ => None,
        },
        global: 0.0,
        allowance: 0.0,
        max_allowance: 0.0,
        final_allowance: 0.0,
        box_limit: spec.certificate.coupling_box,
        left_box: false,
        state_limit: model.state_box(),
        left_state_box: false,
        record: opts.record_every.map(|dt| {
            (
                dt,
                0usize,
                Trajectory {
                    times: vec![],
                    deviations: vec![],
                    max_norm: vec![],
                    allowance: vec![],
                },
            )
        }),
        full: vec![0.0; crate::sim::DdeSystem::dim(&model)],
        dev: vec![0.0; n],
        sample_max: vec![(0.0, 0); agents],
        step_samples: vec![0.0; agents * (SAMPLES + 1)],
        prev: vec![0.0; agents],
    };
    let settings = DdeSettings {
        t0: 0.0,
        t_end: opts.horizon,
        rtol: opts.rtol,
        atol: opts.atol,
        h_max: opts.h_max,
        h_init: None,
        max_steps: 10_000_000,
    };
    let stats = integrate(&model, &settings, &mut rec, cancel)?;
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
    let per_circle = net.circle_indices().map(|circ| {
        let k = circ.iter().copied().max().unwrap_or(0) as usize;
        let mut m = vec![0.0_f64; k];
        for (i, &c) in circ.iter().enumerate() {
            let c = c as usize - 1;
            m[c] = max_keeping_nan(m[c], rec.max_dev[i]);
        }
        m
    });
    Ok(Simulation {
        agents,
        horizon: opts.horizon,
        max_deviation: rec.max_dev,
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
        trajectory: rec.record.map(|(_, _, t)| t),
    })
}
