//! Certification speed: the seed formation with a fixed and with the automatic transform,
//! and explicit 10^6-agent grid and ring networks (network build + certificate + per-agent
//! Lemma 1 check).

use criterion::{criterion_group, criterion_main, Criterion};
use scalecert::certify::{certify, CertifyOptions};
use scalecert::network::Network;
use scalecert::spec::{self, Override, TransformChoice};
use std::hint::black_box;

fn load(path: &str, sets: &[&str]) -> spec::Spec {
    let src = std::fs::read_to_string(path).expect("example exists");
    let ov: Vec<Override> = sets.iter().map(|s| s.parse().expect("override")).collect();
    spec::parse(&src, path, &ov).expect("example parses")
}

fn seed(c: &mut Criterion) {
    let spec = load("examples/seed.toml", &[]);
    let net = Network::build(&spec.topology).expect("builds");
    let mut auto = CertifyOptions::from_spec(&spec);
    auto.transform = TransformChoice::Auto;
    let best = certify(&spec, &net, &auto).expect("certifies").transform;
    let mut fixed = auto.clone();
    fixed.transform = TransformChoice::Fixed(best);
    c.bench_function("certify seed (220 agents), fixed transform", |b| {
        b.iter(|| certify(black_box(&spec), &net, &fixed).expect("certifies"))
    });
    c.bench_function("certify seed (220 agents), auto transform", |b| {
        b.iter(|| certify(black_box(&spec), &net, &auto).expect("certifies"))
    });
}

fn million(c: &mut Criterion) {
    let mut g = c.benchmark_group("explicit 10^6 agents");
    g.sample_size(10);
    for (name, sets) in [
        (
            "grid 1000 x 1000",
            vec!["topology.rows=1000", "topology.cols=1000"],
        ),
        ("ring 10^6", vec![]),
    ] {
        let spec = if sets.is_empty() {
            load("examples/ring.toml", &["topology.agents=1000000"])
        } else {
            load("examples/grid.toml", &sets)
        };
        let mut opts = CertifyOptions::from_spec(&spec);
        opts.transform = TransformChoice::Fixed(vec![-0.6, -1.5]);
        g.bench_function(format!("{name}: build + certify"), |b| {
            b.iter(|| {
                let net = Network::build(black_box(&spec.topology)).expect("builds");
                certify(&spec, &net, &opts).expect("certifies")
            })
        });
    }
    g.finish();
}

criterion_group!(benches, seed, million);
criterion_main!(benches);
