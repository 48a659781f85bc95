//! What a simulation observes of each accepted step: every agent's deviation at the step's
//! samples, its running maximum over the continuous solution, the integration allowance, the
//! judgement of the bound (5), the coupling and state boxes and the recorded trajectory
//! ([`super::run`]'s module docs give the allowance and its argument).
//!
//! The work per step is over agents, in chunks of [`par::AGENTS`] run in parallel
//! ([`super::par`]): each chunk computes, for its agents, what the agent-by-agent loop does,
//! and the chunks' maxima are combined in order, so the results are the same bits for any
//! number of threads. Each agent's support (the state entries its deviation depends on) is
//! interpolated from coefficients computed once per step ([`StepView::interpolant`]).
//!
//! Agents are numbered as the closed loop numbers them ([`ClosedLoop::order`]); the caller
//! maps the per-agent results back to the network's numbering.

use super::dde::{Interpolant, Observer, StepView};
use super::eq5::Eq5Terms;
use super::growth::GrowthRecorder;
use super::model::ClosedLoop;
use super::par;
use super::run::{Eq5Check, Eq5Verdict, Trajectory};
use crate::interval::{add_up, sub_down};
use crate::optimise::maximise_on;
use crate::spec::Norm;
use std::ops::ControlFlow;

/// Samples per step at which deviations and the bound are evaluated (besides the step start,
/// the previous step's end); a local maximum between samples is then located by
/// Brent's method on the continuous extension, so `max_deviation` is the sup over the
/// continuous solution to the accuracy of the interpolant.
pub(super) const SAMPLES: usize = 4;

/// How closely a peak between samples is located, relative to the interval searched: the
/// value found is then the peak's to within (1/2) |f''| (1e-9 h)^2, about 1e-18 relative for
/// a deviation that varies on the scale of the step.
const PEAK_TOLERANCE: f64 = 1e-9;

/// The factor on kappa G in the allowance: the continuous extension and the interpolated
/// delayed values ([`super::run`]'s module docs).
const ALLOWANCE_SAFETY: f64 = 2.0;

