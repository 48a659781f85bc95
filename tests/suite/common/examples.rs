//! Helpers shared by the tests that load the bundled examples and run the binary.

#![allow(dead_code)]

use assert_cmd::Command;
use scalecert::certify::{certify, Certificate, CertifyOptions};
use scalecert::network::Network;
use scalecert::spec::{self, Override, Spec};
use std::path::PathBuf;

pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The spec at `path` (relative to the repository) with the `--set` overrides `sets`; a spec
/// that does not parse panics with its rendered diagnostics.
pub fn example(path: &str, sets: &[&str]) -> Spec {
    let src = std::fs::read_to_string(repo().join(path)).expect("example exists");
    let ov: Vec<Override> = sets.iter().map(|s| s.parse().expect("override")).collect();
    spec::parse(&src, path, &ov).unwrap_or_else(|d| panic!("{}", d.render(path, &src)))
}

/// [`example`], its network and its certificate with the spec's own options.
pub fn certified(path: &str, sets: &[&str]) -> (Spec, Network, Certificate) {
    let spec = example(path, sets);
    let net = Network::build(&spec.topology).expect("network");
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).expect("certify");
    (spec, net, cert)
}

pub fn scalecert() -> Command {
    let mut cmd = Command::cargo_bin("scalecert").expect("binary built");
    cmd.current_dir(repo());
    cmd
}

/// Runs the binary with `args`, expects exit `code`, returns (stdout, stderr).
pub fn run(args: &[&str], code: i32) -> (String, String) {
    let out = scalecert()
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
