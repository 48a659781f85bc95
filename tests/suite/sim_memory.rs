//! The integrator keeps only the history window [t - tau_max, t]: the history's peak size
//! does not grow with the horizon. (The note reports the 10^5-agent figure measured with the
//! release binary; this test uses a 2,000-agent ring to stay fast in debug builds.)

use scalecert::certify::{certify, CertifyOptions};
use scalecert::network::Network;
use scalecert::sim::{simulate, SimOptions};
use scalecert::spec::{self, Override};

fn history_bytes(horizon: f64) -> (usize, usize) {
    let src = std::fs::read_to_string("examples/ring.toml").unwrap();
    let ov: Vec<Override> = [
        "topology.agents=2000".to_string(),
        format!("simulation.horizon={horizon:?}"),
    ]
    .iter()
    .map(|s| s.parse().unwrap())
    .collect();
    let spec = spec::parse(&src, "ring.toml", &ov).unwrap();
    let net = Network::build(&spec.topology).unwrap();
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).unwrap();
    let sim = simulate(&spec, &net, &cert, &SimOptions::from_spec(&spec), None).unwrap();
    (sim.history_peak_bytes, sim.steps)
}

#[test]
fn history_memory_does_not_grow_with_the_horizon() {
    let (short, steps_short) = history_bytes(40.0);
    let (long, steps_long) = history_bytes(400.0);
    assert!(
        steps_long > steps_short + 50,
        "{steps_short} vs {steps_long} steps"
    );
    assert!(long <= short, "history grew from {short} to {long} bytes");
    // The window holds a handful of steps of 2,000 agents x 2 delayed components x 5
    // dense-output coefficients x 8 bytes = 160 kB each.
    assert!(short < 40 * 160_000, "{short} bytes");
}

/// A ring of `agents` (examples/ring.toml) whose 2N links each have their own delay, from a
/// CSV matrix: link (i, j) gets 0.05 + 0.25 (k + 1) / (2N + 1), k numbering the links row by
/// row, so every delay is distinct and the largest is below 0.3.
fn link_delay_history_bytes(agents: usize, horizon: f64) -> (usize, usize, f64) {
    let dir = tempfile::tempdir().expect("temp dir");
    let csv = crate::util::examples::ring_link_delays_csv(agents);
    std::fs::write(dir.path().join("tau.csv"), csv).expect("write csv");
    let src = std::fs::read_to_string("examples/ring.toml")
        .unwrap()
        .replace(
            "spacing = 0.5",
            "spacing = 0.5\ndelays = { csv = \"tau.csv\" }",
        );
    let path = dir.path().join("ring.toml");
    std::fs::write(&path, &src).expect("write spec");
    let ov: Vec<Override> = [
        format!("topology.agents={agents}"),
        format!("simulation.horizon={horizon:?}"),
    ]
    .iter()
    .map(|s| s.parse().unwrap())
    .collect();
    let spec = spec::parse(&src, path.to_str().unwrap(), &ov).unwrap();
    let net = Network::build(&spec.topology).unwrap();
    assert_eq!(
        net.delays().expect("link delays").distinct.len(),
        2 * agents
    );
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).unwrap();
    let sim = simulate(&spec, &net, &cert, &SimOptions::from_spec(&spec), None).unwrap();
    (sim.history_peak_bytes, sim.steps, spec.tau_max())
}

#[test]
fn link_delay_history_is_bounded_by_the_largest_window() {
    let agents = 200;
    let (short, steps_short, tau_max) = link_delay_history_bytes(agents, 40.0);
    let (long, steps_long, _) = link_delay_history_bytes(agents, 400.0);
    assert!(
        steps_long > steps_short + 50,
        "{steps_short} vs {steps_long} steps"
    );
    assert!(long <= short, "history grew from {short} to {long} bytes");
    assert!(tau_max < 0.3, "{tau_max}");
    // One history for all delays, covering the largest window only: a handful of steps of
    // 200 agents x 2 delayed components x 5 dense-output coefficients x 8 bytes = 16 kB each
    // (the window of tau_max < 0.3 s is spanned by a few steps; 400 distinct delays do not
    // multiply it).
    assert!(short < 40 * 16_000, "{short} bytes");
}
