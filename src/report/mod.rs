//! Reports: figures sized for papers (this module so far holds the figures of the sweep and
//! of the simulated deviations; HTML and PDF reports build on them).

pub mod figures;

pub use figures::{deviations_figure, per_circle_figure, Figure, Width};
