//! One Dormand-Prince step with its retries: the [`Integrator`].

use super::breakpoints::{breakpoints, Resolution};
use super::controller::{error_norm, initial_step, Controller};
use super::history::History;
use super::settings::{longest_horizon, time_resolution, DELAY_SPAN};
use super::tableau::{dense_coefficients, A, C, E};
use super::DdeSystem;
use super::{DdeSettings, DelayedReads, SimError, Stats, StepView};
use crate::sim::par;
use std::borrow::Cow;

/// From which side a stage reads the delayed value when s = t - tau(t) falls on t0, where
/// phi may jump (phi(t0-) != phi(t0) = y(t0)).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Side {
    /// A stage at the end of a step: the limit from the left, phi(t0-).
    Left,
    /// The first stage of a step: the limit from the right, y(t0).
    Right,
    /// Any other stage: s as computed.
    Inside,
}

/// The right-hand side with its delayed arguments: f(t, y, y_D(t - tau_1(t)), ...,
/// y_D(t - tau_m(t))).
struct Rhs<'a, S: ?Sized> {
    sys: &'a S,
    delayed: &'a [usize],
    /// What is read at each delay: the system's lists, or all of y_D at every delay.
    reads: Cow<'a, DelayedReads>,
    history: History,
    t0: f64,
    tau_max: f64,
    /// Distance below which s counts as t0 (a few ulps of the time scale).
    snap: f64,
    /// tau_1(t), ..., tau_m(t) at the stage being evaluated, and where each delay reads.
    taus: Vec<f64>,
    sources: Vec<Source>,
    /// z: for each k, the components delay k reads at t - tau_k(t).
    z: Vec<f64>,
    evaluations: usize,
    /// Start of the step being attempted, and whether a delayed argument passed it.
    step_start: f64,
    overlap: bool,
}

/// Where a delay reads at one stage.
#[derive(Clone, Copy)]
enum Source {
    /// A vanishing delay: the stage's own state, exact, no extrapolation.
    Own,
    /// s = t - tau <= t0: phi(s).
    Phi(f64),
    /// s > t0: the history's dense output (or its extrapolation) at s.
    History(f64),
}

impl<S: DdeSystem + ?Sized> Rhs<'_, S> {
    fn eval(&mut self, t: f64, y: &[f64], side: Side, dy: &mut [f64]) -> Result<(), SimError> {
        self.sys.delays(t, &mut self.taus);
        for (k, &tau) in self.taus.iter().enumerate() {
            if !(tau >= 0.0 && tau <= self.tau_max + 1e-12 * self.tau_max.max(1.0)) {
                let name = if self.taus.len() == 1 {
                    "tau".to_string()
                } else {
                    format!("tau_{}", k + 1)
                };
                return Err(SimError::Settings(format!(
                    "the delay {name}(t) = {tau} at t = {t} is outside [0, tau_max = {}]",
                    self.tau_max
                )));
            }
            self.sources[k] = if tau <= 0.0 {
                Source::Own
            } else {
                let mut s = t - tau;
                if (s - self.t0).abs() <= self.snap {
                    match side {
                        Side::Left => s = self.t0 - self.snap,
                        Side::Right => s = self.t0,
                        Side::Inside => {}
                    }
                }
                if s <= self.t0 {
                    Source::Phi(s)
                } else {
                    self.overlap |= s > self.step_start;
                    Source::History(s)
                }
            };
        }
        // z in parts of fixed size, in parallel; each value is read as alone.
        let (sys, reads, sources) = (self.sys, &*self.reads, &self.sources[..]);
        let (history, delayed) = (&self.history, self.delayed);
        par::for_chunks(&mut self.z, par::COMPONENTS, |start, part| {
            for (k, range) in reads.delays_in(start..start + part.len()) {
                let positions = reads.positions(range.clone());
                let out = &mut part[range.start - start..range.end - start];
                match sources[k] {
                    Source::Own => {
                        for (z, &p) in out.iter_mut().zip(positions) {
                            *z = y[delayed[p as usize]];
                        }
                    }
                    Source::Phi(s) => sys.history_reads(s, positions, out),
                    Source::History(s) => history.eval_at(s, positions, out),
                }
            }
        });
        self.sys.rhs(t, y, &self.z, dy);
        self.evaluations += 1;
        Ok(())
    }
}

