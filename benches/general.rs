//! General networks (spec version 2) at scale: certifying 10^4 agents on an explicit weighted
//! graph (hand-position robots with the seed's protocol, and custom Hopfield neurons around
//! their verified equilibrium), and simulating 1,000 Hopfield neurons coupled by a dense
//! weight matrix (10^6 weighted links) over 40 s.
//!
//! The specs are written here as TOML (and, for the dense matrix, a CSV file in a temporary
//! directory), from a seeded generator, so every run measures the same networks. Set
//! `SCALECERT_BENCH_SPECS=DIR` to keep the files in DIR (to run the binary on them, e.g.
//! under `/usr/bin/time -v` for the peak memory).
//!
//! Measured (two cores, release): the weighted formation builds and certifies in 0.43 s
//! (criterion median). The other two miss their targets, and not in the simulation model:
//! certifying the 10^4 Hopfield neurons spends most of its time in faer's sparse LU of the
//! equilibrium's Newton steps (the random third link of every neuron makes the factors fill
//! in; 35 s for `scalecert certify` on the spec), and the dense network's Krawczyk test forms
//! Y J(X) with a dense Y, m nnz(J) = 10^9 interval products (about 93% of `scalecert simulate`'s
//! 186 s; the right-hand side is 1.5%, about 1.6 ms per evaluation over the 10^6 links).
//! `simulate` computes the equilibrium again when it builds the closed loop, so one sample of
//! the simulation bench takes minutes.

use criterion::{criterion_group, criterion_main, Criterion};
use scalecert::certify::{certify, CertifyOptions};
use scalecert::network::Network;
use scalecert::sim::{simulate, SimOptions};
use scalecert::spec::{self, Spec};
use std::fmt::Write as _;
use std::hint::black_box;
use std::path::{Path, PathBuf};

