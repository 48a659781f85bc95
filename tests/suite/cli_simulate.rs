//! `simulate` and `sweep` through the real binary.

use crate::util::scalecert;
use predicates::prelude::*;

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
fn sweep_needs_the_flag_of_the_family_and_a_valid_range() {
    scalecert()
        .args(["sweep", "examples/ring.toml", "--circles", "1..=3"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "error: --circles needs topology.kind = \"circles\"; this spec's topology is ring (50 agents); give --agents A..=B",
        ));
    scalecert()
        .args(["sweep", "examples/grid.toml", "--agents", "1..=3"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "error: --agents needs topology.kind = \"ring\" or \"path\"; this spec's topology is grid (10 x 10); give --side A..=B",
        ));
    scalecert()
        .args(["sweep", "examples/ring.toml", "--agents", "2..=5"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "error: --agents 2: a ring has at least 3 agents; start the range at 3",
        ));
    scalecert()
        .args(["sweep", "examples/grid.toml", "--side", "2..=3", "--set", "topology.cols=3"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "error: --side needs a square grid (topology.kind = \"grid\" with rows = cols); this spec's topology is grid (10 x 3)",
        ));
    scalecert()
        .args(["sweep", "examples/grid.toml", "--side", "1..=3"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "error: --side 1: a grid has a side of at least 2 (a network has at least 2 agents); start the range at 2",
        ));
    scalecert()
        .args(["sweep", "examples/ring.toml"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "--circles <RANGE>|--agents <RANGE>|--side <RANGE>",
        ));
    scalecert()
        .args([
            "sweep",
            "examples/path-one-layer.toml",
            "--agents",
            "1..=2",
            "--circles",
            "1",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("cannot be used with"));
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

/// `simulate --json` of `args`: (exit code, the JSON object).
fn simulate_json(args: &[&str]) -> (i32, serde_json::Value) {
    let out = scalecert()
        .arg("simulate")
        .args(args)
        .arg("--json")
        .output()
        .unwrap();
    let v = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{args:?}: {e}\n{}", String::from_utf8_lossy(&out.stderr)));
    (out.status.code().unwrap(), v)
}

/// The bound object of a run that must not report a violation: exit 0, `holds`, a verdict
/// that is not "violated", and the allowance it used.
fn not_violated(args: &[&str]) -> serde_json::Value {
    let (code, v) = simulate_json(args);
    let b = &v["bound"];
    assert_eq!(b["applicable"], true, "{args:?}: {b}");
    assert_eq!(b["holds"], true, "{args:?}: {b}");
    assert_ne!(b["verdict"], "violated", "{args:?}: {b}");
    assert!(b["allowance"].as_f64().unwrap() >= 0.0, "{args:?}: {b}");
    assert_eq!(code, 0, "{args:?}: {b}");
    v
}

#[test]
fn a_formation_without_disturbance_meets_its_zero_bound() {
    // No disturbance, no offset: the bound (5) is 0 and so is the deviation. Today's main
    // divides 0 by 0 and reports "VIOLATED at t = 0: deviation 0 > bound 0".
    let v = not_violated(&["examples/grid.toml"]);
    assert_eq!(v["bound"]["worst"]["bound"], 0.0);
    assert_eq!(v["final_deviation"], 0.0);
    scalecert()
        .args(["simulate", "examples/grid.toml"])
        .assert()
        .code(0)
        .stdout(predicate::str::contains("VIOLATED").not())
        .stdout(predicate::str::contains(
            "BOUND (5) HOLDS: deviation + integration allowance <= bound at every sample",
        ));
}

#[test]
fn a_deviation_that_is_zero_to_rounding_is_below_resolution_not_a_violation() {
    // The unicycle's hand error is zero in exact arithmetic, against a bound of exactly 0.
    // The computed one is integration error: measured 7.8e-9, 1.5e-10, 6.3e-13 and 8.0e-15 at
    // rtol 1e-6, 1e-8, 1e-10 and 1e-12 (its steps of about 2 s are longer than the delay, so
    // each runs the fixed-point sweeps). At every rtol it must stay within the allowance.
    for rtol in ["1e-6", "1e-8", "1e-10", "1e-12"] {
        let v = not_violated(&[
            "examples/authors-design.toml",
            "--set",
            &format!("simulation.rtol={rtol}"),
        ]);
        let b = &v["bound"];
        assert_eq!(b["worst"]["bound"], 0.0);
        assert_eq!(b["verdict"], "below-resolution", "rtol {rtol}: {b}");
        let dev = b["worst"]["deviation"].as_f64().unwrap();
        let allowance = b["allowance"].as_f64().unwrap();
        assert!(dev <= allowance, "rtol {rtol}: {b}");
    }
    scalecert()
        .args(["simulate", "examples/authors-design.toml"])
        .assert()
        .code(0)
        .stdout(predicate::str::contains(
            "below the integrator's resolution",
        ));
}

const FOUR_CYCLE: &str = r#"
name = "Directed 4-cycle, seed gains"
dimension = 2

[topology]
kind = "edges"
agents = 4
edges = [[0, 1], [1, 2], [2, 3], [3, 0]]

[protocol]
layers = 2
delay = 0.33
leader_gains = [1.4342, 1.536, 0.4937]
delayed_gains = [0.321, 0.436, 0.213]
coupling = "tanh(0.1*x)"

[[disturbance]]
agent = 2
polynomial = [[0.07, 0.06], [0.02, -0.04]]
residual = []

[simulation]
horizon = 80.0
leader_velocity = [0.04, 0.0]
"#;

#[test]
fn a_certified_directed_cycle_at_the_default_rtol_is_not_violated() {
    // Today's main, default rtol: "VIOLATED at t = 68 s: 3.19e-11 > 1.56e-11"; at rtol 1e-10
    // it passes: integration error, not a violation.
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("cycle.toml");
    std::fs::write(&spec, FOUR_CYCLE).unwrap();
    let spec = spec.to_str().unwrap();
    let default_rtol = not_violated(&[spec]);
    let tight = not_violated(&[spec, "--set", "simulation.rtol=1e-11"]);
    // The tight run resolves what the default one cannot: its deviation at the end is within
    // the default run's resolution of the default run's value.
    let (a, b) = (
        default_rtol["final_deviation"].as_f64().unwrap(),
        tight["final_deviation"].as_f64().unwrap(),
    );
    let res = default_rtol["final_deviation_resolution"].as_f64().unwrap();
    assert!((a - b).abs() <= res, "{a} vs tight {b}, resolution {res}");
}

#[test]
fn the_seed_without_its_residual_over_300_s_is_not_violated() {
    // Today's main: "VIOLATED at t = 112 s: 8.45e-11 > 6.41e-11" (the bound decays as
    // kappa e^{-lambda_hat t} H_zeta and the deviation reaches the integration floor).
    let v = not_violated(&[
        "examples/seed.toml",
        "--horizon",
        "300",
        "--set",
        "disturbance.0.residual=[]",
    ]);
    assert_eq!(v["bound"]["residual_sup"], 0.0);
}

/// `simulate --out DIR` writes deviations.csv through a temporary file and a rename, so a run
/// that fails leaves no partial file. Two failures after the spec was accepted and the
/// simulation ran: the CSV's name is taken by a directory (the rename fails after the
/// temporary file was written in full), and DIR is a file (nothing can be created in it).
/// Each exits 2 naming the file, and leaves the directory as it was: no temporary file, no
/// CSV, the obstacle untouched.
#[test]
fn a_failed_simulate_leaves_no_partial_csv() {
    let dir = tempfile::tempdir().unwrap();
    let blocker = dir.path().join("deviations.csv");
    std::fs::create_dir(&blocker).unwrap();
    std::fs::write(blocker.join("keep.txt"), "keep").unwrap();
    let args = [
        "simulate",
        "examples/seed.toml",
        "--circles",
        "1",
        "--horizon",
        "5",
    ];
    scalecert()
        .args(args)
        .arg("--out")
        .arg(dir.path())
        .assert()
        .code(2)
        .stderr(predicate::str::contains(format!(
            "error: cannot write `{}`",
            blocker.display()
        )));
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        ["deviations.csv"],
        "a temporary file was left behind"
    );
    assert!(blocker.is_dir());
    assert_eq!(
        std::fs::read_to_string(blocker.join("keep.txt")).unwrap(),
        "keep"
    );

    let file = dir.path().join("plain");
    std::fs::write(&file, "not a directory").unwrap();
    scalecert()
        .args(args)
        .arg("--out")
        .arg(&file)
        .assert()
        .code(2)
        .stderr(predicate::str::contains(format!(
            "error: cannot create output directory `{}`",
            file.display()
        )));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "not a directory");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
}