/// The step-level integrator: [`Integrator::step`] makes one accepted step (retrying
/// rejected attempts) and shows it; [`integrate`](super::integrate) drives it.
pub struct Integrator<'a, S: DdeSystem + ?Sized> {
    rhs: Rhs<'a, S>,
    settings: DdeSettings,
    t: f64,
    t_prev: f64,
    /// Next step size to try.
    h: f64,
    y: Vec<f64>,
    y_prev: Vec<f64>,
    y_new: Vec<f64>,
    stage: Vec<f64>,
    /// y_new of the previous overlap sweep.
    y_sweep: Vec<f64>,
    /// Stages k_1..k_7; after an accepted step k_7 = f(t, y) becomes the next k_1.
    k: [Vec<f64>; 7],
    controller: Controller,
    breakpoints: Vec<f64>,
    /// Many delays and [`DdeSystem::cross_breakpoints`]: a step lands only on the last
    /// breakpoint within its reach, crossing the ones before it.
    thin: bool,
    next_breakpoint: usize,
    /// Smallest step that still advances t: a few ulps of the time scale.
    min_step: f64,
    /// A step has been accepted and its k_7 not yet moved to k_1.
    stepped: bool,
    /// The last step landed on a breakpoint: the next k_1 is evaluated afresh from the right.
    landed: bool,
    steps: usize,
    rejected_steps: usize,
    /// The origin of the system's error coordinates at t and at the end of the step being
    /// attempted ([`DdeSystem::tolerance_origin`]); `None` when the system has none.
    origin: Option<[Vec<f64>; 2]>,
}

impl<'a, S: DdeSystem + ?Sized> Integrator<'a, S> {
    /// Checks the settings and the system, evaluates y(t0) = phi(t0) and f there, and picks
    /// the first step.
    pub fn new(sys: &'a S, settings: &DdeSettings) -> Result<Self, SimError> {
        settings.validate()?;
        let dim = sys.dim();
        let delayed = sys.delayed_components();
        let m = sys.delay_count();
        check_system(dim, delayed, m, sys.max_delay(), sys.delayed_reads())?;
        let reads = match sys.delayed_reads() {
            Some(reads) => Cow::Borrowed(reads),
            None => Cow::Owned(DelayedReads::all(delayed.len(), m)),
        };
        let t0 = settings.t0;
        let snap = time_resolution(settings.t0, settings.t_end);
        let tau_max = sys.max_delay();
        let scale = if tau_max > 0.0 { tau_max } else { 1.0 };
        if DELAY_SPAN * snap > scale {
            return Err(SimError::Settings(format!(
                "t_end = {} is beyond the horizon the integrator resolves: time is resolved \
                 to {snap:e} s there, and the delay scale {scale} s must span {DELAY_SPAN} \
                 such units{}",
                settings.t_end,
                match longest_horizon(tau_max) {
                    Some(t) => format!(" (a horizon of at most {t:e} s)"),
                    None => " (no horizon does: the delay is too short)".to_string(),
                }
            )));
        }
        let mut rhs = Rhs {
            sys,
            delayed,
            history: History::new(delayed.len(), t0),
            t0,
            tau_max: sys.max_delay(),
            snap,
            taus: vec![0.0; m],
            sources: vec![Source::Own; m],
            z: vec![0.0; reads.len()],
            reads,
            evaluations: 0,
            step_start: t0,
            overlap: false,
        };
        let mut y = vec![0.0; dim];
        sys.history(t0, &mut y);
        let mut k: [Vec<f64>; 7] = std::array::from_fn(|_| vec![0.0; dim]);
        rhs.eval(t0, &y, Side::Right, &mut k[0])?;
        if !y.iter().chain(&k[0]).all(|v| v.is_finite()) {
            return Err(SimError::NonFinite { t: t0 });
        }
        rhs.history.set_start(
            delayed.iter().map(|&i| y[i]),
            delayed.iter().map(|&i| k[0][i]),
        );
        let mut stage = vec![0.0; dim];
        let h = match settings.h_init {
            Some(h) => h.min(settings.h_max),
            None => {
                let (f0, rest) = k.split_at_mut(1);
                initial_step(
                    &y,
                    &f0[0],
                    settings,
                    &mut stage,
                    &mut rest[0],
                    |h0, y1, f1| rhs.eval(t0 + h0, y1, Side::Inside, f1),
                )?
            }
        };
        // Whether y_D jumps at t0 (phi(t0-) against phi(t0), in the error weights): the
        // order of the jumps the breakpoints carry.
        let mut left = vec![0.0; dim];
        rhs.sys.history(t0 - snap, &mut left);
        let jump_at_t0 = delayed
            .iter()
            .any(|&i| (left[i] - y[i]).abs() > settings.atol + settings.rtol * y[i].abs());
        let resolution = Resolution::new(tau_max, settings.rtol, snap, jump_at_t0);
        let breakpoints = breakpoints(sys, t0, settings.t_end - snap, &resolution);
        let thin = breakpoints.many && sys.cross_breakpoints();
        let breakpoints = breakpoints.points;
        let mut c0 = vec![0.0; dim];
        let origin = sys.tolerance_origin(t0, &mut c0).then(|| [c0.clone(), c0]);
        Ok(Integrator {
            rhs,
            settings: *settings,
            t: t0,
            t_prev: t0,
            h,
            y_prev: y.clone(),
            y_new: vec![0.0; dim],
            y_sweep: vec![0.0; dim],
            y,
            stage,
            k,
            controller: Controller::new(),
            breakpoints,
            thin,
            next_breakpoint: 0,
            min_step: snap,
            stepped: false,
            landed: false,
            steps: 0,
            rejected_steps: 0,
            origin,
        })
    }

