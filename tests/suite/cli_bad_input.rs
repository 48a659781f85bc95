//! Bad input through the real binary: exit code 2, a message naming the field with its line
//! and column, nothing on stdout, no panic.

use crate::util::scalecert;

/// Run `certify` on `src` (written to a temp file `bad.toml`); return stderr.
fn bad(src: &str, extra: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, src).unwrap();
    let out = scalecert()
        .arg("certify")
        .arg(&path)
        .args(extra)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(2),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stdout.is_empty(), "stdout must stay empty on bad input");
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        !err.contains("panicked") && !err.contains("internal error"),
        "{err}"
    );
    err
}

fn seed() -> String {
    std::fs::read_to_string("examples/seed.toml").unwrap()
}

/// The 1-based line of the first line of `src` containing `needle`.
fn line_of(src: &str, needle: &str) -> usize {
    src.lines()
        .position(|l| l.contains(needle))
        .expect("needle present")
        + 1
}

#[test]
fn malformed_toml() {
    let src = seed().replace("layers = 2", "layers = = 2");
    let err = bad(&src, &[]);
    assert!(
        err.contains(&format!("bad.toml:{}:", line_of(&src, "layers = = 2"))),
        "{err}"
    );
}

#[test]
fn unknown_field_with_suggestion() {
    let src = seed().replace("delayed_gains", "delayed_gain");
    let err = bad(&src, &[]);
    let line = line_of(&src, "delayed_gain ");
    assert!(
        err.contains("unknown field `delayed_gain` in [protocol]; did you mean `delayed_gains`?"),
        "{err}"
    );
    assert!(err.contains(&format!("bad.toml:{line}:1")), "{err}");
}

#[test]
fn wrong_type() {
    let src = seed().replace("layers = 2", "layers = \"two\"");
    let err = bad(&src, &[]);
    assert!(err.contains("protocol.layers must be"), "{err}");
    assert!(
        err.contains(&format!(
            "bad.toml:{}:10",
            line_of(&src, "layers = \"two\"")
        )),
        "{err}"
    );
}

#[test]
fn negative_delay() {
    let src = seed().replace("delay = 0.33", "delay = -0.33");
    let err = bad(&src, &[]);
    assert!(
        err.contains("protocol.delay must be >= 0, found -0.33"),
        "{err}"
    );
    assert!(
        err.contains(&format!("bad.toml:{}:9", line_of(&src, "delay = -0.33"))),
        "{err}"
    );
}

#[test]
fn gains_of_the_wrong_length() {
    let src = seed().replace("[0.321, 0.436, 0.213]", "[0.321, 0.436]");
    let err = bad(&src, &[]);
    assert!(
        err.contains("protocol.delayed_gains must have q + 1 = 3 numbers (c_0..c_2), found 2"),
        "{err}"
    );
    assert!(
        err.contains(&format!("bad.toml:{}:", line_of(&src, "[0.321, 0.436]"))),
        "{err}"
    );
}

#[test]
fn expression_that_does_not_parse() {
    let src = seed().replace("\"tanh(0.1*x)\"", "\"tanh(0.1*x\"");
    let err = bad(&src, &[]);
    assert!(
        err.contains("protocol.coupling is not a valid expression"),
        "{err}"
    );
    assert!(
        err.contains(&format!("bad.toml:{}:", line_of(&src, "\"tanh(0.1*x\""))),
        "{err}"
    );
}

#[test]
fn expression_unbounded_on_the_box() {
    let src = seed().replace("\"tanh(0.1*x)\"", "\"x^3\"");
    let err = bad(&src, &[]);
    assert!(
        err.contains("coupling `x^3` has unbounded slope over all of R"),
        "{err}"
    );
    let src = seed().replace("\"tanh(0.1*x)\"", "\"log(x)\"");
    let err = bad(&src, &[]);
    assert!(err.contains("protocol.coupling"), "{err}");
}

#[test]
fn empty_graph() {
    let src = seed()
        .replace("kind = \"circles\"", "kind = \"edges\"\nedges = []")
        .replace("circles = 10", "");
    let err = bad(&src, &[]);
    assert!(err.contains("topology.edges is empty"), "{err}");
}

#[test]
fn edge_to_a_missing_agent() {
    let src = seed()
        .replace(
            "kind = \"circles\"",
            "kind = \"edges\"\nagents = 5\nedges = [[0, 1], [3, 7]]",
        )
        .replace("circles = 10", "");
    let err = bad(&src, &[]);
    assert!(
        err.contains("edge [3, 7]: agent 7 does not exist; agents are 0..=4"),
        "{err}"
    );
    assert!(
        err.contains(&format!("bad.toml:{}:", line_of(&src, "[3, 7]"))),
        "{err}"
    );
}

#[test]
fn several_errors_are_reported_at_once() {
    let src = seed()
        .replace("delay = 0.33", "delay = -1.0")
        .replace("spacing = 0.4", "spacing = -0.4");
    let err = bad(&src, &[]);
    assert!(
        err.contains("protocol.delay") && err.contains("topology.spacing"),
        "{err}"
    );
}

#[test]
fn bad_override_names_the_override() {
    let err = bad(&seed(), &["--set", "protocol.dealy=0.5"]);
    assert!(err.contains("--set protocol.dealy=0.5"), "{err}");
    assert!(err.contains("did you mean `delay`?"), "{err}");
}

#[test]
fn bad_norm_flag_is_a_usage_error() {
    let err = bad(&seed(), &["--norm", "3"]);
    assert!(err.contains("invalid value '3'"), "{err}");
}
