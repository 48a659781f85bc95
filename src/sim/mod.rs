//! Simulation of the delayed closed loop: the delay-differential integrator, the closed-loop
//! models, and the check of the bound (5) along the trajectory.

pub mod dde;
mod system;

pub use dde::{integrate, DdeSettings, Integrator, Observer, SimError, Stats, StepView};
pub use system::DdeSystem;
