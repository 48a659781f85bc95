//! The real binary on the examples and on bad input: exit codes and messages.

use crate::util::scalecert;
use predicates::prelude::*;

#[test]
fn seed_certifies_with_norm_two_and_prints_one_json_object() {
    let out = scalecert()
        .args(["certify", "examples/seed.toml", "--json"])
        .assert()
        .code(0)
        .get_output()
        .stdout
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out).expect("stdout is one JSON object");
    assert_eq!(v["certified"], true);
    assert_eq!(v["norm"], "2");
    assert_eq!(v["layers"], 2);
    assert_eq!(v["agents"], 220);
    assert_eq!(v["uniform_in_n"], true);
    assert_eq!(v["max_in_degree"], 3);
    for k in [
        "sigma_bar",
        "sigma_under",
        "margin",
        "lambda_hat",
        "kappa",
        "gamma",
    ] {
        assert!(v[k].as_f64().is_some_and(|x| x > 0.0), "{k} = {}", v[k]);
    }
    assert_eq!(v["transform"].as_array().map(|a| a.len()), Some(2));
    for c in ["c1", "c2", "c3"] {
        assert_eq!(v["conditions"][c]["holds"], true, "{c}");
        assert!(v["conditions"][c].get("worst_agent").is_some());
    }
}

#[test]
fn seed_is_not_certified_in_the_inf_norm_and_names_the_condition() {
    scalecert()
        .args(["certify", "examples/seed.toml", "--norm", "inf"])
        .assert()
        .code(1)
        .stdout(predicate::str::contains("NOT CERTIFIED: C"))
        .stdout(predicate::str::contains("agent "))
        .stdout(predicate::str::contains("exceeds by"));
}

#[test]
fn seed_is_not_certified_in_the_one_norm_json_names_condition_agent_amount() {
    let out = scalecert()
        .args(["certify", "examples/seed.toml", "--norm", "1", "--json"])
        .assert()
        .code(1)
        .get_output()
        .stdout
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(v["certified"], false);
    let verdict = &v["verdict"];
    assert_eq!(verdict["kind"], "not_certified");
    assert!(["C2", "C3"].contains(&verdict["condition"].as_str().unwrap()));
    assert!(verdict["agent"].as_u64().is_some());
    assert!(verdict["amount"].as_f64().unwrap() > 0.0);
}

#[test]
fn fixed_transform_from_the_command_line_is_used() {
    let out = scalecert()
        .args([
            "certify",
            "examples/seed.toml",
            "--json",
            "--transform=-0.6,-1.5",
        ])
        .assert()
        .code(0)
        .get_output()
        .stdout
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(v["transform"], serde_json::json!([-0.6, -1.5]));
}

#[test]
fn transform_of_the_wrong_length_is_bad_input() {
    scalecert()
        .args(["certify", "examples/seed.toml", "--transform", "0.5"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "certificate.transform has 1 values but the protocol has 2 layers",
        ));
}

#[test]
fn missing_spec_file_is_bad_input() {
    scalecert()
        .args(["certify", "does-not-exist.toml"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "cannot read spec file `does-not-exist.toml`",
        ));
}

#[test]
fn unknown_subcommand_is_a_usage_error() {
    scalecert().args(["certifyy"]).assert().code(2);
}

#[test]
fn a_coupling_that_does_not_vanish_at_zero_fails_c1() {
    let dir = tempfile::tempdir().unwrap();
    let src = std::fs::read_to_string("examples/seed.toml")
        .unwrap()
        .replace(
            "coupling = \"tanh(0.1*x)\"",
            "coupling = \"tanh(0.1*x) + 0.01\"",
        );
    let path = dir.path().join("c1.toml");
    std::fs::write(&path, src).unwrap();
    scalecert()
        .args(["certify", path.to_str().unwrap()])
        .assert()
        .code(1)
        .stdout(predicate::str::contains(
            "NOT CERTIFIED: C1 fails: psi(0) != 0",
        ));
}

#[test]
fn json_output_is_identical_across_runs_and_thread_counts() {
    let run = |threads: &str| {
        scalecert()
            .env("RAYON_NUM_THREADS", threads)
            .args(["certify", "examples/three-layers.toml", "--json"])
            .output()
            .unwrap()
            .stdout
    };
    let one = run("1");
    assert!(!one.is_empty());
    assert_eq!(one, run("2"), "1 vs 2 threads");
    assert_eq!(one, run("2"), "two runs with 2 threads");
}
