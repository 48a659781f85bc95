//! Flag values are parsed once, by clap, into the domain types: a bad one is refused before
//! any file is read, with the one line `error: --FLAG VALUE: why` that any bad input gets
//! (exit code 2, nothing on stdout).

use crate::util::cli::scalecert;
use std::process::Output;

fn run(args: &[&str]) -> Output {
    scalecert().args(args).output().expect("the binary runs")
}

#[test]
fn a_bad_flag_value_is_refused_before_the_spec_file_is_read() {
    // The spec file does not exist: the flag is what the message names.
    let cases: [(&[&str], &str); 6] = [
        (
            &["sweep", "absent.toml", "--circles", "0..=3"],
            "--circles `0..=3`: the range must be non-empty and start at 1 or more",
        ),
        (
            &["check", "absent.toml", "--circles", "1..=1001"],
            "--circles `1..=1001`: at most 1000 circles",
        ),
        (
            &["sweep", "absent.toml", "--circles", "1..=x"],
            "--circles `1..=x` is not a range of circles; expected e.g. `1..=10`",
        ),
        (
            &["certify", "absent.toml", "--transform", "-0.6,x"],
            "--transform -0.6,x: `x` is not a number; expected `auto` or alphas like `-0.6,-1.5`",
        ),
        (
            &["simulate", "absent.toml", "--horizon", "0"],
            "--horizon 0: the horizon must be a positive number of seconds",
        ),
        (
            &["design", "absent.toml", "--set", "protocol.delay"],
            "--set protocol.delay: expected KEY=VALUE (e.g. protocol.delay=0.5), found \
             `protocol.delay`",
        ),
    ];
    for (args, why) in cases {
        let out = run(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(out.stdout.is_empty(), "{args:?}");
        assert_eq!(
            String::from_utf8_lossy(&out.stderr),
            format!("error: {why}\n")
        );
    }
}

/// `--circles` of `simulate` is an override of `topology.circles`: the spec validates it like
/// the file's own value.
#[test]
fn simulate_circles_is_validated_by_the_spec() {
    let out = run(&["simulate", "examples/seed.toml", "--circles", "0"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("topology.circles must be >= 1, found 0"),
        "{err}"
    );
}