/// The larger of `a` and `b`, NaN when either is: `f64::max` ignores NaN, which would hide
/// a diverged simulation's deviations.
pub(super) fn max_keeping_nan(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

pub(super) fn norm_of(v: &[f64], p: Norm) -> f64 {
    match p {
        Norm::One => v.iter().map(|x| x.abs()).sum(),
        Norm::Two => v.iter().map(|x| x * x).sum::<f64>().sqrt(),
        Norm::Inf => v.iter().fold(0.0, |m, x| m.max(x.abs())),
    }
}

/// The three-way judgement of every time at which the bound (5) is compared.
#[derive(Default)]
pub(super) struct Judge {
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

    pub(super) fn conclude(&self, terms: Eq5Terms) -> Eq5Check {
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

/// What the recorder keeps of one agent across steps.
#[derive(Clone, Copy, Default)]
pub(super) struct Track {
    /// sup_t |x_i - x_i*|_2 so far.
    pub max: f64,
    /// |x_i - x_i*|_2 at the end of the last step.
    prev: f64,
}

/// The largest deviations over a set of agents at one sample time.
#[derive(Clone, Copy, Default)]
struct SampleMax {
    /// max_i |dev_i|_2, NaN when one is.
    two: f64,
    /// max_i |dev_i|_2 ignoring NaN (the deviation printed at the horizon).
    two_finite: f64,
    /// max_i |dev_i|_p in the certificate's norm, NaN when one is.
    p: f64,
    /// The largest rounding of a deviation's evaluation (with an allowance only).
    rounding: f64,
}

impl SampleMax {
    fn add(&mut self, two: f64, p: f64, rounding: f64) {
        self.two = max_keeping_nan(self.two, two);
        self.two_finite = self.two_finite.max(two);
        self.p = max_keeping_nan(self.p, p);
        self.rounding = self.rounding.max(rounding);
    }

    fn merge(&mut self, other: &SampleMax) {
        self.add(other.two, other.p, other.rounding);
        self.two_finite = self.two_finite.max(other.two_finite);
    }
}

/// What a chunk of agents saw in one step (or at the start, sample 0 only).
#[derive(Clone, Copy, Default)]
struct Seen {
    samples: [SampleMax; SAMPLES],
    /// (step maximum after refinement, agent, sample of the step maximum) of the agent
    /// largest in the step; the last such agent on ties.
    top: Option<(f64, usize, usize)>,
    /// delta_k over the chunk: the largest local error in the history norm.
    error: f64,
    /// Some agent left the state box at some sample.
    outside_state_box: bool,
}

impl Seen {
    fn offer_top(&mut self, value: f64, agent: usize, sample: usize) {
        if self.top.is_none_or(|(v, _, _)| value.total_cmp(&v).is_ge()) {
            self.top = Some((value, agent, sample));
        }
    }

    fn merge(&mut self, other: &Seen) {
        for (a, b) in self.samples.iter_mut().zip(&other.samples) {
            a.merge(b);
        }
        if let Some((v, i, j)) = other.top {
            self.offer_top(v, i, j);
        }
        self.error = max_keeping_nan(self.error, other.error);
        self.outside_state_box |= other.outside_state_box;
    }
}

/// A chunk's scratch: one agent's support interpolants, support values and deviation.
struct Scratch {
    interpolants: Vec<Interpolant>,
    support: Vec<f64>,
    dev: Vec<f64>,
}

pub(super) struct Recorder<'a> {
    pub model: &'a ClosedLoop,
    pub p: Norm,
    pub track: Vec<Track>,
    /// max_i |x_i - x_i*|_2 at the end of the last step.
    pub final_dev: f64,
    pub bound: Option<&'a Eq5Terms>,
    pub judge: Judge,
    pub growth: GrowthRecorder,
    /// (kappa, lambda_hat) of a certificate whose C1-C3 hold: the allowance's contraction.
    pub contraction: Option<(f64, f64)>,
    /// G: the local error estimates so far, each damped by e^{-lambda_hat (t - t_k)}.
    global: f64,
    /// The integration part 2 kappa (G_{k-1} + delta_k) of the allowance in the current step.
    allowance: f64,
    /// The largest allowance (p-norm) used at any sample, and the one at the last sample.
    pub max_allowance: f64,
    pub final_allowance: f64,
    pub box_limit: Option<f64>,
    pub left_box: bool,
    pub state_limit: Option<f64>,
    pub left_state_box: bool,
    pub record: Option<(f64, usize, Trajectory)>,
    /// With a coupling box still to check: every agent's deviation (n each) at each sample
    /// of the step, agent by agent.
    box_dev: Vec<f64>,
    /// Told the time reached after each step.
    pub progress: Option<&'a (dyn Fn(f64) + Sync)>,
}

impl<'a> Recorder<'a> {
    /// A recorder of `model` in the norm p, with
    /// the bound's terms when (5) applies, the contraction (kappa, lambda_hat) when C1-C3
    /// hold, the boxes to check and, with `record_every`, a trajectory on that grid.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        model: &'a ClosedLoop,
        p: Norm,
        bound: Option<&'a Eq5Terms>,
        growth: GrowthRecorder,
        contraction: Option<(f64, f64)>,
        box_limit: Option<f64>,
        record_every: Option<f64>,
    ) -> Recorder<'a> {
        let agents = model.agents();
        Recorder {
            model,
            p,
            track: vec![Track::default(); agents],
            final_dev: 0.0,
            bound,
            judge: Judge::default(),
            growth,
            contraction,
            global: 0.0,
            allowance: 0.0,
            max_allowance: 0.0,
            final_allowance: 0.0,
            box_limit,
            left_box: false,
            state_limit: model.state_box(),
            left_state_box: false,
            record: record_every.map(|dt| {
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
            box_dev: Vec::new(),
            progress: None,
        }
    }

    fn scratch(&self) -> Scratch {
        Scratch {
            interpolants: Vec::with_capacity(self.model.support_width()),
            support: vec![0.0; self.model.support_width()],
            dev: vec![0.0; self.model.dimension()],
        }
    }

    /// The rounding of agent i's deviation as evaluated from its support at t: none for the
    /// hand-position model, which integrates e_i; for the unicycle the hand p + l (cos, sin)
    /// and x_i*(t) are absolute positions, and each component of their difference is within
    /// 4 ulps of |p_c| + l + |x*_c| (a bound on the 1-norm, hence on every p-norm, of the
    /// error).
    fn rounding(&self, t: f64, i: usize, support: &[f64]) -> f64 {
        let Some(l) = self.model.hand_offset() else {
            return 0.0;
        };
        let mut star = [0.0; 2];
        self.model.desired(t, i, &mut star);
        let size = support[0].abs() + support[1].abs() + 2.0 * l + star[0].abs() + star[1].abs();
        4.0 * f64::EPSILON * size
    }

    /// The allowance at a time where the largest p-norm deviation is `dev` and the deviation
    /// rounds by `rounding`.
    fn allowance_at(&self, dev: f64, rounding: f64) -> f64 {
        self.allowance + rounding + 4.0 * f64::EPSILON * dev
    }

    /// Agent i's share of delta_k (module docs of [`super::run`]): its local error estimate in
    /// the history norm |x|_p + sum_k |r_k|_p, each entry enlarged by one ulp of the stored
    /// value.
    fn local_error(&self, view: &StepView<'_>, i: usize, dev: &mut [f64]) -> f64 {
        let n = self.model.dimension();
        let y = view.y();
        let le = |c: usize| view.local_error(c).abs() + f64::EPSILON * y[c].abs();
        let base = self.model.support(i).start;
        let (mut total, first) = match self.model.hand_offset() {
            None => {
                for (c, d) in dev.iter_mut().enumerate() {
                    *d = le(base + c);
                }
                (norm_of(dev, self.p), n)
            }
            Some(l) => {
                // The hand moves by le_p + l (-sin, cos) le_theta to first order, and
                // |(-sin, cos)|_p <= sqrt(2) in every p-norm.
                let hand = norm_of(&[le(base), le(base + 1)], self.p);
                (hand + std::f64::consts::SQRT_2 * l * le(base + 2), 3)
            }
        };
        for k in 0..self.model.layers() {
            for (c, d) in dev.iter_mut().enumerate() {
                *d = le(base + first + k * n + c);
            }
            total += norm_of(dev, self.p);
        }
        total
    }

    /// Agent i's deviation at t from its support values (left in `w.dev`): adds it to the
    /// sample's maxima, checks the state box and keeps it for the coupling box. Returns the
    /// 2-norm.
    fn observe(&self, t: f64, i: usize, w: &mut Scratch, seen: &mut Seen, k: usize) -> f64 {
        self.model.deviation_from(t, i, &w.support, &mut w.dev);
        let two = norm_of(&w.dev, Norm::Two);
        let rounding = if self.contraction.is_some() {
            self.rounding(t, i, &w.support)
        } else {
            0.0
        };
        seen.samples[k].add(two, norm_of(&w.dev, self.p), rounding);
        if let Some(limit) = self.state_limit.filter(|_| !self.left_state_box) {
            seen.outside_state_box |= w.dev.iter().any(|e| e.abs() > limit);
        }
        two
    }

    /// |dev_i|_2 at time s from agent i's interpolants (leaves the deviation in `w.dev` and
    /// the support in `w.support`).
    fn dev_at(&self, i: usize, s: f64, w: &mut Scratch) -> f64 {
        for (v, f) in w.support.iter_mut().zip(&w.interpolants) {
            *v = f.at(s);
        }
        self.model.deviation_from(s, i, &w.support, &mut w.dev);
        norm_of(&w.dev, Norm::Two)
    }

    /// The maximum of |dev_i| on [a, b] (unimodal there), located to 1e-9 of the interval
    /// by Brent's method ([`maximise_on`]): the value and where it is.
    fn refine(&self, i: usize, a: f64, b: f64, w: &mut Scratch) -> (f64, f64) {
        maximise_on(|s| self.dev_at(i, s, w), a, b, PEAK_TOLERANCE * (b - a))
    }

    /// Agent i's part of a step: its local error, its deviation at the samples (the
    /// chunk's maxima, the boxes), and its running maximum, with the peak located on the
    /// continuous extension when the step may raise it.
    fn agent_step(
        &self,
        view: &StepView<'_>,
        i: usize,
        track: &mut Track,
        w: &mut Scratch,
        seen: &mut Seen,
        box_dev: &mut [f64],
    ) {
        let (t0, t1) = (view.t_prev(), view.t());
        let h = t1 - t0;
        if self.contraction.is_some() {
            let e = self.local_error(view, i, &mut w.dev);
            seen.error = max_keeping_nan(seen.error, e);
        }
        let support = self.model.support(i);
        w.interpolants.clear();
        w.interpolants
            .extend(support.clone().map(|c| view.interpolant(c)));
        // Sample 0 is the step start, seen as the previous step's end.
        let mut row = [0.0; SAMPLES + 1];
        row[0] = track.prev;
        let (mut v, mut j) = (track.prev, 0);
        for (k, r) in row.iter_mut().enumerate().skip(1) {
            let s = if k == SAMPLES {
                w.support.copy_from_slice(&view.y()[support.clone()]);
                t1
            } else {
                let s = t0 + h * k as f64 / SAMPLES as f64;
                for (x, f) in w.support.iter_mut().zip(&w.interpolants) {
                    *x = f.at(s);
                }
                s
            };
            let d = self.observe(s, i, w, seen, k - 1);
            if !box_dev.is_empty() {
                let n = w.dev.len();
                box_dev[(k - 1) * n..k * n].copy_from_slice(&w.dev);
            }
            if d > v {
                (v, j) = (d, k);
            }
            *r = d;
        }
        track.prev = row[SAMPLES];
        let mut best = v;
        // The peak near the largest sample can exceed it by up to what a parabola through
        // it and its neighbours adds (samples h/4 apart, a peak up to h/8 from the
        // nearest); twice that, so that a peak rising above the running maximum between
        // samples that stay below it is still located.
        let centre = j.clamp(1, SAMPLES - 1);
        let gain = parabola_gain(row[centre - 1], row[centre], row[centre + 1]);
        // A support constant over the step is a deviation constant over it (the unicycle's
        // moves with x_i*(t)): the samples hold its value.
        let constant = self.model.hand_offset().is_none()
            && w.interpolants.iter().all(Interpolant::is_constant);
        if !constant && v + 2.0 * gain >= track.max * (1.0 - 1e-9) {
            if j == 0 {
                // Largest at the start: unless it falls from there (the previous step's
                // peak, located then), the peak lies in the first sample interval.
                let b = t0 + h / SAMPLES as f64;
                if self.dev_at(i, t0 + PEAK_TOLERANCE * (b - t0), w) > v {
                    best = best.max(self.refine(i, t0, b, w).0);
                }
            } else if j < SAMPLES {
                // A maximum inside the step: locate it on the continuous extension.
                let a = t0 + h * (j - 1) as f64 / SAMPLES as f64;
                let b = t0 + h * (j + 1) as f64 / SAMPLES as f64;
                best = best.max(self.refine(i, a, b.min(t1), w).0);
            } else if self.dev_at(i, t1 - h / 64.0, w) > v {
                // Largest at the end but falling there: the peak lies in the last
                // sample interval (the next step cannot see it).
                let a = t0 + h * (SAMPLES - 1) as f64 / SAMPLES as f64;
                best = best.max(self.refine(i, a, t1, w).0);
            }
        }
        if best > track.max {
            track.max = best;
        }
        seen.offer_top(best, i, j);
    }

    /// Whether some argument of psi left the coupling box at one of the step's samples:
    /// `dev` holds every agent's deviation at `samples` samples, agent by agent.
    fn leaves_box(&self, limit: f64, dev: &[f64], samples: usize) -> bool {
        let n = self.model.dimension();
        let g = self.model.graph();
        let at = |i: usize, k: usize, c: usize| dev[(i * samples + k) * n + c];
        let parts = par::map_ranges(self.model.agents(), par::AGENTS, |agents| {
            agents.into_iter().any(|i| {
                g.neighbours(i).iter().any(|&j| {
                    let j = j as usize;
                    (0..samples).any(|k| {
                        (0..n).any(|c| {
                            let arg = self.model.psi_argument(i, j, c, at(i, k, c), at(j, k, c));
                            arg.abs() > limit
                        })
                    })
                })
            })
        });
        parts.into_iter().any(|left| left)
    }

    /// The judgement at the samples of a step (or the start): the allowance, the bound (5),
    /// the growth check, the boxes.
    fn conclude_samples(&mut self, times: &[f64], seen: &Seen) {
        for (&t, m) in times.iter().zip(&seen.samples) {
            let mut allowance = None;
            if self.contraction.is_some() {
                let a = self.allowance_at(m.p, m.rounding);
                self.max_allowance = max_keeping_nan(self.max_allowance, a);
                self.final_allowance = a;
                if let Some(b) = self.bound {
                    self.judge.judge(t, m.p, b.at(t), a);
                }
                allowance = Some(a);
            }
            self.growth.observe(t, m.two, m.p, allowance);
        }
        if let Some(limit) = self.box_limit.filter(|_| !self.left_box) {
            self.left_box = self.leaves_box(limit, &self.box_dev, times.len());
        }
        self.left_state_box |= seen.outside_state_box;
    }

    /// The chunk of agents starting at `first`, with their tracks and coupling-box rows, in
    /// one step.
    fn chunk_step(
        &self,
        view: &StepView<'_>,
        first: usize,
        tracks: &mut [Track],
        box_dev: &mut [f64],
    ) -> Seen {
        let mut w = self.scratch();
        let mut seen = Seen::default();
        let row = box_dev.len() / tracks.len().max(1);
        for (k, track) in tracks.iter_mut().enumerate() {
            let rows = &mut box_dev[k * row..(k + 1) * row];
            self.agent_step(view, first + k, track, &mut w, &mut seen, rows);
        }
        seen
    }

    /// Between samples: the agent largest in this step may peak between two samples; its
    /// peak is located on the continuous extension and judged at its own time, with its
    /// p-norm deviation there (a lower bound of the max over agents, so a violation found
    /// there is one).
    fn check_step(&mut self, view: &StepView<'_>, b: &Eq5Terms, top: usize, j: usize) {
        let (t0, t1) = (view.t_prev(), view.t());
        let h = t1 - t0;
        if j < SAMPLES {
            let mut w = self.scratch();
            w.interpolants
                .extend(self.model.support(top).map(|c| view.interpolant(c)));
            let a = t0 + h * j.saturating_sub(1) as f64 / SAMPLES as f64;
            let c = (t0 + h * (j + 1) as f64 / SAMPLES as f64).min(t1);
            let (_, s) = self.refine(top, a, c, &mut w);
            self.dev_at(top, s, &mut w);
            let dp = norm_of(&w.dev, self.p);
            let rounding = self.rounding(s, top, &w.support);
            let a = self.allowance_at(dp, rounding);
            self.judge.judge(s, dp, b.at(s), a);
        }
    }

    /// The trajectory's grid times in this step: every agent's |dev_i|_2 and the largest
    /// p-norm deviation.
    fn record_step(&mut self, view: &StepView<'_>) {
        let Some((every, mut next, mut traj)) = self.record.take() else {
            return;
        };
        let (t0, t1) = (view.t_prev(), view.t());
        let agents = self.model.agents();
        while (next as f64) * every <= t1 + 1e-12 * t1.abs() {
            let s = (next as f64) * every;
            next += 1;
            if s <= t0 {
                continue;
            }
            let start = traj.deviations.len();
            traj.deviations.resize(start + agents, 0.0);
            let parts =
                par::map_chunks(&mut traj.deviations[start..], par::AGENTS, |first, row| {
                    let mut w = self.scratch();
                    let mut dp = 0.0_f64;
                    for (k, d) in row.iter_mut().enumerate() {
                        let i = first + k;
                        for (v, c) in w.support.iter_mut().zip(self.model.support(i)) {
                            *v = view.dense_component(s.min(t1), c);
                        }
                        self.model.deviation_from(s, i, &w.support, &mut w.dev);
                        *d = norm_of(&w.dev, Norm::Two);
                        dp = dp.max(norm_of(&w.dev, self.p));
                    }
                    dp
                });
            traj.times.push(s);
            traj.max_norm
                .push(parts.into_iter().fold(0.0_f64, |m, dp| m.max(dp)));
            traj.allowance.push(self.allowance);
        }
        self.record = Some((every, next, traj));
    }

    /// Room for every agent's deviation at `samples` samples while the coupling box is
    /// still to be checked.
    fn prepare_box(&mut self, samples: usize) {
        if self.box_limit.is_some() && !self.left_box {
            self.box_dev
                .resize(self.model.agents() * samples * self.model.dimension(), 0.0);
        } else {
            self.box_dev = Vec::new();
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

impl Observer for Recorder<'_> {
    fn start(&mut self, t0: f64, y0: &[f64]) {
        // The history is exact: no integration error yet.
        self.allowance = 0.0;
        self.prepare_box(1);
        let mut w = self.scratch();
        let mut seen = Seen::default();
        let n = self.model.dimension();
        let mut box_dev = std::mem::take(&mut self.box_dev);
        let mut tracks = std::mem::take(&mut self.track);
        let mut row = Vec::with_capacity(tracks.len());
        let mut dp = 0.0_f64;
        for (i, track) in tracks.iter_mut().enumerate() {
            w.support.copy_from_slice(&y0[self.model.support(i)]);
            let d = self.observe(t0, i, &mut w, &mut seen, 0);
            if !box_dev.is_empty() {
                box_dev[i * n..(i + 1) * n].copy_from_slice(&w.dev);
            }
            dp = dp.max(norm_of(&w.dev, self.p));
            track.max = max_keeping_nan(track.max, d);
            track.prev = d;
            row.push(d);
        }
        self.track = tracks;
        self.box_dev = box_dev;
        self.conclude_samples(&[t0], &seen);
        if let Some((_, _, traj)) = &mut self.record {
            traj.times.push(t0);
            traj.deviations.extend_from_slice(&row);
            traj.max_norm.push(dp);
            traj.allowance.push(0.0);
        }
    }

    fn step(&mut self, view: &StepView<'_>) -> ControlFlow<()> {
        let (t0, t1) = (view.t_prev(), view.t());
        let h = t1 - t0;
        self.prepare_box(SAMPLES);
        let mut tracks = std::mem::take(&mut self.track);
        let mut box_dev = std::mem::take(&mut self.box_dev);
        let row = SAMPLES * self.model.dimension();
        let parts = if box_dev.is_empty() {
            par::map_chunks(&mut tracks, par::AGENTS, |first, part| {
                self.chunk_step(view, first, part, &mut [])
            })
        } else {
            // Agent chunks of tracks and of their coupling-box rows, side by side.
            let mut pairs: Vec<(&mut [Track], &mut [f64])> = tracks
                .chunks_mut(par::AGENTS)
                .zip(box_dev.chunks_mut(par::AGENTS * row))
                .collect();
            par::map_chunks(&mut pairs, 1, |c, pair| {
                let (part, rows) = &mut pair[0];
                self.chunk_step(view, c * par::AGENTS, part, rows)
            })
        };
        self.track = tracks;
        self.box_dev = box_dev;
        let mut seen = Seen::default();
        for part in &parts {
            seen.merge(part);
        }
        if let Some((kappa, lambda)) = self.contraction {
            let delta = seen.error;
            self.allowance = ALLOWANCE_SAFETY * kappa * (self.global + delta);
            self.global = (-lambda * h).exp() * self.global + delta;
        }
        let times: [f64; SAMPLES] = std::array::from_fn(|k| {
            if k + 1 == SAMPLES {
                t1
            } else {
                t0 + h * (k + 1) as f64 / SAMPLES as f64
            }
        });
        self.conclude_samples(&times, &seen);
        self.final_dev = seen.samples[SAMPLES - 1].two_finite;
        if let (Some(b), Some((_, top, j))) = (self.bound, seen.top) {
            self.check_step(view, b, top, j);
        }
        self.record_step(view);
        if let Some(progress) = self.progress {
            progress(t1);
        }
        ControlFlow::Continue(())
    }
}
