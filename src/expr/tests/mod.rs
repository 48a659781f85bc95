//! Tests of the expression module.

mod deriv_tests;
mod dynamics_tests;
mod eval_tests;
mod parse_tests;
mod range_tests;
mod strategy;

use super::{parse, Expr, Var};

/// Parses with both variables allowed; panics on error (test sources are valid).
fn p(src: &str) -> Expr {
    parse(src, &[Var::X, Var::T]).unwrap_or_else(|e| panic!("parse `{src}`: {e}"))
}

/// Deterministic proptest configuration.
fn config(cases: u32) -> proptest::test_runner::Config {
    proptest::test_runner::Config {
        cases,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x0e4b_2026),
        failure_persistence: None,
        ..proptest::test_runner::Config::default()
    }
}
