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
