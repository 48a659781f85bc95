//! Delay-differential integrator: Dormand-Prince 5(4) with dense output, a bounded history
//! ring and discontinuity tracking, for systems with m >= 1, possibly time-varying, delays
//! ([`DdeSystem`]):
//!
//! ```text
//! y'(t) = f(t, y(t), y_D(t - tau_1(t)), ..., y_D(t - tau_m(t)))   t >= t0,   y = phi, t <= t0.
//! ```
//!
//! Each stage reads the history once per delay (one binary search over the held steps),
//! into the part of z that delay owns; the delays, z and phi's scratch are buffers allocated
//! once. By default every delay reads all of y_D (z is m blocks of n_d values). A system with
//! a delay per link gives **per-delay read lists** ([`DelayedReads`], from
//! [`DdeSystem::delayed_reads`]): delay k reads only the positions it lists, so a stage costs
//! O(m log S + total reads) instead of O(m n_d); before t0 it reads phi through
//! [`DdeSystem::history_reads`], and the breakpoint search follows one delay at a time through
//! [`DdeSystem::delay`]. Without lists the integration is the full lists, bit for bit.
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
//!   dense-output coefficients of each accepted step (r_1..r_5 of a component side by side,
//!   so a read touches one run of 40 bytes), in a ring covering [t - tau_max, t];
//!   older steps are dropped and their buffers reused, so memory does not grow with the
//!   horizon. For s <= t0 the value is phi(s) from [`DdeSystem::history`].
//!   A delayed value is found by binary search on the steps' start times.
//! - **Delayed argument inside the current step.** When some s = t - tau_k(t) lies beyond the last
//!   accepted point (a step longer than the delay, or tau(t) near 0), the first attempt
//!   extrapolates the continuous extension of the last accepted step (theta > 1), as in
//!   Hairer's `RETARD`; before the first accepted step, the Taylor polynomial
//!   y_D(t0) + (s - t0) y_D'(t0) is used. The error estimate does not see the extrapolation
//!   error (measured: 100x the tolerance at tau = 1e-3), so such an attempt is then repeated
//!   with its own continuous extension as the history inside the step (a fixed-point
//!   iteration, as in dde23), until y_new moves by less than 0.1 in the error norm, at most 4
//!   more sweeps (6 rhs evaluations each). A delay exactly 0 reads the stage's own state.
//!   Steps are also capped at `h_max`; `h_max` below the smallest delay avoids the iteration.
//! - **Discontinuities.** Derivative discontinuities propagate from t0. For constant delays
//!   tau_k > 0 they are t0 + sum_k j_k tau_k with 1 <= sum_k j_k <= 6 (one delay: t0 + j tau,
//!   j = 1..=6); for time-varying delays they are the levels of the tree xi -> xi' with
//!   xi' - tau_k(xi') = xi for some k, from xi_0 = t0, up to 6 levels (one delay: the chain
//!   xi_{j+1} - tau(xi_{j+1}) = xi_j; each found by bracketing and bisection, the first
//!   crossing after xi, which is the only one when t - tau_k(t) is increasing, i.e.
//!   tau_k' < 1). Beyond level 6 the discontinuity is in y^(7), past the method's order.
//!   At most 2000 are kept, **lower levels first** (the level that does not fit keeps its
//!   earliest points). With D distinct delays and D (D + 3) / 2 <= 2000 (levels 1 and 2 fit)
//!   the points are exact, merged only within the time resolution; with more, the points of
//!   level l are merged into the earliest of clusters of width
//!   R_l = tau_max ((p - 1)! rtol)^(1/(p-1)), p = l + q0 (q0 = 0 when phi jumps at t0, else 1;
//!   no merging for p = 1): landing d short of a jump J of y^(p) costs the first stage
//!   b_1 h |J| d^(p-1) / (p-1)!, unseen by the error estimate, at most b_1 rtol |y| for
//!   d <= R_l when the jumps of a level add up to |y| / tau_max^p; each level is built from
//!   the clusters of the one below in bounded work, so generation is O(D log D) plus a
//!   constant amount per level for any D (the rule, its argument and its cost in the
//!   `breakpoints` module). Steps are shortened to land exactly on them (or stretched by at
//!   most 1% when that avoids a sliver step; with many delays a system whose delays each carry
//!   a small jump may let steps cross them, [`DdeSystem::cross_breakpoints`]). At a
//!   breakpoint the step's last stages read the delayed value from the left and the next
//!   step starts with a fresh derivative from the right, so a jump of phi at t0
//!   (phi(t0) != phi(t0-)) is integrated exactly.
//!
//! # Parallelism
//! The stage sums y + h sum_j a_ij k_j, the delayed reads into z, the error norm's terms and
//! the history's coefficients are computed in parallel over parts of fixed size
//! (`crate::sim::par`), each element as the sequential loop computes it; the error norm's
//! terms are added in one pass in order. So the integration is the same bits for any number
//! of threads, provided the system's right-hand side is (the closed loop's is).
//!
//! # Structure
//! [`Integrator`] makes one accepted step per call; [`integrate`] is the driver that owns the
//! loop, the step limit, cancellation and the [`Observer`].

mod breakpoints;
mod controller;
mod driver;
mod error;
mod history;
mod reads;
mod settings;
mod step;
mod system;
mod tableau;
mod view;

pub use driver::{integrate, Observer};
pub use error::SimError;
pub use reads::DelayedReads;
pub use settings::{longest_horizon, time_resolution, DdeSettings, Stats, DELAY_SPAN};
pub use step::Integrator;
pub use system::DdeSystem;
pub use view::{Interpolant, StepView};
