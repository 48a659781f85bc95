//! One simulation of the closed loop: integrate, observe the deviations over the continuous
//! solution, and check the bound (5) along the trajectory.

use super::bound5::{terms, BoundTerms, DisturbanceTerms, NotApplicable};
use super::dde::{integrate, DdeSettings, Observer, SimError, StepView};
use super::model::{ClosedLoop, ModelError, ModelOptions};
use crate::certify::Certificate;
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
    /// The spec's `[simulation]` settings; atol = rtol * 1e-3 (deviations are O(1e-2..1)).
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

/// Whether the simulated deviation stayed below the bound (5).
#[derive(Clone, Debug, PartialEq)]
pub struct BoundCheck {
    pub holds: bool,
    /// max over sampled t of deviation(t) / bound(t), deviation = max_i |x_i - x_i*|_p.
    pub tightness: f64,
    /// (t, deviation, bound) where the ratio was largest.
    pub worst: (f64, f64, f64),
    pub terms: BoundTerms,
}

/// Deviation norms on a uniform time grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    pub times: Vec<f64>,
    /// Row-major: one row per time, one column per agent: |x_i - x_i*|_2.
    pub deviations: Vec<f64>,
    /// Per time: max_i |x_i - x_i*|_p in the certificate's norm p, the left side of (5).
    pub max_norm: Vec<f64>,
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
    /// The check of (5), or why it does not apply.
    pub bound: Result<BoundCheck, NotApplicable>,
    /// For a local certificate: whether every argument of psi stayed in the coupling box.
    pub stayed_in_box: Option<bool>,
    pub steps: usize,
    pub rejected_steps: usize,
    pub rhs_evaluations: usize,
    pub history_peak_bytes: usize,
    pub trajectory: Option<Trajectory>,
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

struct Recorder<'a> {
    model: &'a ClosedLoop,
    net: &'a Network,
    /// Deviations of all agents at the current sample (n per agent).
    all_dev: Vec<f64>,
    p: Norm,
    max_dev: Vec<f64>,
    final_dev: f64,
    bound: Option<&'a BoundTerms>,
    /// (ratio, t, deviation, bound) at the sample with the largest deviation / bound.
    worst: (f64, f64, f64, f64),
    /// A sample where deviation / bound was NaN: counts as a violation.
    nan: bool,
    /// (t, deviation, bound) of a step whose peak exceeded the bound at the step's end.
    step_violation: Option<(f64, f64, f64)>,
    box_limit: Option<f64>,
    left_box: bool,
    record: Option<(f64, usize, Trajectory)>,
    full: Vec<f64>,
    dev: Vec<f64>,
    sample_max: Vec<(f64, usize)>,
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
    /// Evaluate all agents at a state y(t): update maxima, the bound ratio, the box check.
    fn sample(&mut self, t: f64, y: &[f64]) -> Vec<f64> {
        let agents = self.model.agents();
        let mut d2 = Vec::with_capacity(agents);
        let mut dp_max = 0.0_f64;
        let n = self.dev.len();
        for i in 0..agents {
            self.model.deviation(t, y, i, &mut self.dev);
            let d = norm_of(&self.dev, Norm::Two);
            d2.push(d);
            dp_max = dp_max.max(norm_of(&self.dev, self.p));
            self.all_dev[i * n..(i + 1) * n].copy_from_slice(&self.dev);
        }
        if let Some(b) = self.bound {
            let bt = b.at(t);
            let ratio = dp_max / bt;
            if ratio.is_nan() {
                self.nan = true;
            } else if ratio > self.worst.0 {
                self.worst = (ratio, t, dp_max, bt);
            }
        }
        if let Some(limit) = self.box_limit {
            // The argument of psi on link i <- j is x_j - x_i - delta_ji = e_j - e_i.
            let g = self.net.graph();
            'agents: for i in 0..agents {
                for &j in g.neighbours(i) {
                    let j = j as usize;
                    for c in 0..n {
                        if (self.all_dev[j * n + c] - self.all_dev[i * n + c]).abs() > limit {
                            self.left_box = true;
                            break 'agents;
                        }
                    }
                }
            }
        }
        d2
    }

    /// |dev_i|_2 at time s from the step's continuous extension.
    fn dev_at(&mut self, view: &StepView<'_>, i: usize, s: f64) -> f64 {
        for c in deviation_support(self.model, i) {
            self.full[c] = view.dense_component(s, c);
        }
        self.model.deviation(s, &self.full, i, &mut self.dev);
        norm_of(&self.dev, Norm::Two)
    }

    /// Golden-section search for the maximum of |dev_i| on [a, b] (unimodal there).
    fn refine(&mut self, view: &StepView<'_>, i: usize, a: f64, b: f64) -> f64 {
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
        fc.max(fd)
    }
}

