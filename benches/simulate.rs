//! Simulation speed: the seed family at 20, 29, 100 and 224 circles (840, 1,740, 20,200 and
//! 100,800 robots), a ring of 10^6 agents, the sweep over 1..=30 circles, and a ring whose links each
//! have their own delay. Each case prints its steps and right-hand-side evaluations, so the
//! cost per robot and evaluation is the median over robots x evaluations.

use criterion::{criterion_group, criterion_main, Criterion};
use scalecert::certify::{certify, CertifyOptions};
use scalecert::network::Network;
use scalecert::sim::{simulate, sweep, SimOptions};
use scalecert::spec::{self, Override};
use std::hint::black_box;

fn load(path: &str, sets: &[&str]) -> spec::Spec {
    let src = std::fs::read_to_string(path).expect("example exists");
    let ov: Vec<Override> = sets.iter().map(|s| s.parse().expect("override")).collect();
    spec::parse(&src, path, &ov).expect("example parses")
}

/// Benchmarks one simulation of `spec` (certified first), named `name`.
fn case(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    spec: &spec::Spec,
) {
    let net = Network::build(&spec.topology).expect("builds");
    let cert = certify(spec, &net, &CertifyOptions::from_spec(spec)).expect("certifies");
    let opts = SimOptions::from_spec(spec);
    let mut told = false;
    g.bench_function(name, |b| {
        // Once, and only when the filter selects this case.
        if !told {
            let s = simulate(spec, &net, &cert, &opts, None).expect("runs");
            eprintln!(
                "{name}: {} agents, {} steps, {} rejected, {} rhs evaluations, {} robot-evaluations, history peak {} bytes",
                s.agents,
                s.steps,
                s.rejected_steps,
                s.rhs_evaluations,
                s.agents * s.rhs_evaluations,
                s.history_peak_bytes
            );
            told = true;
        }
        b.iter(|| simulate(black_box(spec), &net, &cert, &opts, None).expect("runs"))
    });
}

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("simulate");
    g.sample_size(10);
    for k in [20usize, 29, 100, 224] {
        let spec = load("examples/seed.toml", &[&format!("topology.circles={k}")]);
        case(
            &mut g,
            &format!("{k} circles, horizon 80, rtol 1e-8"),
            &spec,
        );
    }
    let spec = load("examples/seed.toml", &[]);
    let net = Network::build(&spec.topology).expect("builds");
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).expect("certifies");
    let opts = SimOptions::from_spec(&spec);
    let ks: Vec<usize> = (1..=30).collect();
    g.bench_function("sweep 1..=30 circles", |b| {
        b.iter(|| sweep(black_box(&spec), &cert, &ks, &opts, &|| {}).expect("runs"))
    });
    g.finish();
}

/// A ring of 10^6 agents (examples/ring.toml, the seed's protocol), over 80 s: about a
/// minute per run, so the group runs only the 10 samples criterion requires.
fn million(c: &mut Criterion) {
    let mut g = c.benchmark_group("simulate 10^6");
    g.sample_size(10);
    g.warm_up_time(std::time::Duration::from_secs(1));
    let spec = load("examples/ring.toml", &["topology.agents=1000000"]);
    case(&mut g, "ring of 10^6, horizon 80, rtol 1e-8", &spec);
    g.finish();
}

/// A ring of 1,000 agents (examples/ring.toml) whose 2,000 links each have their own delay
/// (0.05 + 0.25 k / 2001 for link k, row by row, from a CSV matrix), over 40 s.
fn link_delays(c: &mut Criterion) {
    let agents = 1000;
    let dir = tempfile::tempdir().expect("temp dir");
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
    std::fs::write(dir.path().join("tau.csv"), csv).expect("write csv");
    let src = std::fs::read_to_string("examples/ring.toml")
        .expect("example exists")
        .replace(
            "spacing = 0.5",
            "spacing = 0.5\ndelays = { csv = \"tau.csv\" }",
        );
    let path = dir.path().join("ring.toml");
    std::fs::write(&path, &src).expect("write spec");
    let ov: Vec<Override> = ["topology.agents=1000", "simulation.horizon=40"]
        .iter()
        .map(|s| s.parse().expect("override"))
        .collect();
    let spec = spec::parse(&src, path.to_str().expect("utf-8"), &ov).expect("parses");
    let net = Network::build(&spec.topology).expect("builds");
    let distinct = net.delays().expect("link delays").distinct.len();
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).expect("certifies");
    let opts = SimOptions::from_spec(&spec);
    let s = simulate(&spec, &net, &cert, &opts, None).expect("runs");
    eprintln!(
        "ring of {agents} with {distinct} distinct link delays: {} steps, {} rejected, {} rhs evaluations, history peak {} bytes",
        s.steps, s.rejected_steps, s.rhs_evaluations, s.history_peak_bytes
    );
    let mut g = c.benchmark_group("link delays");
    g.sample_size(10);
    g.bench_function("ring of 1000, 2000 distinct delays, horizon 40", |b| {
        b.iter(|| simulate(black_box(&spec), &net, &cert, &opts, None).expect("runs"))
    });
    g.finish();
}

criterion_group!(simulate_benches, benches, million, link_delays);
criterion_main!(simulate_benches);
