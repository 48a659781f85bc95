//! The real binary: the one command helper every CLI test starts from.

use assert_cmd::Command;

/// `scalecert` built by cargo, run from the repository's root (where the examples are).
pub fn scalecert() -> Command {
    let mut cmd = Command::cargo_bin("scalecert").expect("binary built");
    cmd.current_dir(super::repo());
    cmd
}

/// Runs the binary with `args`, expects exit `code`, returns (stdout, stderr).
pub fn run(args: &[&str], code: i32) -> (String, String) {
    run_in(&super::repo(), args, code)
}

/// [`run`] in the directory `dir` (where the spec files of a test lie).
pub fn run_in(dir: &std::path::Path, args: &[&str], code: i32) -> (String, String) {
    let out = scalecert()
        .current_dir(dir)
        .args(args)
        .assert()
        .code(code)
        .get_output()
        .clone();
    (
        String::from_utf8(out.stdout).expect("utf-8"),
        String::from_utf8(out.stderr).expect("utf-8"),
    )
}
