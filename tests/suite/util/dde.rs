//! A scalar delay equation y' = f(t, y(t), y(t - tau)) with one constant delay and a history
//! function: the shape most integrator tests need, written once.

use scalecert::sim::dde::DdeSystem;

pub struct Scalar {
    /// The delay tau(t) returned (constant).
    pub tau: f64,
    /// The declared tau_max (normally `tau`; larger or smaller to test the checks).
    pub max: f64,
    /// (t, y(t), y(t - tau)) -> y'(t).
    pub f: Box<dyn Fn(f64, f64, f64) -> f64 + Sync>,
    /// y(t) for t <= t0.
    pub history: Box<dyn Fn(f64) -> f64 + Sync>,
}

impl Scalar {
    /// y' = -a y(t - tau) with the given history.
    pub fn linear(a: f64, tau: f64, history: impl Fn(f64) -> f64 + Sync + 'static) -> Scalar {
        Scalar {
            tau,
            max: tau,
            f: Box::new(move |_, _, z| -a * z),
            history: Box::new(history),
        }
    }

    /// History 0 before t0 = 0 and 1 at 0 (a jump at t0).
    pub fn jump(t: f64) -> f64 {
        if t < 0.0 {
            0.0
        } else {
            1.0
        }
    }
}

impl DdeSystem for Scalar {
    fn dim(&self) -> usize {
        1
    }
    fn delayed_components(&self) -> &[usize] {
        &[0]
    }
    fn delays(&self, _t: f64, out: &mut [f64]) {
        out[0] = self.tau;
    }
    fn max_delay(&self) -> f64 {
        self.max
    }
    fn constant_delay(&self) -> bool {
        true
    }
    fn rhs(&self, t: f64, y: &[f64], z: &[f64], dy: &mut [f64]) {
        dy[0] = (self.f)(t, y[0], z[0]);
    }
    fn history(&self, t: f64, y: &mut [f64]) {
        y[0] = (self.history)(t);
    }
}

/// f of a [`PerRead`] system: (y, z, dy) with dy = f(y, z).
pub type PerReadRhs = Box<dyn Fn(&[f64], &[f64], &mut [f64]) + Sync>;

/// phi of a [`PerRead`] system: (t, y) with y = phi(t), all components.
pub type PerReadHistory = Box<dyn Fn(f64, &mut [f64]) + Sync>;

/// A system with constant delays, one per entry of `taus`, and (optionally) per-delay read
/// lists: the shape of every per-read test system, written once.
pub struct PerRead {
    pub delayed: Vec<usize>,
    pub taus: Vec<f64>,
    pub reads: Option<scalecert::sim::dde::DelayedReads>,
    /// (y, z, dy): dy = f(y, z).
    pub f: PerReadRhs,
    /// (t, y): y = phi(t), all components.
    pub phi: PerReadHistory,
}

impl DdeSystem for PerRead {
    fn dim(&self) -> usize {
        self.delayed.len()
    }
    fn delayed_components(&self) -> &[usize] {
        &self.delayed
    }
    fn delayed_reads(&self) -> Option<&scalecert::sim::dde::DelayedReads> {
        self.reads.as_ref()
    }
    fn delay_count(&self) -> usize {
        self.taus.len()
    }
    fn delays(&self, _t: f64, out: &mut [f64]) {
        out.copy_from_slice(&self.taus);
    }
    fn max_delay(&self) -> f64 {
        self.taus.iter().copied().fold(0.0, f64::max)
    }
    fn constant_delay(&self) -> bool {
        true
    }
    fn rhs(&self, _t: f64, y: &[f64], z: &[f64], dy: &mut [f64]) {
        (self.f)(y, z, dy);
    }
    fn history(&self, t: f64, y: &mut [f64]) {
        (self.phi)(t, y);
    }
}
