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
