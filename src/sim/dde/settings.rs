//! What the integrator is asked to do, and what it reports having done.

use super::SimError;

/// The integrator's resolution of time over [t0, t_end]: 16 ulps of the time scale,
/// 16 eps max(|t0|, |t_end|, 1). Times closer than this are the same time (breakpoints are
/// merged, a delayed argument this close to t0 is at t0) and no step is shorter.
pub fn time_resolution(t0: f64, t_end: f64) -> f64 {
    16.0 * f64::EPSILON * t0.abs().max(t_end.abs()).max(1.0)
}

/// How many units of [`time_resolution`] the delay scale must span.
pub const DELAY_SPAN: f64 = 1024.0;

/// The longest t_end (from t0 = 0) the integrator resolves for a system whose largest delay
/// is `tau_max`: the delay scale s = tau_max (1 s without a delay, the unit the gains are
/// rates in) must span [`DELAY_SPAN`] units of the time resolution, s >= 1024 * 16 eps T.
/// Below that the breakpoints j tau (j <= 6) and the steps between them are not resolved:
/// the first breakpoint lies closer than a step may be, or the step the dynamics needs is
/// below the resolution of t. `None` when no horizon works (tau_max below 1024 * 16 eps s,
/// about 3.6e-12 s).
pub fn longest_horizon(tau_max: f64) -> Option<f64> {
    let scale = if tau_max > 0.0 { tau_max } else { 1.0 };
    let longest = scale / (DELAY_SPAN * 16.0 * f64::EPSILON);
    (longest >= 1.0).then_some(longest)
}

/// Settings of one integration over [t0, t_end].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DdeSettings {
    /// Initial time t0: the history phi is used for t <= t0.
    pub t0: f64,
    /// Final time, greater than t0.
    pub t_end: f64,
    /// Relative tolerance, > 0.
    pub rtol: f64,
    /// Absolute tolerance, >= 0.
    pub atol: f64,
    /// Largest step size, > 0 (may be infinite).
    pub h_max: f64,
    /// First step size; `None` for Hairer's heuristic.
    pub h_init: Option<f64>,
    /// Largest number of accepted steps, > 0.
    pub max_steps: usize,
}

impl DdeSettings {
    /// Settings over [t0, t_end] with rtol 1e-6, atol 1e-9, no step cap, the heuristic first
    /// step and at most 10^7 steps.
    pub fn new(t0: f64, t_end: f64) -> Self {
        DdeSettings {
            t0,
            t_end,
            rtol: 1e-6,
            atol: 1e-9,
            h_max: f64::INFINITY,
            h_init: None,
            max_steps: 10_000_000,
        }
    }

    /// The same settings with the tolerances rtol and atol.
    pub fn with_tolerances(self, rtol: f64, atol: f64) -> Self {
        DdeSettings { rtol, atol, ..self }
    }

    /// The same settings with the step cap h_max.
    pub fn with_h_max(self, h_max: f64) -> Self {
        DdeSettings { h_max, ..self }
    }

    /// Checks every field; the message names the first bad one.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |msg: String| Err(SimError::Settings(msg));
        if !self.t0.is_finite() || !self.t_end.is_finite() {
            return bad(format!(
                "t0 = {} and t_end = {} must be finite",
                self.t0, self.t_end
            ));
        }
        if self.t_end <= self.t0 {
            return bad(format!(
                "t_end = {} must be greater than t0 = {}",
                self.t_end, self.t0
            ));
        }
        if !(self.rtol > 0.0 && self.rtol.is_finite()) {
            return bad(format!("rtol = {} must be positive and finite", self.rtol));
        }
        if !(self.atol >= 0.0 && self.atol.is_finite()) {
            return bad(format!(
                "atol = {} must be non-negative and finite",
                self.atol
            ));
        }
        if self.h_max.is_nan() || self.h_max <= 0.0 {
            return bad(format!("h_max = {} must be positive", self.h_max));
        }
        if let Some(h) = self.h_init {
            if !(h > 0.0 && h.is_finite()) {
                return bad(format!("h_init = {h} must be positive and finite"));
            }
        }
        if self.max_steps == 0 {
            return bad("max_steps must be at least 1".to_string());
        }
        Ok(())
    }
}

/// Work done by one integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected step attempts.
    pub rejected_steps: usize,
    /// Calls of [`DdeSystem::rhs`](super::DdeSystem::rhs).
    pub rhs_evaluations: usize,
    /// Largest number of accepted steps held in the history ring at once.
    pub history_peak_steps: usize,
    /// Largest memory, in bytes, held by the history ring's step buffers at once.
    pub history_peak_bytes: usize,
}
