//! `certificate.weights` on bad input and in the other commands: the exact messages of an eta
//! of the wrong length, a non-positive eta and the CSV errors; a given eta on another size of
//! its family; `design` and `check` refusing what they do not cover; and the uniform eta
//! changing nothing (byte for byte) while `"auto"` on a family says it is uniform.

use super::three_text;
use crate::util::cli::{run, run_in};
use crate::util::scalecert;
use scalecert::certify::{certify, CertifyError, CertifyOptions};
use serde_json::Value;

/// The three-agent spec with `weights` written to `spec.toml` in a temporary directory, with
/// `files` beside it.
fn three_dir(weights: &str, files: &[(&str, &str)]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(
        dir.path().join("spec.toml"),
        three_text(0, "1", "\"auto\"", weights),
    )
    .expect("write spec");
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).expect("write file");
    }
    dir
}

/// The line of `weights = ` in the three-agent spec (1-based), for the messages' locations.
fn weights_line() -> usize {
    three_text(0, "1", "\"auto\"", "\"x\"")
        .lines()
        .position(|l| l.starts_with("weights = \"x\""))
        .expect("a weights line")
        + 1
}

#[test]
fn an_eta_of_the_wrong_length_is_refused_naming_the_field() {
    let dir = three_dir("[1.0, 2.0]", &[]);
    let (_, err) = run_in(dir.path(), &["certify", "spec.toml"], 2);
    assert!(
        err.contains("error: certificate.weights has 2 entries but the network has 3 agents; give one eta_i > 0 per agent"),
        "{err}"
    );
    assert!(
        err.contains(&format!(
            "--> spec.toml:{}:11 (certificate.weights)",
            weights_line()
        )),
        "{err}"
    );
}

#[test]
fn a_zero_or_negative_eta_is_refused_with_its_index() {
    for (list, found) in [("[1.0, 0.0, 2.0]", "0"), ("[1.0, -1.5, 2.0]", "-1.5")] {
        let dir = three_dir(list, &[]);
        let (_, err) = run_in(dir.path(), &["certify", "spec.toml"], 2);
        assert!(
            err.contains(&format!(
                "error: certificate.weights[1] must be > 0, found {found}"
            )),
            "{err}"
        );
        assert!(
            err.contains(&format!(
                "--> spec.toml:{}:17 (certificate.weights[1])",
                weights_line()
            )),
            "{err}"
        );
        assert!(
            err.contains("= help: eta_i scales agent i's norm: a positive number"),
            "{err}"
        );
    }
}

#[test]
fn eta_csv_errors_name_the_file_row_and_column() {
    let cases = [
        ("1\nx\n3\n", "error: eta.csv, row 2, column 1: \"x\" is not a number; write a decimal such as 0.5, -3.25 or 1e-05"),
        ("1\n-2\n3\n", "error: eta.csv, row 2: eta_1 = -2 must be > 0"),
        ("1\n2\n", "error: eta.csv has 2 rows, the network has 3 agents"),
    ];
    for (csv, want) in cases {
        let dir = three_dir("{ csv = \"eta.csv\" }", &[("eta.csv", csv)]);
        let (_, err) = run_in(dir.path(), &["certify", "spec.toml"], 2);
        assert!(err.contains(want), "{csv:?}: {err}");
        assert!(
            err.contains(&format!(
                "--> spec.toml:{}:11 (certificate.weights)",
                weights_line()
            )),
            "{err}"
        );
    }
    // A good column is the given eta.
    let dir = three_dir("{ csv = \"eta.csv\" }", &[("eta.csv", "1\n1.3\n2.7\n")]);
    let out = scalecert()
        .current_dir(dir.path())
        .args(["certify", "spec.toml", "--json"])
        .output()
        .expect("runs");
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["weights"]["kind"], "given");
    assert_eq!(v["weights"]["eta"], serde_json::json!([1.0, 1.3, 2.7]));
}

