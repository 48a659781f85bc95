//! `simulate` and `sweep` through the real binary.

use assert_cmd::Command;
use predicates::prelude::*;

fn scalecert() -> Command {
    Command::cargo_bin("scalecert").expect("binary built")
}

#[test]
fn simulate_json_has_the_contract_fields_and_writes_the_csv() {
    let dir = tempfile::tempdir().unwrap();
    let out = scalecert()
        .args([
            "simulate",
            "examples/seed.toml",
            "--json",
            "--circles",
            "2",
            "--horizon",
            "20",
        ])
        .arg("--out")
        .arg(dir.path())
        .assert()
        .code(0)
        .get_output()
        .stdout
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out).expect("one JSON object");
    assert_eq!(v["agents"], 12);
    assert_eq!(v["horizon"], 20.0);
    assert_eq!(v["max_deviation"].as_array().unwrap().len(), 12);
    assert_eq!(v["max_deviation_per_circle"].as_array().unwrap().len(), 2);
    assert_eq!(v["bound"]["holds"], true);
    let t = v["bound"]["tightness"].as_f64().unwrap();
    assert!(t > 0.0 && t <= 1.0);
    for k in [
        "final_deviation",
        "steps",
        "rejected_steps",
        "rhs_evaluations",
    ] {
        assert!(v[k].is_number(), "{k}");
    }
    let csv = std::fs::read_to_string(dir.path().join("deviations.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines.next().unwrap().starts_with("t,agent_0,agent_1"));
    // 0, 0.05, ..., 20: 401 rows.
    assert_eq!(lines.count(), 401);
    // No temporary files left behind.
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");
}

#[test]
fn sweep_json_reports_per_circle_maxima() {
    let out = scalecert()
        .args([
            "sweep",
            "examples/seed.toml",
            "--circles",
            "1..=3",
            "--json",
        ])
        .assert()
        .code(0)
        .get_output()
        .stdout
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(v["circles"], serde_json::json!([1, 2, 3]));
    assert_eq!(v["per_circle_max"].as_array().unwrap().len(), 3);
    assert_eq!(v["amplified"], false);
}

#[test]
fn sweep_needs_circles_and_a_valid_range() {
    scalecert()
        .args(["sweep", "examples/ring.toml", "--circles", "1..=3"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "sweep needs topology.kind = \"circles\"",
        ));
    scalecert()
        .args(["sweep", "examples/seed.toml", "--circles", "3..=1"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("the range must be non-empty"));
}

#[test]
fn simulate_rejects_a_bad_horizon() {
    scalecert()
        .args(["simulate", "examples/seed.toml", "--horizon=-1"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "the horizon must be a positive number of seconds",
        ));
}

#[test]
fn sweep_exits_one_when_c3_is_broken() {
    scalecert()
        .args([
            "sweep",
            "examples/seed.toml",
            "--circles",
            "1..=2",
            "--json",
        ])
        .args([
            "--set",
            "protocol.delayed_gains=[12.84, 17.44, 8.52]",
            "--set",
            "simulation.horizon=30",
        ])
        .assert()
        .code(1)
        .stdout(predicate::str::contains("\"bound_holds\": false"));
}

#[test]
fn a_local_certificate_reports_whether_the_trajectory_stayed_in_the_box() {
    let out = scalecert()
        .args([
            "simulate",
            "examples/seed.toml",
            "--json",
            "--circles",
            "2",
            "--horizon",
            "20",
        ])
        .args(["--set", "certificate.coupling_box=1.0"])
        .assert()
        .code(0)
        .get_output()
        .stdout
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    // Deviations stay below 0.06 m, so every coupling argument e_j - e_i stays within 1 m.
    assert_eq!(v["stayed_in_box"], true);
    let out = scalecert()
        .args([
            "simulate",
            "examples/seed.toml",
            "--json",
            "--circles",
            "2",
            "--horizon",
            "20",
        ])
        .args(["--set", "certificate.coupling_box=0.001"])
        .output()
        .unwrap()
        .stdout;
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(v["stayed_in_box"], false);
}
