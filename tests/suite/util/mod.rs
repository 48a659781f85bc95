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
use std::cell::RefCell;
use std::collections::BTreeMap;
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

/// The counts of one property test: for each law it states, how many generated cases it was
/// checked on and how many fell outside its domain (a spec that does not parse, a function
/// undefined on the interval).
#[derive(Default)]
pub struct Tally {
    counts: RefCell<BTreeMap<&'static str, (u32, u32)>>,
}

impl Tally {
    /// `law` was checked on this case.
    pub fn checked(&self, law: &'static str) {
        self.counts.borrow_mut().entry(law).or_default().0 += 1;
    }

    /// This case lies outside `law`'s domain: counted, not checked.
    pub fn outside(&self, law: &'static str) {
        self.counts.borrow_mut().entry(law).or_default().1 += 1;
    }

    /// [`Tally::checked`] when `checked`, else [`Tally::outside`].
    pub fn record(&self, law: &'static str, checked: bool) {
        if checked {
            self.checked(law);
        } else {
            self.outside(law);
        }
    }

    /// (checked, outside) for `law`.
    pub fn get(&self, law: &str) -> (u32, u32) {
        self.counts.borrow().get(law).copied().unwrap_or_default()
    }
}

/// Runs `test` on `cases` inputs drawn from `strategy` with [`proptest_config`]; `test`
/// records in the [`Tally`] which of `laws` it checked on each case. Prints every law's
/// counts and fails unless each was checked on at least `min_checked` cases: a law behind an
/// `if let` that only ever meets cases it skips would otherwise pass vacuously.
#[track_caller]
pub fn check_cases<S: proptest::strategy::Strategy>(
    name: &str,
    cases: u32,
    laws: &[(&'static str, u32)],
    strategy: S,
    test: impl Fn(&Tally, S::Value) -> Result<(), TestCaseError>,
) -> Tally {
    let tally = Tally::default();
    let mut runner = TestRunner::new(proptest_config(cases));
    if let Err(e) = runner.run(&strategy, |v| test(&tally, v)) {
        panic!("{name}: {e}");
    }
    for &(law, min_checked) in laws {
        let (c, o) = tally.get(law);
        report_count(
            name,
            c,
            &format!("of {cases} cases checked `{law}` ({o} outside its domain)"),
        );
        assert!(
            c >= min_checked,
            "{name}: `{law}` checked on {c} of {cases} cases, at least {min_checked} wanted ({o} outside its domain)"
        );
    }
    tally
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

/// `require_tool` on a tool that is there (cargo, which runs these tests) and on one that is
/// not: true; then false with the skip announced, or, where SCALECERT_REQUIRE_TOOLS is set (as
/// in CI), a failure naming the tool.
#[test]
fn require_tool_passes_skips_or_fails_as_documented() {
    assert!(require_tool(
        "cargo",
        "--version",
        "require_tool's own test"
    ));
    let missing = "scalecert-no-such-tool";
    if std::env::var_os("SCALECERT_REQUIRE_TOOLS").is_some() {
        let failed = std::panic::catch_unwind(|| require_tool(missing, "-v", "test"))
            .expect_err("a missing tool fails under SCALECERT_REQUIRE_TOOLS");
        let message = failed.downcast_ref::<String>().cloned().unwrap_or_default();
        assert!(message.contains(missing), "{message}");
    } else {
        assert!(!require_tool(missing, "-v", "require_tool's own test"));
    }
}