    /// Current time (the end of the last accepted step).
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state y(t).
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Whether t_end has been reached.
    pub fn finished(&self) -> bool {
        self.t >= self.settings.t_end
    }

    /// The derivative discontinuities the steps land on, ascending, in (t0, t_end).
    pub fn breakpoints(&self) -> &[f64] {
        &self.breakpoints
    }

    /// Work done so far.
    pub fn stats(&self) -> Stats {
        Stats {
            steps: self.steps,
            rejected_steps: self.rejected_steps,
            rhs_evaluations: self.rhs.evaluations,
            history_peak_steps: self.rhs.history.peak_steps(),
            history_peak_bytes: self.rhs.history.peak_bytes(),
        }
    }

    /// Makes one accepted step, retrying with smaller steps while the error estimate exceeds
    /// the tolerance; `Ok(None)` once t_end is reached.
    pub fn step(&mut self) -> Result<Option<StepView<'_>>, SimError> {
        if self.finished() {
            return Ok(None);
        }
        if self.stepped {
            self.k.swap(0, 6);
            self.stepped = false;
            if self.landed {
                let (k1, _) = self.k.split_at_mut(1);
                self.rhs.eval(self.t, &self.y, Side::Right, &mut k1[0])?;
                if !k1[0].iter().all(|v| v.is_finite()) {
                    return Err(SimError::NonFinite { t: self.t });
                }
            }
        }
        let mut non_finite = false;
        loop {
            let (h, t_new, landing) = self.limit_step(self.h);
            if h < self.min_step {
                return Err(if non_finite {
                    SimError::NonFinite { t: self.t }
                } else {
                    SimError::StepTooSmall { t: self.t, h }
                });
            }
            if let Some([_, c_new]) = &mut self.origin {
                self.rhs.sys.tolerance_origin(t_new, c_new);
            }
            self.attempt_with_overlap(h, t_new)?;
            let err = self.error(h);
            if !err.is_finite() {
                non_finite = true;
                self.rejected_steps += 1;
                self.controller.reject_non_finite();
                self.h = 0.1 * h;
                continue;
            }
            non_finite = false;
            let decision = self.controller.decide(h, err);
            self.h = decision.h_next;
            if !decision.accept {
                self.rejected_steps += 1;
                continue;
            }
            self.accept(h, t_new, landing);
            return Ok(Some(StepView {
                t_prev: self.t_prev,
                t: self.t,
                y_prev: &self.y_prev,
                y: &self.y,
                k: &self.k,
            }));
        }
    }

    /// The step to attempt from t: at most h_max, landing exactly on the next breakpoint or
    /// t_end when it would pass it (or stop short of it by less than 1% of the step).
    /// Returns (h, t + h, whether t + h is a breakpoint).
    fn limit_step(&self, h: f64) -> (f64, f64, bool) {
        let h = h.min(self.settings.h_max);
        let mut next = self.next_breakpoint;
        if self.thin {
            let ahead = &self.breakpoints[next.min(self.breakpoints.len())..];
            let within = ahead.partition_point(|&bp| bp <= self.t + h);
            next += within.saturating_sub(1);
        }
        let (target, is_breakpoint) = match self.breakpoints.get(next) {
            Some(&bp) => (bp, true),
            None => (self.settings.t_end, false),
        };
        let gap = target - self.t;
        if h >= gap || (1.01 * h >= gap && gap <= self.settings.h_max) {
            (gap, target, is_breakpoint)
        } else {
            (h, self.t + h, false)
        }
    }

    /// An attempt; when a delayed argument fell inside the step (it was extrapolated from the
    /// last step), the attempt is repeated with the step's own continuous extension as the
    /// history inside it, a fixed-point iteration that gains one order per sweep, until y_new
    /// changes by less than 10% of the tolerance (at most `OVERLAP_SWEEPS` more sweeps).
    fn attempt_with_overlap(&mut self, h: f64, t_new: f64) -> Result<(), SimError> {
        const OVERLAP_SWEEPS: usize = 4;
        self.rhs.step_start = self.t;
        self.rhs.overlap = false;
        self.attempt(h, t_new)?;
        if !self.rhs.overlap {
            return Ok(());
        }
        for _ in 0..OVERLAP_SWEEPS {
            let coeffs = self.rhs.history.push(self.t, t_new);
            fill_segment(coeffs, self.rhs.delayed, h, &self.y, &self.y_new, &self.k);
            self.y_sweep.copy_from_slice(&self.y_new);
            let attempt = self.attempt(h, t_new);
            self.rhs.history.pop_back();
            attempt?;
            let (before, after) = (&self.y_sweep, &self.y_new);
            let change = error_norm(
                |i| before[i] - after[i],
                &self.y,
                &self.y_new,
                self.origin.as_ref().map(|[c, c_new]| (&c[..], &c_new[..])),
                self.settings.rtol,
                self.settings.atol,
                &mut self.stage,
            );
            if change.is_nan() || change <= 0.1 {
                break;
            }
        }
        Ok(())
    }

    /// Stages k_2..k_7 and the 5th-order solution y_new of a step of size h to t_new.
    fn attempt(&mut self, h: f64, t_new: f64) -> Result<(), SimError> {
        for i in 1..7 {
            let (done, rest) = self.k.split_at_mut(i);
            let out = if i == 6 {
                &mut self.y_new
            } else {
                &mut self.stage
            };
            // y + h sum_j a_ij k_j, component by component in parts of fixed size (in
            // parallel), the terms added in the order of j.
            let (done, y) = (&*done, &self.y);
            par::for_chunks(out, par::COMPONENTS, |start, part| {
                let range = start..start + part.len();
                part.copy_from_slice(&y[range.clone()]);
                for (j, kj) in done.iter().enumerate() {
                    let a = h * A[i][j];
                    if a.abs() > 0.0 {
                        for (o, kv) in part.iter_mut().zip(&kj[range.clone()]) {
                            *o += a * kv;
                        }
                    }
                }
            });
            // c_6 = c_7 = 1: both last stages sit at the step's end.
            let (t_stage, side) = if i >= 5 {
                (t_new, Side::Left)
            } else {
                (self.t + C[i] * h, Side::Inside)
            };
            self.rhs.eval(t_stage, out, side, &mut rest[0])?;
        }
        Ok(())
    }

    /// The error norm of the step just attempted.
    fn error(&mut self, h: f64) -> f64 {
        let k = &self.k;
        let e = |i: usize| {
            h * (E[0] * k[0][i]
                + E[2] * k[2][i]
                + E[3] * k[3][i]
                + E[4] * k[4][i]
                + E[5] * k[5][i]
                + E[6] * k[6][i])
        };
        error_norm(
            e,
            &self.y,
            &self.y_new,
            self.origin.as_ref().map(|[c, c_new]| (&c[..], &c_new[..])),
            self.settings.rtol,
            self.settings.atol,
            &mut self.stage,
        )
    }

    /// Moves to t_new: state, the history of y_D, the next breakpoint.
    fn accept(&mut self, h: f64, t_new: f64, landing: bool) {
        std::mem::swap(&mut self.y_prev, &mut self.y);
        std::mem::swap(&mut self.y, &mut self.y_new);
        self.t_prev = self.t;
        self.t = t_new;
        self.steps += 1;
        self.stepped = true;
        if let Some([c, c_new]) = &mut self.origin {
            std::mem::swap(c, c_new);
        }
        self.landed = landing;
        let coeffs = self.rhs.history.push(self.t_prev, t_new);
        fill_segment(coeffs, self.rhs.delayed, h, &self.y_prev, &self.y, &self.k);
        self.rhs.history.drop_before(t_new - self.rhs.tau_max);
        while self
            .breakpoints
            .get(self.next_breakpoint)
            .is_some_and(|&bp| bp <= t_new + self.min_step)
        {
            self.next_breakpoint += 1;
        }
    }
}

