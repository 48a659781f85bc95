//! TOML formation spec: parsing with spans, defaults, validation, diagnostics.

mod types;
pub use types::*;
