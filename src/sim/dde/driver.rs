//! The driver: owns the loop over steps, the step limit, cancellation and the observer.

use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};

use super::DdeSystem;
use super::{DdeSettings, Integrator, SimError, Stats, StepView};

/// Receives the initial state and every accepted step (e.g. to record a trajectory or track
/// a maximum deviation). Any `FnMut(&StepView) -> ControlFlow<()>` is an observer.
pub trait Observer {
    /// Called once with t0 and y(t0) = phi(t0) before the first step.
    fn start(&mut self, _t0: f64, _y0: &[f64]) {}
    /// Called after each accepted step; `Break` ends the integration early, without error.
    fn step(&mut self, view: &StepView<'_>) -> ControlFlow<()>;
}

impl<F: FnMut(&StepView<'_>) -> ControlFlow<()>> Observer for F {
    fn step(&mut self, view: &StepView<'_>) -> ControlFlow<()> {
        self(view)
    }
}

/// Integrates `sys` over [t0, t_end] of `settings`, showing each accepted step to
/// `observer`. Stops early without error when the observer breaks; with
/// [`SimError::Cancelled`] when `cancel` is raised (checked before every step), with
/// [`SimError::MaxSteps`] after `max_steps` accepted steps short of t_end.
pub fn integrate<S: DdeSystem + ?Sized>(
    sys: &S,
    settings: &DdeSettings,
    observer: &mut dyn Observer,
    cancel: Option<&AtomicBool>,
) -> Result<Stats, SimError> {
    let mut integrator = Integrator::new(sys, settings)?;
    observer.start(integrator.t(), integrator.y());
    while !integrator.finished() {
        let t = integrator.t();
        if cancel.is_some_and(|flag| flag.load(Ordering::Relaxed)) {
            return Err(SimError::Cancelled { t });
        }
        let steps = integrator.stats().steps;
        if steps >= settings.max_steps {
            return Err(SimError::MaxSteps { t, steps });
        }
        match integrator.step()? {
            Some(view) => {
                if observer.step(&view).is_break() {
                    break;
                }
            }
            None => break,
        }
    }
    Ok(integrator.stats())
}
