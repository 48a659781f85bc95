//! The bound (5) check against integration error: its allowance must not hide a genuine
//! violation. Each test evaluates (5) with constants that do not hold for the simulated
//! system, by a wide margin, and expects `Violated` beyond the allowance.

use scalecert::certify::Certificate;
use scalecert::network::Network;
use scalecert::sim::{simulate, Eq5Verdict, SimOptions, Simulation};
use scalecert::spec::Spec;

use crate::util::certified;

/// The overrides `circles` and `horizon` with the seed's delayed gains times 40, which C3
/// rejects and the delayed loop does not survive.
fn past_the_limit<'a>(circles: &'a str, horizon: &'a str) -> [&'a str; 3] {
    [
        circles,
        "protocol.delayed_gains=[12.84, 17.44, 8.52]",
        horizon,
    ]
}

fn run(spec: &Spec, net: &Network, cert: &Certificate) -> Simulation {
    simulate(spec, net, cert, &SimOptions::from_spec(spec), None).expect("simulation runs")
}

/// The verdict, and that a violation is resolved: deviation - allowance > bound there.
fn assert_violated(sim: &Simulation, what: &str) {
    let b = sim.eq5.as_ref().expect("bound applies");
    assert_eq!(b.verdict, Eq5Verdict::Violated, "{what}: {b:?}");
    assert!(!b.holds, "{what}");
    let (_, dev, bound) = b.worst;
    assert!(dev - b.allowance > bound, "{what}: {b:?}");
    assert!(sim.render().contains("BOUND (5) VIOLATED"), "{what}");
}

// The seed over its first 20 s (the transient, where the residual's term gamma W and the
// history term kappa e^{-lambda_hat t} H carry the bound): with the true constants the bound
// holds there; with either constant 10 times too small it must not.

#[test]
fn the_seed_keeps_its_bound_over_the_transient() {
    let (spec, net, cert) = certified("examples/seed.toml", &["simulation.horizon=20"]);
    let sim = run(&spec, &net, &cert);
    let b = sim.eq5.as_ref().expect("bound applies");
    assert_eq!(b.verdict, Eq5Verdict::Holds, "{b:?}");
}

// Measured on the seed as bundled (at formation at t <= 0, the residual drives it): its
// tightness is 0.039, the gamma W term carries the bound, and a trajectory that stays at 4%
// of the bound also stays below a tenth of it: gamma / 10 alone gives tightness 0.13, kappa
// and gamma both / 10 give 0.39, both true statements about this run, not violations.
// Kappa and gamma both / 100 put the bound near 0.0043 m at t = 3.9 s against a deviation of
// 0.055 m.
#[test]
fn kappa_and_gamma_a_hundred_times_too_small_are_a_violation_of_the_seed() {
    let (spec, net, mut cert) = certified("examples/seed.toml", &["simulation.horizon=20"]);
    cert.gamma = cert.gamma.map(|g| g / 100.0);
    cert.kappa /= 100.0;
    assert_violated(&run(&spec, &net, &cert), "kappa, gamma / 100");
}

// The kappa e^{-lambda_hat t} H term carries the bound when the seed starts away from its
// formation: agent 0 displaced by 10 m (tightness 0.20 with the true constants, measured).
// kappa ten times too small, gamma kept, puts the bound at 6.0 m against the 10 m deviation
// at t = 0 (tightness 1.66); with gamma = kappa / margin ten times too small as well, a 2 m
// displacement suffices (bound 1.15 m, tightness 1.74).
#[test]
fn kappa_ten_times_too_small_is_a_violation_of_the_displaced_seed() {
    let (spec, net, cert) = certified(
        "examples/seed.toml",
        &[
            "simulation.horizon=20",
            "simulation.offsets=[{ agent = 0, value = [10.0, 0.0] }]",
        ],
    );
    let sim = run(&spec, &net, &cert);
    let b = sim.eq5.as_ref().expect("bound applies");
    assert_eq!(b.verdict, Eq5Verdict::Holds, "true constants: {b:?}");
    let mut wrong = cert.clone();
    wrong.kappa /= 10.0;
    assert_violated(&run(&spec, &net, &wrong), "kappa / 10, 10 m offset");
}

