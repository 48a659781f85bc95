//! A reader that goes away (`scalecert certify SPEC | head -1`) ends the command quietly:
//! exit code 0 and nothing on stderr, as ripgrep does. It used to be an internal error
//! (`println!` panics on a broken pipe), exit code 3.

use std::process::{Command, Output, Stdio};

/// Run the real binary with `args`, closing the reading end of its stdout pipe before it
/// has written anything (every command here computes for a while first).
fn with_stdout_closed(args: &[&str]) -> Output {
    // A std Command (assert_cmd's cannot spawn with a pipe left open), from the repository.
    let mut child = Command::new(env!("CARGO_BIN_EXE_scalecert"))
        .current_dir(crate::util::repo())
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    drop(child.stdout.take());
    child.wait_with_output().expect("the binary ends")
}

#[test]
fn a_closed_stdout_ends_certify_simulate_and_sweep_with_exit_0_and_no_message() {
    let short = "simulation.horizon=2";
    let cases: [&[&str]; 4] = [
        &["certify", "examples/seed.toml"],
        &["certify", "examples/seed.toml", "--json"],
        &["simulate", "examples/seed.toml", "--json", "--set", short],
        &[
            "sweep",
            "examples/seed.toml",
            "--circles",
            "1..=2",
            "--json",
            "--set",
            short,
        ],
    ];
    for args in cases {
        let out = with_stdout_closed(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {stderr}");
        assert!(stderr.is_empty(), "{args:?}: {stderr}");
    }
}
