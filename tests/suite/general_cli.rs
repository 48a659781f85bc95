//! The commands on general networks: a family of custom agents certified for every N, an
//! equilibrium that cannot be verified, what `design` and `sweep` say about what they cannot
//! do, and `check` on the examples.

use crate::util::scalecert;
use serde_json::Value;

fn json_of(args: &[&str]) -> (Value, i32) {
    let out = scalecert().args(args).output().expect("runs");
    let v: Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    (v, out.status.code().expect("exit code"))
}

/// The positive root of lambda - a + b e^{lambda tau} = 0 by bisection (the function grows
/// with lambda, from b - a < 0 at 0).
fn rate(a: f64, b: f64, tau: f64) -> f64 {
    let g = |l: f64| l - a + b * (l * tau).exp();
    let (mut lo, mut hi) = (0.0, a);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// x' = -(2 + sin t) x - x^3 on a ring with the delayed coupling 0.2 tanh(x_j - x_i): the
/// sup over states and t of d f/d x is -1, so sigma_bar = 1 (no layers, no leader, no instant
/// gains: C2_i = sup d f/d x), and C3_i = 0.2 (|S_i| + sum_j |s_j|) = 0.2 (2 + 2) = 0.8 with
/// tanh' in [0, 1]. The rows depend on the class alone (same parameters, x* = 0), so the
/// certificate holds for every N.
#[test]
fn a_ring_of_cubic_agents_is_certified_for_every_n_in_closed_form() {
    let (v, code) = json_of(&["certify", "examples/cubic-ring.toml", "--json"]);
    assert_eq!(code, 0);
    assert_eq!(v["certified"], true);
    assert_eq!(v["uniform_in_n"], true);
    let sb = v["sigma_bar"].as_f64().unwrap();
    let su = v["sigma_under"].as_f64().unwrap();
    // Exact inputs (1, 0.2 is a decimal: its enclosure moves sigma_under by an ulp or two).
    assert!(sb <= 1.0 && sb > 1.0 - 1e-12, "sigma_bar {sb}");
    assert!((0.8..0.8 + 1e-12).contains(&su), "sigma_under {su}");
    let lambda = v["lambda_hat"].as_f64().unwrap();
    let exact = rate(1.0, 0.8, 0.5);
    assert!(
        lambda <= exact && lambda > exact * (1.0 - 1e-9),
        "{lambda} vs {exact}"
    );
    assert_eq!(v["local"], false);
    assert!(v.get("equilibrium").is_none());
}

/// x' = -x^2 has the double root 0: the Jacobian there is singular, so the Krawczyk test
/// cannot prove an isolated equilibrium, and nothing is certified on top of it.
#[test]
fn an_equilibrium_the_test_cannot_verify_is_said_so_and_nothing_is_certified() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("double.toml");
    std::fs::write(
        &path,
        r#"name = "double root"
dimension = 1
[topology]
kind = "ring"
agents = 4
leader = "none"
[agent]
model = "custom"
dynamics = ["-x1^2"]
desired = "equilibrium"
state_box = 0.5
[protocol]
layers = 0
delay = 0.1
leader_gains = [0.0]
delayed_gains = [0.1]
coupling = "tanh(x)"
"#,
    )
    .unwrap();
    let p = path.to_str().unwrap();
    let (v, code) = json_of(&["certify", p, "--json"]);
    assert_eq!(code, 1);
    assert_eq!(v["certified"], false);
    assert_eq!(v["verdict"]["kind"], "inconclusive");
    let reason = v["verdict"]["reason"].as_str().unwrap();
    assert!(
        reason.starts_with("the equilibrium could not be verified (")
            && reason.ends_with("), so nothing is certified on top of it"),
        "{reason}"
    );
    assert_eq!(v["equilibrium"]["verified"], false);
    assert!(v["equilibrium"]["radius"].is_null());
    let out = scalecert().args(["simulate", p]).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("equilibrium x*: NOT verified ("), "{text}");
}

#[test]
fn design_refuses_a_general_spec_and_says_why() {
    let out = scalecert()
        .args(["design", "examples/weighted.toml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("this spec has weighted couplings, which its convex program does not model"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
}

#[test]
fn sweep_says_an_edge_list_is_one_network_and_points_to_check() {
    let out = scalecert()
        .args(["sweep", "examples/hopfield-chain.toml", "--agents", "2..=5"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("this spec's topology is explicit edges: an edge list is one network, not a family of sizes; `scalecert check SPEC`"),
        "{err}"
    );
}

#[test]
fn per_agent_parameters_fix_the_size_a_family_can_run() {
    let src = std::fs::read_to_string("examples/fhn-ring.toml").unwrap();
    let list = vec!["0.5"; 20].join(", ");
    let src = src.replace("I = 0.5,", &format!("I = [{list}],"));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("per.toml");
    std::fs::write(&path, src).unwrap();
    let out = scalecert()
        .args(["sweep", path.to_str().unwrap(), "--agents", "3..=5"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("--agents 3: agent.parameters.I gives one value per agent of this spec's network, so only its own size 20 can be simulated"),
        "{err}"
    );
}

/// `check` on the certified examples passes every check; on the growing chain it fails the
/// certificate and finds the amplification down the chain.
#[test]
fn check_passes_the_certified_examples_and_fails_the_growing_chain() {
    for f in ["examples/hopfield-chain.toml", "examples/cubic-ring.toml"] {
        let (v, code) = json_of(&["check", f, "--json"]);
        assert_eq!(code, 0, "{f}: {v}");
        assert_eq!(v["passed"], true, "{f}");
    }
    let (v, code) = json_of(&["check", "examples/hopfield-chain-growing.toml", "--json"]);
    assert_eq!(code, 1);
    assert_eq!(v["passed"], false);
    let text = v.to_string();
    assert!(text.contains("C3 fails at agent 2"), "{text}");
    assert!(
        text.contains("more than those at the nearer distance"),
        "{text}"
    );
}
