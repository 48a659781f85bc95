//! Why an integration stopped before t_end.

use thiserror::Error;

/// Why an integration stopped before reaching t_end.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// The controller asked for a step too small to advance t in floating point.
    #[error(
        "step size {h:e} at t = {t} is below the floating-point resolution of t \
         (the problem may be stiff, or its solution singular there)"
    )]
    StepTooSmall {
        /// Time reached.
        t: f64,
        /// The step size that was too small.
        h: f64,
    },
    /// The limit `max_steps` on accepted steps was reached before t_end.
    #[error("reached the limit of {steps} accepted steps at t = {t} before t_end")]
    MaxSteps {
        /// Time reached.
        t: f64,
        /// Accepted steps made.
        steps: usize,
    },
    /// The state or its derivative became NaN or infinite and smaller steps did not help.
    #[error("the solution or its derivative became non-finite (NaN or infinite) at t = {t}")]
    NonFinite {
        /// Time reached.
        t: f64,
    },
    /// The cancellation flag was raised.
    #[error("integration cancelled at t = {t}")]
    Cancelled {
        /// Time reached.
        t: f64,
    },
    /// The settings or the system are inconsistent (the message says which field and why).
    #[error("invalid integration setup: {0}")]
    Settings(String),
}
