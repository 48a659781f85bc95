//! The bundled examples and fixtures, loaded as the binary loads them.

use super::repo;
use scalecert::certify::{certify, Certificate, CertifyOptions};
use scalecert::network::Network;
use scalecert::sim::{simulate, SimOptions, Simulation};
use scalecert::spec::{self, Override, Spec};

/// The spec at `path` (relative to the repository) with the `--set` overrides `sets`; a spec
/// that does not parse panics with its rendered diagnostics.
pub fn load(path: &str, sets: &[&str]) -> Spec {
    let src = std::fs::read_to_string(repo().join(path)).expect("example exists");
    let ov: Vec<Override> = sets.iter().map(|s| s.parse().expect("override")).collect();
    spec::parse(&src, path, &ov).unwrap_or_else(|d| panic!("{}", d.render(path, &src)))
}

/// The network of `spec`'s topology.
pub fn network(spec: &Spec) -> Network {
    Network::build(&spec.topology).expect("network builds")
}

/// [`load`], its network and its certificate with the spec's own options.
pub fn certified(path: &str, sets: &[&str]) -> (Spec, Network, Certificate) {
    let spec = load(path, sets);
    let net = network(&spec);
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).expect("certify");
    (spec, net, cert)
}

/// The seed's own rtol, at which the tested runs integrate.
pub const SEED_RTOL: f64 = 1e-8;

/// `spec` simulated with its own options at `rtol` (atol = rtol 1e-3, as the spec's).
pub fn simulate_at(spec: &Spec, net: &Network, cert: &Certificate, rtol: f64) -> Simulation {
    let mut opts = SimOptions::from_spec(spec);
    opts.rtol = rtol;
    opts.atol = rtol * 1e-3;
    simulate(spec, net, cert, &opts, None).expect("simulation runs")
}

/// The seed at its rtol 1e-8 and the reference: the same model at a tolerance 10^4 times
/// tighter. DOPRI5's error scales like the tolerance, so the reference's error is ~1e-4 of
/// the tested run's. Computed once per test binary for every module that compares the two.
pub fn seed_simulations() -> &'static (Simulation, Simulation) {
    static RUNS: std::sync::OnceLock<(Simulation, Simulation)> = std::sync::OnceLock::new();
    RUNS.get_or_init(|| {
        let (spec, net, cert) = certified("examples/seed.toml", &[]);
        assert!(cert.certified());
        (
            simulate_at(&spec, &net, &cert, SEED_RTOL),
            simulate_at(&spec, &net, &cert, 1e-12),
        )
    })
}

/// The N x N delay matrix of a ring of `agents` (examples/ring.toml) whose 2N links each have
/// their own delay: link (i, j) gets 0.05 + 0.25 (k + 1) / (2N + 1), k numbering the links
/// row by row, so every delay is distinct and the largest is below 0.3.
pub fn ring_link_delays_csv(agents: usize) -> String {
    let mut csv = String::new();
    let mut k = 0usize;
    for i in 0..agents {
        let row: Vec<String> = (0..agents)
            .map(|j| {
                if j == (i + 1) % agents || j == (i + agents - 1) % agents {
                    k += 1;
                    format!("{}", 0.05 + 0.25 * k as f64 / (2 * agents + 1) as f64)
                } else {
                    "0".to_string()
                }
            })
            .collect();
        csv.push_str(&row.join(","));
        csv.push('\n');
    }
    csv
}
