//! Reports: figures sized for papers (this module so far holds the figures of the sweep and
//! of the simulated deviations; HTML and PDF reports build on them).

pub mod delay;
pub mod figures;
pub mod landscape;

pub use delay::{delay_tradeoff, DelayTradeoff, NotCertified};
pub use figures::{
    bound_figure, delay_figure, deviations_figure, formation_figure, landscape_figure,
    per_circle_figure, Figure, FigureError, Width,
};
pub use landscape::{landscape, Landscape, LandscapeKind, Slice};