/// splitmix64: the same numbers on every run and platform.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi), rounded to two decimals (the weights are written as decimals).
    fn weight(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        ((lo + (hi - lo) * u) * 100.0).round() / 100.0
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

/// Where the generated specs go: `SCALECERT_BENCH_SPECS`, or a temporary directory kept
/// alive by the returned guard.
fn spec_dir() -> (PathBuf, Option<tempfile::TempDir>) {
    match std::env::var_os("SCALECERT_BENCH_SPECS") {
        Some(d) => {
            let d = PathBuf::from(d);
            std::fs::create_dir_all(&d).expect("spec directory");
            (d, None)
        }
        None => {
            let t = tempfile::tempdir().expect("temporary directory");
            (t.path().to_path_buf(), Some(t))
        }
    }
}

fn write_and_parse(dir: &Path, name: &str, text: &str) -> Spec {
    let path = dir.join(name);
    std::fs::write(&path, text).expect("spec written");
    let origin = path.to_str().expect("a UTF-8 path");
    spec::parse(text, origin, &[]).unwrap_or_else(|d| panic!("{}", d.render(origin, text)))
}

/// `agents` agents on a cycle, each hearing its two cycle neighbours and one other agent, with
/// weights uniform in [0.4, 1]: `edges = [...]` and `weights = [...]` lines.
fn sparse_edges(agents: usize, rng: &mut Rng) -> String {
    let (mut edges, mut weights) = (String::from("edges = ["), String::from("weights = ["));
    for i in 0..agents {
        let before = (i + agents - 1) % agents;
        let after = (i + 1) % agents;
        let other = loop {
            let j = rng.below(agents);
            if j != i && j != before && j != after {
                break j;
            }
        };
        for j in [before, after, other] {
            write!(edges, "[{i}, {j}], ").unwrap();
            write!(weights, "{}, ", rng.weight(0.4, 1.0)).unwrap();
        }
    }
    edges.push_str("]\n");
    weights.push_str("]\n");
    edges + &weights
}

/// 10^4 hand-position robots, in-degree 3, the seed's gains and coupling.
fn weighted_formation(dir: &Path) -> Spec {
    let agents = 10_000;
    let text = format!(
        r#"name = "Weighted formation, 10^4 robots, in-degree 3"
dimension = 2

[topology]
kind = "edges"
agents = {agents}
{}
[protocol]
layers = 2
delay = 0.33
leader_gains  = [1.4342, 1.536, 0.4937]
delayed_gains = [0.321, 0.436, 0.213]
coupling = "tanh(0.1*x)"
"#,
        sparse_edges(agents, &mut Rng(1))
    );
    write_and_parse(dir, "weighted-10k.toml", &text)
}

/// 10^4 Hopfield neurons x' = -c x + sum_j w_ij tanh(x_j(t - tau)) + u, in-degree 3 with
/// weights in [0.4, 1] (row sums below 3 < c = 4), around their verified equilibrium.
fn hopfield_sparse(dir: &Path) -> Spec {
    let agents = 10_000;
    let text = format!(
        r#"name = "Hopfield network, 10^4 neurons, in-degree 3"
dimension = 1

[topology]
kind = "edges"
agents = {agents}
leader = "none"
{}
[agent]
model = "custom"
dynamics = ["-c*x1 + u"]
parameters = {{ c = 4.0, u = 0.5 }}
desired = "equilibrium"

[protocol]
layers = 0
delay = 0.2
leader_gains = [0.0]
delayed_gains = [1.0]
coupling = "tanh(x)"
coupling_form = "neighbour"

[certificate]
norm = "inf"
"#,
        sparse_edges(agents, &mut Rng(2))
    );
    write_and_parse(dir, "hopfield-10k.toml", &text)
}

/// 1,000 Hopfield neurons, every pair connected: w_ij uniform in [-1, 1] / N (two decimals of
/// the uniform number, then divided by N as a decimal), so every row sum of |w| is below
/// (N - 1)/N < 1 = c; u = 0.5, one neuron disturbed, 40 s.
fn hopfield_dense(dir: &Path) -> Spec {
    let agents = 1000;
    let mut rng = Rng(3);
    let mut csv = String::with_capacity(agents * agents * 9);
    for i in 0..agents {
        for j in 0..agents {
            if j > 0 {
                csv.push(',');
            }
            if i == j {
                csv.push('0');
            } else {
                // w in [-1, 1] with two decimals, over N = 1000: three more decimals.
                let w = rng.weight(-1.0, 1.0);
                write!(csv, "{:.5}", w / agents as f64).unwrap();
            }
        }
        csv.push('\n');
    }
    std::fs::write(dir.join("dense-w.csv"), csv).expect("CSV written");
    let text = format!(
        r#"name = "Hopfield network, 1000 neurons, dense weights"
dimension = 1

[topology]
kind = "edges"
agents = {agents}
leader = "none"
weights = {{ csv = "dense-w.csv" }}

[agent]
model = "custom"
dynamics = ["-c*x1 + u"]
parameters = {{ c = 1.0, u = 0.5 }}
desired = "equilibrium"

[protocol]
layers = 0
delay = 0.2
leader_gains = [0.0]
delayed_gains = [1.0]
coupling = "tanh(x)"
coupling_form = "neighbour"

[[disturbance]]
agent = 0
residual = ["2*sin(2*t)*exp(-0.2*t)"]

[certificate]
norm = "inf"

[simulation]
horizon = 40.0
"#
    );
    write_and_parse(dir, "hopfield-dense-1000.toml", &text)
}

fn certify_10k(c: &mut Criterion) {
    let (dir, _guard) = spec_dir();
    let mut g = c.benchmark_group("general certify 10^4 agents");
    g.sample_size(10);
    for (name, spec) in [
        ("weighted hand-position, q = 2", weighted_formation(&dir)),
        ("custom Hopfield, equilibrium", hopfield_sparse(&dir)),
    ] {
        let opts = CertifyOptions::from_spec(&spec);
        let net = Network::build(&spec.topology).expect("builds");
        let cert = certify(&spec, &net, &opts).expect("certifies");
        eprintln!("{name}: certified {}", cert.certified());
        g.bench_function(format!("{name}: build + certify"), |b| {
            b.iter(|| {
                let net = Network::build(black_box(&spec.topology)).expect("builds");
                certify(&spec, &net, &opts).expect("certifies")
            })
        });
    }
    g.finish();
}

fn simulate_dense(c: &mut Criterion) {
    let (dir, _guard) = spec_dir();
    let spec = hopfield_dense(&dir);
    let net = Network::build(&spec.topology).expect("builds");
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).expect("certifies");
    let opts = SimOptions::from_spec(&spec);
    let s = simulate(&spec, &net, &cert, &opts, None).expect("runs");
    eprintln!(
        "dense 1000 neurons: certified {}, {} steps, {} rejected, {} rhs evaluations",
        cert.certified(),
        s.steps,
        s.rejected_steps,
        s.rhs_evaluations
    );
    let mut g = c.benchmark_group("general simulate");
    g.sample_size(10);
    g.bench_function("1000 Hopfield neurons, dense weights, horizon 40", |b| {
        b.iter(|| simulate(black_box(&spec), &net, &cert, &opts, None).expect("runs"))
    });
    g.finish();
}

criterion_group!(benches, certify_10k, simulate_dense);
criterion_main!(benches);
