//! Simulation speed: the seed run, 30 circles, and the sweep over 1..=30 circles.

use criterion::{criterion_group, criterion_main, Criterion};
use scalecert::certify::{certify, CertifyOptions};
use scalecert::network::Network;
use scalecert::sim::{simulate, sweep, SimOptions};
use scalecert::spec::{self, Override};
use std::hint::black_box;

fn load(sets: &[&str]) -> spec::Spec {
    let src = std::fs::read_to_string("examples/seed.toml").expect("example exists");
    let ov: Vec<Override> = sets.iter().map(|s| s.parse().expect("override")).collect();
    spec::parse(&src, "seed.toml", &ov).expect("example parses")
}

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("simulate");
    g.sample_size(10);
    for k in [10usize, 30] {
        let spec = load(&[&format!("topology.circles={k}")]);
        let net = Network::build(&spec.topology).expect("builds");
        let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).expect("certifies");
        let opts = SimOptions::from_spec(&spec);
        let s = simulate(&spec, &net, &cert, &opts, None).expect("runs");
        eprintln!(
            "{k} circles ({} robots): {} steps, {} rejected, {} rhs evaluations",
            s.agents, s.steps, s.rejected_steps, s.rhs_evaluations
        );
        g.bench_function(format!("{k} circles, horizon 80, rtol 1e-8"), |b| {
            b.iter(|| simulate(black_box(&spec), &net, &cert, &opts, None).expect("runs"))
        });
    }
    let spec = load(&[]);
    let net = Network::build(&spec.topology).expect("builds");
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).expect("certifies");
    let opts = SimOptions::from_spec(&spec);
    let ks: Vec<usize> = (1..=30).collect();
    g.bench_function("sweep 1..=30 circles", |b| {
        b.iter(|| sweep(black_box(&spec), &cert, &ks, &opts, &|| {}).expect("runs"))
    });
    g.finish();
}

criterion_group!(simulate_benches, benches);
criterion_main!(simulate_benches);
