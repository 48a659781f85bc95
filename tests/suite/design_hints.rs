//! What `design` (and `certify`) say when no design can help, and when a design's optimum is
//! vacuous: the messages with their text, and the closed-form obstruction on small cases.

use scalecert::certify::problem;
use scalecert::design::obstruction::{find, Cause};
use scalecert::network::Network;
use scalecert::spec::{self, GainKind};

use crate::util::{cli::run, load, repo};

const PLATOON: &str = "examples/path-one-layer.toml";

#[test]
fn a_platoon_where_only_the_head_hears_the_leader_cannot_be_designed() {
    let (_, err) = run(&["design", PLATOON, "--set", "topology.leader=[0]"], 1);
    assert!(
        err.contains("INFEASIBLE: agent 1 (in-degree 2, no leader link) fails C2 for every choice of gains (leader, instant and delayed) and every transform"),
        "{err}"
    );
    assert!(
        err.contains("contains 0, where A_bar_ii = J is nilpotent"),
        "{err}"
    );
    assert!(err.contains("no gains in the protocol can help"), "{err}");
    assert!(!err.contains("widen design.bounds"), "{err}");
    let (out, _) = run(
        &["design", PLATOON, "--set", "topology.leader=[0]", "--json"],
        1,
    );
    let v: serde_json::Value = serde_json::from_str(&out).expect("one JSON object");
    assert_eq!(v["feasible"], false);
    assert_eq!(v["obstruction"]["agent"], 1);
    assert_eq!(v["obstruction"]["cause"], "slope_reaches_zero");
    assert_eq!(v["obstruction"]["no_gains_help"], true);
}

#[test]
fn with_a_slope_bounded_away_from_zero_only_instant_gains_could_help() {
    let (_, err) = run(
        &[
            "design",
            PLATOON,
            "--set",
            "topology.leader=[0]",
            "--set",
            "protocol.coupling=\"0.1*x\"",
        ],
        1,
    );
    assert!(
        err.contains("agent 1 (in-degree 2, no leader link) fails C2 for every choice of the leader and delayed gains and every transform"),
        "{err}"
    );
    assert!(err.contains("no leader or delayed gains can help"), "{err}");
    assert!(err.contains("add \"instant\" to design.free"), "{err}");
    assert!(!err.contains("no gains in the protocol can help"), "{err}");
}

#[test]
fn certify_points_at_the_obstruction_instead_of_design() {
    let (out, _) = run(&["certify", PLATOON, "--set", "topology.leader=[0]"], 1);
    assert!(out.contains("NOT CERTIFIED: C2"), "{out}");
    assert!(
        out.contains("what would help: agent 1 (in-degree 2, no leader link) fails C2 for every choice of gains"),
        "{out}"
    );
    assert!(!out.contains("scalecert design"), "{out}");
}

#[test]
fn obstruction_causes_in_closed_form() {
    // Agent 2 hears nobody and not the leader: isolated.
    let seed_text = std::fs::read_to_string(repo().join("examples/seed.toml")).expect("seed");
    let three = seed_text.replace(
        "kind = \"circles\"",
        "kind = \"edges\"\nagents = 3\nedges = [[0, 1], [1, 0]]\nleader = [0, 1]",
    );
    let three = three.replace("circles = 10 ", "# circles = 10 ");
    let isolated = spec::parse(&three, "three.toml", &[]).expect("three agents parse");
    let net = Network::build(&isolated.topology).expect("builds");
    let (p, _) = problem(&isolated, &net, isolated.certificate.norm).expect("problem");
    let free = [GainKind::Leader, GainKind::Delayed, GainKind::Instant];
    let o = find(&p, &net, &free).expect("obstructed");
    assert_eq!((o.agent, o.cause), (Some(2), Cause::Isolated));
    assert!(o.no_gains_help());
    // Everyone hears the leader: no obstruction.
    let seed = load("examples/seed.toml", &[]);
    let net = Network::build(&seed.topology).expect("builds");
    let (p, _) = problem(&seed, &net, seed.certificate.norm).expect("problem");
    assert_eq!(find(&p, &net, &free), None);
    // A linear coupling (slope 0.1 only) with instant gains free: not proven obstructed.
    let lin = load(
        PLATOON,
        &["topology.leader=[0]", "protocol.coupling=\"0.1*x\""],
    );
    let net = Network::build(&lin.topology).expect("builds");
    let (p, _) = problem(&lin, &net, lin.certificate.norm).expect("problem");
    assert_eq!(find(&p, &net, &free), None);
    let o = find(&p, &net, &[GainKind::Leader, GainKind::Delayed]).expect("obstructed");
    assert_eq!(o.cause, Cause::NoInstantCoupling);
    assert!(!o.no_gains_help());
}

#[test]
fn the_coupling_optimum_at_min_margin_is_flagged_vacuous() {
    let (out, _) = run(&["design", "examples/seed.toml"], 0);
    assert!(out.contains("CERTIFIED (rigorous re-check)"), "{out}");
    assert!(
        out.contains("WARNING: the optimum is vacuous: the margin "),
        "{out}"
    );
    assert!(
        out.contains("sits at design.min_margin = 1e-6 and gamma = "),
        "{out}"
    );
    assert!(out.contains("raise design.min_margin"), "{out}");
    assert!(out.contains("--set design.min_margin=0.01"), "{out}");
    // With the suggested floor the warning is gone, and the design still certifies.
    let (out, _) = run(
        &[
            "design",
            "examples/seed.toml",
            "--set",
            "design.min_margin=0.01",
            "--json",
        ],
        0,
    );
    let v: serde_json::Value = serde_json::from_str(&out).expect("one JSON object");
    assert_eq!(v["warnings"], serde_json::json!([]), "{out}");
    let gamma = v["certificate"]["gamma"].as_f64().expect("gamma");
    assert!(gamma <= 1e4, "{gamma}");
}

#[test]
fn a_margin_optimum_without_delayed_coupling_is_flagged_decoupled() {
    let (out, _) = run(
        &[
            "design",
            "examples/seed.toml",
            "--objective",
            "margin",
            "--json",
        ],
        0,
    );
    let v: serde_json::Value = serde_json::from_str(&out).expect("one JSON object");
    let delayed: Vec<f64> = v["gains"]["delayed"]
        .as_array()
        .expect("gains")
        .iter()
        .map(|g| g.as_f64().expect("number"))
        .collect();
    assert!(delayed.iter().all(|g| g.abs() <= 1e-9), "{delayed:?}");
    let w = v["warnings"].as_array().expect("warnings");
    let decoupled = w
        .iter()
        .find(|w| w["kind"] == "delayed_gains_zero")
        .expect("the decoupled warning");
    let msg = decoupled["message"].as_str().expect("message");
    assert!(
        msg.contains("every designed delayed gain is 0, so the designed network has no delayed coupling and, without instant gains, the agents are decoupled"),
        "{msg}"
    );
    assert!(
        msg.contains("add a lower bound on the delayed gains"),
        "{msg}"
    );
    assert!(msg.contains("--set 'design.free=[\"leader\"]'"), "{msg}");
}
