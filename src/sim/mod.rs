//! Simulation of the delayed closed loop: the delay-differential integrator, the closed-loop
//! models, and the check of the bound (5) along the trajectory.

pub mod model;
mod system;

pub use model::{ClosedLoop, ModelError, ModelOptions};
pub use system::DdeSystem;
