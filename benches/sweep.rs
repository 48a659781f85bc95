//! `sweep` across the sizes of a family: the platoon (examples/platoon.toml, a path where every
//! vehicle hears the leader, n = 1) over 2..=200 vehicles, the target (< 10 s on two
//! cores), the whole command's work: certificate, 199 simulations in parallel, both rules;
//! and the seed formation over 1..=100 circles (target < 90 s on two cores).

use criterion::{criterion_group, criterion_main, Criterion};
use scalecert::certify::{certify, CertifyOptions};
use scalecert::network::Network;
use scalecert::sim::{sweep, SimOptions};
use scalecert::spec;
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let src = std::fs::read_to_string("examples/platoon.toml").expect("example exists");
    let spec = spec::parse(&src, "platoon.toml", &[]).expect("example parses");
    let opts = SimOptions::from_spec(&spec);
    let sizes: Vec<usize> = (2..=200).collect();
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10);
    g.bench_function("platoon, agents 2..=200, certificate included", |b| {
        b.iter(|| {
            let net = Network::build(&spec.topology).expect("builds");
            let cert = certify(black_box(&spec), &net, &CertifyOptions::from_spec(&spec))
                .expect("certifies");
            sweep(&spec, &cert, &sizes, &opts, &|| {}).expect("sweeps")
        })
    });
    // The seed family over 1..=100 circles: 686,800 robot-simulations, the whole command's
    // work as above.
    let src = std::fs::read_to_string("examples/seed.toml").expect("example exists");
    let seed = spec::parse(&src, "seed.toml", &[]).expect("example parses");
    let opts = SimOptions::from_spec(&seed);
    let circles: Vec<usize> = (1..=100).collect();
    g.bench_function("seed, circles 1..=100, certificate included", |b| {
        b.iter(|| {
            let net = Network::build(&seed.topology).expect("builds");
            let cert = certify(black_box(&seed), &net, &CertifyOptions::from_spec(&seed))
                .expect("certifies");
            sweep(&seed, &cert, &circles, &opts, &|| {}).expect("sweeps")
        })
    });
    g.finish();
}

criterion_group!(sweep_benches, benches);
criterion_main!(sweep_benches);
