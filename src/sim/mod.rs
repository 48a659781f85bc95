//! Simulation of the delayed closed loop: the delay-differential integrator, the closed-loop
//! models, and the check of the bound (5) along the trajectory.

mod system;

pub use system::DdeSystem;
