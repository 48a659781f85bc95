//! Everything the test modules share, in one place (ripgrep's `tests/util.rs`): the binary
//! (`cli`), the bundled examples (`examples`), the independent references (`reference`,
//! `measure`, `model`, `dde`), spec cases (`spec_cases`), the one proptest configuration and
//! the one way a test that needs an external tool behaves when the tool is missing.

#![allow(dead_code)]

pub mod cli;
pub mod dde;
pub mod examples;
pub mod measure;
pub mod model;
pub mod reference;
pub mod spec_cases;

pub use cli::scalecert;
pub use examples::{certified, load};

use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};
use std::cell::Cell;
use std::path::PathBuf;

pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The seed of every property test: the same cases on every run and machine, so a failure
/// reproduces by running the test again.
pub const PROPTEST_SEED: u64 = 0x5ca1_ec27_0012_0007;

/// The one proptest configuration: `cases` cases from [`PROPTEST_SEED`], and no failure
/// persistence. With a fixed seed a failure is found again on every run, so nothing is gained
/// by a `proptest-regressions` file (which would also be written into the source tree); a
/// failure that is fixed gets a named regression test instead.
pub fn proptest_config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(PROPTEST_SEED),
        failure_persistence: None,
        ..Config::default()
    }
}

/// What a property test did with one generated case.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Case {
    /// The law was checked on it.
    Checked,
    /// The case lies outside the law's domain (a spec that does not parse, an operation
    /// whose result is undefined); counted, not checked.
    Outside,
}

/// Runs `test` on `cases` inputs drawn from `strategy` with [`proptest_config`], counts the
/// cases checked and those outside the law's domain, prints both, and fails unless at least
/// `min_checked` were checked: a law that only ever meets cases it skips passes vacuously.
/// Returns (checked, outside).
#[track_caller]
pub fn check_cases<S: proptest::strategy::Strategy>(
    name: &str,
    cases: u32,
    min_checked: u32,
    strategy: S,
    test: impl Fn(S::Value) -> Result<Case, TestCaseError>,
) -> (u32, u32) {
    let checked = Cell::new(0u32);
    let outside = Cell::new(0u32);
    let mut runner = TestRunner::new(proptest_config(cases));
    let result = runner.run(&strategy, |v| {
        match test(v)? {
            Case::Checked => checked.set(checked.get() + 1),
            Case::Outside => outside.set(outside.get() + 1),
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
    let (c, o) = (checked.get(), outside.get());
    report_count(
        name,
        c,
        &format!("cases checked, {o} outside the law's domain"),
    );
    assert!(
        c >= min_checked,
        "{name}: only {c} of {cases} cases checked (at least {min_checked} wanted), {o} outside"
    );
    (c, o)
}

/// Prints `name: count what` to the stderr handle directly (the harness captures
/// `eprintln!`, not this), so `cargo test -- --nocapture` is not needed to see it.
pub fn report_count(name: &str, count: impl std::fmt::Display, what: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "{name}: {count} {what}");
}

/// Tell the person running `cargo test` that a check was skipped, on the uncaptured stderr.
pub fn skipped(what: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "SKIPPED {what}");
}

/// Whether `tool` can be run (`tool probe` succeeds): true when it can; when it cannot, a
/// failure where CI sets SCALECERT_REQUIRE_TOOLS (CI installs every tool these tests use),
/// else false, with the skip and its reason printed. Every check that needs an external
/// program (pdftotext, pdffonts, chromium, pdflatex) asks here first.
#[track_caller]
pub fn require_tool(tool: &str, probe: &str, what: &str) -> bool {
    let runs = std::process::Command::new(tool)
        .arg(probe)
        .output()
        .is_ok_and(|o| o.status.success());
    if runs {
        return true;
    }
    assert!(
        std::env::var_os("SCALECERT_REQUIRE_TOOLS").is_none(),
        "SCALECERT_REQUIRE_TOOLS is set but {tool} is missing (needed by the {what})"
    );
    skipped(&format!(
        "{what}: no {tool} on PATH (CI installs it and requires this test)"
    ));
    false
}
