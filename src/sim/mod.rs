//! Simulation of the delayed closed loop: the delay-differential integrator, the closed-loop
//! models, the check of the bound (5) along the trajectory, and the check that the deviation
//! does not keep growing ([`growth`]).

pub mod dde;
pub mod eq5;
pub mod growth;
pub mod model;
mod output;
mod par;
mod record;
mod run;
mod sweep;

pub use dde::{
    integrate, longest_horizon, time_resolution, DdeSettings, DdeSystem, Integrator, Interpolant,
    Observer, SimError, Stats, StepView, DELAY_SPAN,
};
pub use growth::{Growth, GrowthVerdict};
pub use model::{ClosedLoop, ModelError, ModelOptions};
pub use run::{
    simulate, Eq5Check, Eq5Verdict, RunError, SimOptions, Simulation, Trajectory, Watch,
};
pub use sweep::{
    check_sizes, compare_groups, conclude, instance, simulate_instances, sizing_of, sweep,
    Amplification, Sweep, SweepError, SweepRun, ABS_TOL, REL_TOL,
};
