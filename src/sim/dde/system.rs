//! The interface between the delay-differential integrator and the models it integrates.

use super::DelayedReads;

/// A system of delay differential equations with m >= 1, possibly time-varying, delays:
///
/// ```text
/// y'(t) = f(t, y(t), y_D(t - tau_1(t)), ..., y_D(t - tau_m(t)))      t >= t0,
/// y(t) = phi(t)                                                         t <= t0,
/// ```
///
/// where y_D are the components of y listed by [`DdeSystem::delayed_components`]: the only
/// ones the integrator keeps a history of (in the closed loop, the agents' positions).
///
/// A system with several delays overrides [`DdeSystem::delay_count`] (1 by default); every
/// system writes its delays with [`DdeSystem::delays`].
///
/// A system is `Sync`: the integrator reads the history and phi in parallel over parts of z
/// (`crate::sim::par`), and a large system evaluates its right-hand side in parallel
/// itself. Whatever a system parallelises should give the same bits for any number of
/// threads, as the closed loop does.
pub trait DdeSystem: Sync {
    /// Dimension of y.
    fn dim(&self) -> usize;
    /// Indices, ascending and distinct, of the components whose delayed values f reads.
    fn delayed_components(&self) -> &[usize];
    /// tau_max >= tau_k(t) for all t and k.
    fn max_delay(&self) -> f64;
    /// Whether every delay is constant: derivative discontinuities then sit exactly at
    /// t0 + sum_k j_k tau_k (j_k >= 0 integers).
    fn constant_delay(&self) -> bool;
    /// The number m >= 1 of delays; 1 unless overridden.
    fn delay_count(&self) -> usize {
        1
    }
    /// tau_1(t), ..., tau_m(t) into `out` (length `delay_count()`), each in
    /// [0, max_delay()].
    fn delays(&self, t: f64, out: &mut [f64]);
    /// tau_k(t) alone (k from 0), for the breakpoint search, which follows one delay at a
    /// time; `scratch` has `delay_count()` entries. The default evaluates all of them with
    /// [`DdeSystem::delays`] and picks k, O(m); a system with many time-varying delays
    /// overrides it with an O(1) evaluation.
    fn delay(&self, k: usize, t: f64, scratch: &mut [f64]) -> f64 {
        self.delays(t, scratch);
        scratch[k]
    }
    /// What f reads at each delay, when not all of y_D: for each k, the positions into
    /// `delayed_components()` of the components read at t - tau_k(t). `None` (the default)
    /// reads all of y_D at every delay.
    fn delayed_reads(&self) -> Option<&DelayedReads> {
        None
    }
    /// dy = f(t, y, z). Without read lists, z is the concatenation of `delay_count()` blocks
    /// of length `delayed_components().len()`, block k being y_D(t - tau_k(t)) (for one
    /// delay, z = y_D(t - tau(t))). With read lists, z is the concatenation over k of
    /// y_D\[p\](t - tau_k(t)) for the positions p of `delayed_reads().reads(k)`.
    fn rhs(&self, t: f64, y: &[f64], z: &[f64], dy: &mut [f64]);
    /// The initial function phi(t) for t in [t0 - tau_max, t0] (all `dim()` components).
    fn history(&self, t: f64, y: &mut [f64]);
    /// phi(t) of the delayed components at `positions` (into `delayed_components()`), into
    /// `out`: what a delay with read lists, or a part of z read by one thread, reads before
    /// t0. The default evaluates all of phi(t) with [`DdeSystem::history`] into a buffer of
    /// `dim()` entries it allocates, and picks: O(dim) per call; a system with many delays or
    /// many delayed components overrides it with O(positions.len()).
    fn history_reads(&self, t: f64, positions: &[u32], out: &mut [f64]) {
        let mut full = vec![0.0; self.dim()];
        self.history(t, &mut full);
        let delayed = self.delayed_components();
        for (o, &p) in out.iter_mut().zip(positions) {
            *o = full[delayed[p as usize]];
        }
    }
    /// Whether, with many distinct delays (more than about 60, when the breakpoints are
    /// merged), a step may cross breakpoints and land only on the last one within its reach,
    /// instead of landing on each. Right when each delay's jumps are small (a delay per link,
    /// each link a share of the coupling); the default lands on each, because the error
    /// estimate sees a crossed jump at only 1/5 to 1/50 of the error it makes.
    fn cross_breakpoints(&self) -> bool {
        false
    }
    /// The origin c(t) of the error coordinates the step-size control measures against: the
    /// weight of component i is atol + rtol max(|y_i - c_i(t)|, |y_new_i - c_i(t_new)|). A
    /// component that tracks a known, large, moving reference (an absolute position next to
    /// x_i*(t), an integrator state converging to a polynomial) gives that reference, so
    /// that rtol acts on the size of what is computed, not on the reference's size. Writes
    /// all `dim()` entries of `c` and returns true; the default returns false (c = 0, the
    /// usual weights) and leaves `c` alone.
    fn tolerance_origin(&self, _t: f64, _c: &mut [f64]) -> bool {
        false
    }
}
