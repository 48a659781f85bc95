//! Helpers shared by the spec tests: a minimal valid spec and checks of diagnostics.

use scalecert::spec::{parse, Diagnostic, Override};

/// A valid spec; cases edit one line of it. Line numbers:
/// 1 `[topology]`, 2 `kind`, 3 `circles`, 4 blank, 5 `[protocol]`, 6 `delay`,
/// 7 `leader_gains`, 8 `delayed_gains`, 9 `coupling`.
pub const BASE: &str = include_str!("../../fixtures/spec/minimal.toml");

/// BASE without its comment line, so that line numbers match the list above.
pub fn base() -> String {
    BASE.lines().skip(1).map(|l| format!("{l}\n")).collect()
}

pub fn errors(src: &str) -> Vec<Diagnostic> {
    errors_with(src, &[])
}

pub fn errors_with(src: &str, overrides: &[&str]) -> Vec<Diagnostic> {
    let ovs: Vec<Override> = overrides
        .iter()
        .map(|s| s.parse().expect("test override is KEY=VALUE"))
        .collect();
    match parse(src, "test.toml", &ovs) {
        Ok(_) => panic!("spec was accepted:\n{src}"),
        Err(d) => d.0,
    }
}

pub fn only(src: &str) -> Diagnostic {
    let mut d = errors(src);
    assert_eq!(d.len(), 1, "expected one diagnostic, got {d:#?}");
    d.remove(0)
}

#[track_caller]
pub fn check(d: &Diagnostic, field: &str, line: usize, column: usize, message: &str) {
    assert_eq!(d.message, message);
    assert_eq!(d.field, field);
    assert_eq!(
        (d.line, d.column),
        (line, column),
        "position of `{message}`"
    );
}

/// `base()` with the line starting with `prefix` replaced by `line`.
pub fn with_line(prefix: &str, line: &str) -> String {
    let src = base();
    assert!(
        src.lines().any(|l| l.starts_with(prefix)),
        "no line {prefix}"
    );
    src.lines()
        .map(|l| {
            if l.starts_with(prefix) {
                format!("{line}\n")
            } else {
                format!("{l}\n")
            }
        })
        .collect()
}
