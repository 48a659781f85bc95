//! The interface between the delay-differential integrator and the models it integrates.

/// A system of delay differential equations with one, possibly time-varying, delay:
///
/// ```text
/// y'(t) = f(t, y(t), y_D(t - tau(t)))      t >= t0,      y(t) = phi(t) for t <= t0,
/// ```
///
/// where y_D are the components of y listed by [`DdeSystem::delayed_components`]: the only
/// ones the integrator keeps a history of (in the closed loop, the agents' positions).
pub trait DdeSystem {
    /// Dimension of y.
    fn dim(&self) -> usize;
    /// Indices, ascending and distinct, of the components whose delayed values f reads.
    fn delayed_components(&self) -> &[usize];
    /// tau(t), in [0, max_delay()].
    fn delay(&self, t: f64) -> f64;
    /// tau_max >= tau(t) for all t.
    fn max_delay(&self) -> f64;
    /// Whether tau is constant: derivative discontinuities then sit exactly at t0 + k tau.
    fn constant_delay(&self) -> bool;
    /// dy = f(t, y, z) with z = y_D(t - tau(t)) (length `delayed_components().len()`).
    fn rhs(&self, t: f64, y: &[f64], z: &[f64], dy: &mut [f64]);
    /// The initial function phi(t) for t in [t0 - tau_max, t0] (all `dim()` components).
    fn history(&self, t: f64, y: &mut [f64]);
}