/// The dense-output coefficients of the delayed components of a step of size h from y_start
/// to y_end with stages k, into a history buffer (r_1..r_5 of delayed component j at
/// [5 j, 5 j + 5)); in parallel over parts of fixed size.
fn fill_segment(
    coeffs: &mut [f64],
    delayed: &[usize],
    h: f64,
    y_start: &[f64],
    y_end: &[f64],
    k: &[Vec<f64>; 7],
) {
    par::for_chunks(coeffs, 5 * par::COMPONENTS, |start, part| {
        for (r, &i) in part.chunks_exact_mut(5).zip(&delayed[start / 5..]) {
            let ki = [
                k[0][i], k[1][i], k[2][i], k[3][i], k[4][i], k[5][i], k[6][i],
            ];
            r.copy_from_slice(&dense_coefficients(h, y_start[i], y_end[i], ki));
        }
    });
}

/// The system's shape: dim > 0, delayed components ascending, distinct and < dim, at least
/// one delay, tau_max finite and >= 0, read lists (when given) for `delay_count` delays over
/// the delayed components.
fn check_system(
    dim: usize,
    delayed: &[usize],
    delay_count: usize,
    tau_max: f64,
    reads: Option<&DelayedReads>,
) -> Result<(), SimError> {
    if dim == 0 {
        return Err(SimError::Settings("the system has dimension 0".to_string()));
    }
    if delay_count == 0 {
        return Err(SimError::Settings(
            "delay_count must be at least 1".to_string(),
        ));
    }
    if delayed.windows(2).any(|w| w[0] >= w[1]) {
        return Err(SimError::Settings(
            "delayed_components must be ascending and distinct".to_string(),
        ));
    }
    if let Some(&last) = delayed.last() {
        if last >= dim {
            return Err(SimError::Settings(format!(
                "delayed component {last} is not below the dimension {dim}"
            )));
        }
    }
    if !(tau_max >= 0.0 && tau_max.is_finite()) {
        return Err(SimError::Settings(format!(
            "max_delay = {tau_max} must be finite and non-negative"
        )));
    }
    if let Some(reads) = reads {
        if reads.delay_count() != delay_count {
            return Err(SimError::Settings(format!(
                "delayed_reads has lists for {} delays, but delay_count is {delay_count}",
                reads.delay_count()
            )));
        }
        if reads.components() != delayed.len() {
            return Err(SimError::Settings(format!(
                "delayed_reads indexes {} delayed components, but delayed_components lists {}",
                reads.components(),
                delayed.len()
            )));
        }
    }
    Ok(())
}
