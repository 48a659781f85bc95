//! Reports: figures sized for papers, the HTML and PDF reports built from Tera templates,
//! the LaTeX table and the JSON results, all computed in memory by [`analyse`] and
//! [`render`]; the CLI writes them.

pub mod analysis;
pub mod captions;
pub mod context;
pub mod delay;
pub mod document;
pub mod figures;
pub mod general;
pub mod html;
pub mod landscape;
pub mod latex;
pub mod link_delays;
pub mod numbers;
pub mod pdf;
pub mod prose;
pub mod typeset;
pub mod versions;

pub use analysis::{analyse, Analysis, AnalysisError, STAGES};
pub use delay::{delay_tradeoff, DelayTradeoff, NotCertified, SpecDelay};
pub use document::{render, OutputFile, Provenance, RenderError};
pub use figures::{
    bound_figure, delay_figure, deviations_figure, formation_figure, landscape_figure,
    per_circle_figure, Figure, FigureError, Width,
};
pub use landscape::{landscape, Landscape, LandscapeKind, Slice};