#[test]
fn a_given_eta_on_another_size_of_the_family_is_an_input_error() {
    // Circles = 1 has 4 robots; the same spec on 2 circles (12 robots) has no eta for them.
    let spec = crate::util::load(
        "examples/seed.toml",
        &[
            "topology.circles=1",
            "certificate.weights=[1.0, 2.0, 3.0, 4.0]",
        ],
    );
    let (bigger, net) = scalecert::sim::instance(&spec, 2).expect("instance");
    match certify(&bigger, &net, &CertifyOptions::from_spec(&bigger)) {
        Err(e @ CertifyError::EtaLength { .. }) => assert_eq!(
            e.to_string(),
            "certificate.weights has 4 values but the network has 12 agents; give one eta_i > 0 per agent (a per-agent eta certifies the spec's own network only)"
        ),
        other => panic!("EtaLength expected, got {:?}", other.map(|c| c.verdict)),
    }
}

#[test]
fn design_refuses_a_per_agent_eta_naming_certificate_weights() {
    let (_, err) = run(
        &[
            "design",
            "examples/seed.toml",
            "--set",
            "topology.circles=1",
            "--set",
            "certificate.weights=[1.0, 2.0, 3.0, 4.0]",
        ],
        2,
    );
    assert!(
        err.contains("this spec has certificate.weights, a per-agent eta of the composite norm (C2 and C3 weigh each link by eta_j / eta_i), which its convex program does not model"),
        "{err}"
    );
}

#[test]
fn check_covers_only_the_spec_network_with_a_per_agent_eta() {
    let sets = [
        "--set",
        "topology.circles=1",
        "--set",
        "certificate.weights=[1.0, 2.0, 3.0, 4.0]",
    ];
    let mut args = vec!["check", "examples/seed.toml", "--circles", "1..=2"];
    args.extend(sets);
    let (_, err) = run(&args, 2);
    assert!(
        err.contains("error: certificate.weights weighs the agents with a per-agent eta, so the certificate holds for the spec's own network only and --circles would check sizes it does not cover; drop --circles, or set certificate.weights = \"uniform\" to check a range"),
        "{err}"
    );
    let mut args = vec!["check", "examples/seed.toml", "--json"];
    args.extend(sets);
    let (out, _) = run(&args, 0);
    let v: Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(
        v["circles"],
        serde_json::json!([1]),
        "the spec's own size only"
    );
    assert_eq!(v["certificate"]["weights"]["kind"], "given");
    assert_eq!(v["passed"], true);
}

#[test]
fn uniform_eta_leaves_certify_output_byte_identical() {
    let src = std::fs::read_to_string(crate::util::repo().join("examples/weighted.toml"))
        .expect("example");
    let dir = tempfile::tempdir().expect("temp dir");
    for (name, extra) in [
        ("plain.toml", ""),
        ("uniform.toml", "\n[certificate]\nweights = \"uniform\"\n"),
    ] {
        std::fs::write(dir.path().join(name), format!("{src}{extra}")).expect("write");
    }
    std::fs::copy(
        crate::util::repo().join("examples/weighted-w.csv"),
        dir.path().join("weighted-w.csv"),
    )
    .expect("copy csv");
    for json in [true, false] {
        let mut outs = Vec::new();
        for name in ["plain.toml", "uniform.toml"] {
            let mut args = vec!["certify", name];
            if json {
                args.push("--json");
            }
            let out = scalecert()
                .current_dir(dir.path())
                .args(&args)
                .output()
                .expect("runs");
            assert_eq!(out.status.code(), Some(0));
            // The spec's path is the one thing allowed to differ (the hints name it).
            outs.push(
                String::from_utf8(out.stdout)
                    .expect("utf-8")
                    .replace(name, "SPEC"),
            );
        }
        assert_eq!(outs[0], outs[1], "json = {json}");
        assert!(!outs[0].contains("\"weights\": {") && !outs[0].contains("norm weights eta"));
    }
}

#[test]
fn auto_on_a_family_is_uniform_and_says_so() {
    let (_, _, plain) = crate::util::certified("examples/ring.toml", &[]);
    let (_, _, auto) =
        crate::util::certified("examples/ring.toml", &["certificate.weights=\"auto\""]);
    let mut a = auto.to_json();
    let w = a
        .as_object_mut()
        .expect("object")
        .remove("weights")
        .expect("weights");
    assert_eq!(w["kind"], "auto");
    assert_eq!(w["uniform"], true);
    assert_eq!(w["eta"], Value::Null);
    assert_eq!(w["spread"], 1.0);
    assert!(w["reason"]
        .as_str()
        .expect("a reason")
        .contains("every number of agents"));
    assert_eq!(a, plain.to_json(), "otherwise the uniform certificate");
    assert!(auto.uniform_in_n);
}