#[test]
fn kappa_and_gamma_ten_times_too_small_are_a_violation_of_the_displaced_seed() {
    let (spec, net, cert) = certified(
        "examples/seed.toml",
        &[
            "simulation.horizon=20",
            "simulation.offsets=[{ agent = 0, value = [2.0, 0.0] }]",
        ],
    );
    let sim = run(&spec, &net, &cert);
    assert_eq!(
        sim.eq5.as_ref().expect("bound applies").verdict,
        Eq5Verdict::Holds
    );
    let mut wrong = cert.clone();
    wrong.kappa /= 10.0;
    wrong.gamma = wrong.gamma.map(|g| g / 10.0);
    assert_violated(&run(&spec, &net, &wrong), "kappa, gamma / 10, 2 m offset");
}

#[test]
fn a_formation_driven_past_its_limit_violates_the_certified_bound() {
    // The seed certifies uniformly in N; its certificate says nothing about the seed with the
    // delayed gains times 40, which C3 rejects and which the delayed loop destabilises
    // (tests/sim_seed.rs). Evaluated with the seed's constants anyway, the bound must be found
    // violated: the deviation grows past 1 m while the bound stays near gamma W.
    let (_, _, seed_cert) = certified("examples/seed.toml", &["topology.circles=3"]);
    assert!(seed_cert.certified());
    let (spec, net, own) = certified(
        "examples/seed.toml",
        &past_the_limit("topology.circles=3", "simulation.horizon=40"),
    );
    assert!(!own.certified());
    assert_violated(&run(&spec, &net, &seed_cert), "delayed gains x 40");
}

#[test]
fn an_uncertified_run_has_no_allowance_to_hide_behind() {
    // Without C1-C3 nothing damps the integration error: no resolution is claimed, and (5)
    // does not apply.
    let (spec, net, cert) = certified(
        "examples/seed.toml",
        &past_the_limit("topology.circles=1", "simulation.horizon=5"),
    );
    let sim = run(&spec, &net, &cert);
    assert!(sim.eq5.is_err());
    assert_eq!(sim.final_allowance, None);
    assert_eq!(sim.max_allowance, None);
    assert!(sim.render().contains("no integration allowance"));
}

/// A violated bound as `simulate --json` reports it (README: `bound.holds` means "not
/// violated", `bound.verdict` is `violated`, `bound.allowance` is A at `bound.worst`), and the
/// text's wording, on the formation driven past its limit with the seed's constants. (No
/// real spec makes the CLI itself report a violation: its certificate is rigorous, so the
/// violation needs constants that do not belong to the simulated system, as in every test
/// here.)
#[test]
fn a_violation_is_reported_in_json_and_text() {
    let (_, _, seed_cert) = certified("examples/seed.toml", &["topology.circles=1"]);
    let (spec, net, _) = certified(
        "examples/seed.toml",
        &past_the_limit("topology.circles=1", "simulation.horizon=40"),
    );
    let sim = run(&spec, &net, &seed_cert);
    assert_violated(&sim, "delayed gains x 40, one circle");
    let b = sim.eq5.as_ref().unwrap();
    let json = sim.to_json();
    let jb = &json["bound"];
    assert_eq!(jb["holds"], false, "{jb}");
    assert_eq!(jb["verdict"], "violated", "{jb}");
    assert_eq!(jb["allowance"].as_f64(), Some(b.allowance), "{jb}");
    let w = &jb["worst"];
    let worst: Vec<f64> = ["t", "deviation", "bound"]
        .iter()
        .map(|k| w[k].as_f64().unwrap_or(f64::NAN))
        .collect();
    assert_eq!(worst, [b.worst.0, b.worst.1, b.worst.2], "{jb}");
    // The worst point is a resolved violation: deviation - allowance > bound.
    assert!(worst[1] - b.allowance > worst[2], "{jb}");
}
