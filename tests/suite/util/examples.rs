//! The bundled examples and fixtures, loaded as the binary loads them.

use super::repo;
use scalecert::certify::{certify, Certificate, CertifyOptions};
use scalecert::network::Network;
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
