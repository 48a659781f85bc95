//! `design` on the authors' problem (examples/authors-design.toml: seed formation, q = 2,
//! N_bar = 3, psi = tanh(0.1 x), p = 2, gains in [0, 10], min_margin 1e-6, alphas in
//! [-3, 3]^2), objective coupling: grid, local search, rigorous re-check.

use criterion::{criterion_group, criterion_main, Criterion};
use scalecert::design::design;
use scalecert::network::Network;
use scalecert::spec::{self, DesignObjective};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let src = std::fs::read_to_string("examples/authors-design.toml").expect("example exists");
    let spec = spec::parse(&src, "authors-design.toml", &[]).expect("parses");
    let net = Network::build(&spec.topology).expect("builds");
    let d = design(&spec, &net, Some(DesignObjective::Coupling)).expect("feasible");
    eprintln!(
        "coupling {:.9} at alpha {:?}, {} transforms evaluated, back-off {}",
        d.value, d.transform, d.evaluations, d.backoff
    );
    let mut g = c.benchmark_group("design");
    g.sample_size(10);
    g.bench_function("authors' problem, coupling", |b| {
        b.iter(|| {
            design(black_box(&spec), &net, Some(DesignObjective::Coupling)).expect("feasible")
        })
    });
    for (name, obj) in [
        ("seed, margin", DesignObjective::Margin),
        ("seed, gain", DesignObjective::Gain),
    ] {
        let src = std::fs::read_to_string("examples/seed.toml").expect("example exists");
        let spec = spec::parse(&src, "seed.toml", &[]).expect("parses");
        let net = Network::build(&spec.topology).expect("builds");
        g.bench_function(name, |b| {
            b.iter(|| design(black_box(&spec), &net, Some(obj)).expect("feasible"))
        });
    }
    g.finish();
}

criterion_group!(design_benches, benches);
criterion_main!(design_benches);