impl Recorder<'_> {
    /// Between samples: the bound (5) decreases in t, so a step's peak deviation (the refined
    /// peak of the agent largest in this step, the sampled maxima of the others; in the
    /// p-norm through |v|_inf <= |v|_2 <= |v|_1 <= sqrt(n) |v|_2) must stay below the bound
    /// at the step's end.
    fn check_step(&mut self, view: &StepView<'_>, b: &BoundTerms) {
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
        let mut peak = self.sample_max.iter().fold(0.0_f64, |m, v| m.max(v.0));
        if j < SAMPLES {
            let a = t0 + h * j.saturating_sub(1) as f64 / SAMPLES as f64;
            let c = (t0 + h * (j + 1) as f64 / SAMPLES as f64).min(t1);
            peak = peak.max(self.refine(view, top, a, c));
        }
        let scale = match self.p {
            Norm::One => (self.dev.len() as f64).sqrt(),
            Norm::Two | Norm::Inf => 1.0,
        };
        let dev = peak * scale;
        let bound = b.at(t1);
        if dev.is_nan() || dev > bound {
            self.step_violation.get_or_insert((t1, dev, bound));
        }
    }
}

impl Observer for Recorder<'_> {
    fn start(&mut self, t0: f64, y0: &[f64]) {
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
        }
    }

    fn step(&mut self, view: &StepView<'_>) -> ControlFlow<()> {
        let (t0, t1) = (view.t_prev(), view.t());
        let h = t1 - t0;
        let agents = self.model.agents();
        // Sample 0 is the step start, seen as the previous step's end.
        for (m, &v) in self.sample_max.iter_mut().zip(&self.prev) {
            *m = (v, 0);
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
            if v >= self.max_dev[i] * (1.0 - 1e-9) {
                if j < SAMPLES {
                    // A maximum inside the step: locate it on the continuous extension.
                    let a = t0 + h * j.saturating_sub(1) as f64 / SAMPLES as f64;
                    let b = t0 + h * (j + 1) as f64 / SAMPLES as f64;
                    best = best.max(self.refine(view, i, a, b.min(t1)));
                } else if self.dev_at(view, i, t1 - h / 64.0) > v {
                    // Largest at the end but falling there: the peak lies in the last
                    // sample interval (the next step cannot see it).
                    let a = t0 + h * (SAMPLES - 1) as f64 / SAMPLES as f64;
                    best = best.max(self.refine(view, i, a, t1));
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
            }
        }
        ControlFlow::Continue(())
    }
}

/// Simulate the closed loop of `spec` on `net`; `cert` (same spec) supplies the constants of
/// the bound (5).
pub fn simulate(
    spec: &Spec,
    net: &Network,
    cert: &Certificate,
    opts: &SimOptions,
    cancel: Option<&AtomicBool>,
) -> Result<Simulation, RunError> {
    let model = ClosedLoop::new(spec, net, &opts.model)?;
    let n = spec.dimension;
    let offsets = spec
        .simulation
        .offsets
        .iter()
        .map(|(_, v)| {
            crate::measure::vec_norm_upper(
                &v.iter()
                    .map(|&x| crate::interval::Interval::point(x))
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
        spec.protocol.delay.max(),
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
        worst: (0.0, 0.0, 0.0, 0.0),
        nan: false,
        step_violation: None,
        box_limit: spec.certificate.coupling_box,
        left_box: false,
        record: opts.record_every.map(|dt| {
            (
                dt,
                0usize,
                Trajectory {
                    times: vec![],
                    deviations: vec![],
                    max_norm: vec![],
                },
            )
        }),
        full: vec![0.0; crate::sim::DdeSystem::dim(&model)],
        dev: vec![0.0; n],
        sample_max: vec![(0.0, 0); agents],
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
    let bound = bound_terms.map(|t| BoundCheck {
        holds: !rec.nan && rec.worst.0 <= 1.0 && rec.step_violation.is_none(),
        tightness: rec.worst.0,
        worst: rec
            .step_violation
            .unwrap_or((rec.worst.1, rec.worst.2, rec.worst.3)),
        terms: t,
    });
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
        bound,
        stayed_in_box: spec.certificate.coupling_box.map(|_| !rec.left_box),
        steps: stats.steps,
        rejected_steps: stats.rejected_steps,
        rhs_evaluations: stats.rhs_evaluations,
        history_peak_bytes: stats.history_peak_bytes,
        trajectory: rec.record.map(|(_, _, t)| t),
    })
}
