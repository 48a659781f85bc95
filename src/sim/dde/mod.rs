//! Delay-differential integrator: Dormand-Prince 5(4) with dense output, a bounded history
//! ring and discontinuity tracking, for systems with one, possibly time-varying, delay
//! ([`DdeSystem`](crate::sim::DdeSystem)):
//!
//! ```text
//! y'(t) = f(t, y(t), y_D(t - tau(t)))      t >= t0,      y(t) = phi(t) for t <= t0.
//! ```
//!
//! # Method
//! - **Step.** The explicit Runge-Kutta pair of Dormand and Prince, order 5 with an embedded
//!   order-4 error estimate, first-same-as-last (the last stage of an accepted step is the
//!   first of the next), with the 4th-order continuous extension of Hairer, Norsett and
//!   Wanner (Solving ODEs I, section II.6, the `CONTD5` of `DOPRI5`).
//! - **Step-size control.** err = sqrt(mean((e_i / (atol + rtol max(|y_i|, |y_new_i|)))^2)),
//!   accepted when err <= 1; the PI controller of `DOPRI5` (exponents 0.17 and 0.04, safety
//!   0.9, the step may shrink by at most 5x after an accepted step and grow by at most 10x;
//!   no growth right after a rejection), and Hairer's initial-step heuristic.
//! - **History.** Only the components y_D listed by `delayed_components` are kept, as the
//!   dense-output coefficients of each accepted step, in a ring covering [t - tau_max, t];
//!   older steps are dropped and their buffers reused, so memory does not grow with the
//!   horizon. For s <= t0 the value is phi(s) from [`DdeSystem::history`](crate::sim::DdeSystem::history).
//!   A delayed value is found by binary search on the steps' start times.
//! - **Delayed argument inside the current step.** When s = t - tau(t) lies beyond the last
//!   accepted point (a step longer than the delay, or tau(t) near 0), the first attempt
//!   extrapolates the continuous extension of the last accepted step (theta > 1), as in
//!   Hairer's `RETARD`; before the first accepted step, the Taylor polynomial
//!   y_D(t0) + (s - t0) y_D'(t0) is used. The error estimate does not see the extrapolation
//!   error (measured: 100x the tolerance at tau = 1e-3), so such an attempt is then repeated
//!   with its own continuous extension as the history inside the step (a fixed-point
//!   iteration, as in dde23), until y_new moves by less than 0.1 in the error norm, at most 4
//!   more sweeps (6 rhs evaluations each). A delay exactly 0 reads the stage's own state.
//!   Steps are also capped at `h_max`; `h_max` below the smallest delay avoids the iteration.
//! - **Discontinuities.** Derivative discontinuities propagate from t0. For a constant delay
//!   tau > 0 they are t0 + k tau, k = 1..=6; for a time-varying delay they are the points
//!   xi_{k+1} with xi_{k+1} - tau(xi_{k+1}) = xi_k, xi_0 = t0, up to 6 levels (found by
//!   bracketing and bisection, the first crossing after xi_k, which is the only one when
//!   t - tau(t) is increasing, i.e. tau' < 1). Beyond level 6 the discontinuity is in y^(7),
//!   past the method's order. Steps are shortened to land exactly on them (or stretched by
//!   at most 1% when that avoids a sliver step). At a breakpoint the step's last stages read
//!   the delayed value from the left and the next step starts with a fresh derivative from
//!   the right, so a jump of phi at t0 (phi(t0) != phi(t0-)) is integrated exactly.
//!
//! # Structure
//! [`Integrator`] makes one accepted step per call; [`integrate`] is the driver that owns the
//! loop, the step limit, cancellation and the [`Observer`].

mod breakpoints;
mod controller;
mod driver;
mod error;
mod history;
mod settings;
mod step;
mod tableau;
mod view;

pub use driver::{integrate, Observer};
pub use error::SimError;
pub use settings::{DdeSettings, Stats};
pub use step::Integrator;
pub use view::StepView;
