//! The simulation in parallel: the same bits for any number of threads, at sizes where every
//! parallel loop (stages, delayed reads, error norm, right-hand side, observer) splits into
//! several chunks; an explicit graph renumbered internally in reverse Cuthill-McKee order
//! gives, in the user's numbering, what its natural numbering gives; progress and
//! cancellation reach the caller.

use crate::util::examples::{certified, load, network};
use scalecert::certify::{certify, CertifyOptions};
use scalecert::network::{bandwidth, reverse_cuthill_mckee, Network, Order};
use scalecert::sim::{simulate, ClosedLoop, DdeSystem, ModelOptions, RunError, SimError};
use scalecert::sim::{SimOptions, Simulation, Watch};
use scalecert::spec::{self, Override, Spec};
use std::sync::atomic::AtomicBool;
use std::sync::Mutex;

/// `f` on a pool of `threads` threads.
fn in_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
        .install(f)
}

/// The simulation of `spec` (with a trajectory every `record` seconds) as `simulate --json`
/// prints it, with the trajectory's CSV.
fn run(spec: &Spec, record: f64) -> (String, String) {
    let net = network(spec);
    let cert = certify(spec, &net, &CertifyOptions::from_spec(spec)).expect("certify");
    let mut opts = SimOptions::from_spec(spec);
    opts.record_every = Some(record);
    let sim = simulate(spec, &net, &cert, &opts, None).expect("simulation runs");
    (
        serde_json::to_string(&sim.to_json()).expect("json"),
        sim.trajectory_csv().expect("recorded"),
    )
}

/// A spec from `text` written to a temporary directory (with `files` beside it).
fn parse_in_dir(text: &str, files: &[(&str, String)], sets: &[&str]) -> Spec {
    let dir = tempfile::tempdir().expect("temp dir");
    for (name, body) in files {
        std::fs::write(dir.path().join(name), body).expect("write file");
    }
    let path = dir.path().join("spec.toml");
    std::fs::write(&path, text).expect("write spec");
    let ov: Vec<Override> = sets.iter().map(|s| s.parse().expect("override")).collect();
    let path = path.to_str().expect("utf-8");
    spec::parse(text, path, &ov).unwrap_or_else(|d| panic!("{}", d.render(path, text)))
}

/// examples/ring.toml with `agents` agents and a delay on each of its 2N links from a CSV
/// matrix, all distinct in (0.05, 0.3) s.
fn ring_with_link_delays(agents: usize, horizon: f64) -> Spec {
    let csv = crate::util::examples::ring_link_delays_csv(agents);
    let src = std::fs::read_to_string(crate::util::repo().join("examples/ring.toml"))
        .expect("example")
        .replace(
            "spacing = 0.5",
            "spacing = 0.5\ndelays = { csv = \"tau.csv\" }",
        );
    parse_in_dir(
        &src,
        &[("tau.csv", csv)],
        &[
            &format!("topology.agents={agents}"),
            &format!("simulation.horizon={horizon:?}"),
        ],
    )
}

#[test]
fn every_model_gives_the_same_bits_on_one_two_and_three_threads() {
    // Each case is above one chunk of agents (512) and of components (4096) in every
    // parallel loop: 840 robots (5,040 states); the unicycle's 840 (5,880); 2,100
    // FitzHugh-Nagumo neurons with custom dynamics (the general model, 4,200 states); a ring
    // of 600 with
    // 2,400 link delays (z of 4,800 values read at 2,400 delays); the seed with a coupling
    // box (the box check over all agents at every sample).
    let cases: Vec<(&str, Spec)> = vec![
        (
            "seed, 20 circles",
            load(
                "examples/seed.toml",
                &["topology.circles=20", "simulation.horizon=4.0"],
            ),
        ),
        (
            "unicycle, 20 circles",
            load(
                "examples/seed.toml",
                &[
                    "topology.circles=20",
                    "simulation.horizon=2.0",
                    "agent.model=\"unicycle\"",
                    "agent.hand_offset=0.1",
                ],
            ),
        ),
        (
            "custom dynamics, ring of 2,100",
            load(
                "examples/fhn-ring.toml",
                &["topology.agents=2100", "simulation.horizon=3.0"],
            ),
        ),
        (
            "ring of 600, a delay per link",
            ring_with_link_delays(600, 2.0),
        ),
        (
            "seed, 20 circles, coupling box",
            load(
                "examples/seed.toml",
                &[
                    "topology.circles=20",
                    "simulation.horizon=2.0",
                    "certificate.coupling_box=5.0",
                ],
            ),
        ),
    ];
    for (name, spec) in &cases {
        let one = in_threads(1, || run(spec, 0.25));
        for threads in [2, 3] {
            let other = in_threads(threads, || run(spec, 0.25));
            assert!(
                one.0 == other.0,
                "{name}: JSON differs on {threads} threads"
            );
            assert!(
                one.1 == other.1,
                "{name}: trajectory differs on {threads} threads"
            );
        }
        // Not a vacuous comparison: the run moved and recorded every agent.
        let v: serde_json::Value = serde_json::from_str(&one.0).expect("json");
        let agents = v["agents"].as_u64().expect("agents") as usize;
        assert!(agents > 512, "{name}: {agents} agents");
        assert!(v["rhs_evaluations"].as_u64().expect("count") > 20, "{name}");
        assert!(one.1.lines().count() > 5, "{name}");
    }
}

/// Agent k of a ring of n sits at label(k) in the scrambled numbering: 257 k + 5 mod n
/// (257 is prime to every n used), so ring neighbours are about 257 apart.
fn label(k: usize, n: usize) -> usize {
    (257 * k + 5) % n
}

/// examples/ring.toml as an explicit graph in the scrambled numbering, its disturbance on
/// agent label(0).
fn scrambled_ring(n: usize, horizon: f64) -> Spec {
    let mut edges = Vec::new();
    for k in 0..n {
        for m in [(k + 1) % n, (k + n - 1) % n] {
            edges.push(format!("[{}, {}]", label(k, n), label(m, n)));
        }
    }
    let src = std::fs::read_to_string(crate::util::repo().join("examples/ring.toml"))
        .expect("example")
        .replace(
            "kind = \"ring\"\nagents = 50",
            &format!(
                "kind = \"edges\"\nagents = {n}\nedges = [{}]",
                edges.join(", ")
            ),
        )
        .replace("agent = 0\n", &format!("agent = {}\n", label(0, n)));
    assert!(src.contains("kind = \"edges\""), "the ring example changed");
    parse_in_dir(&src, &[], &[&format!("simulation.horizon={horizon:?}")])
}

fn simulate_recorded(spec: &Spec, net: &Network) -> Simulation {
    let cert = certify(spec, net, &CertifyOptions::from_spec(spec)).expect("certify");
    assert!(cert.certified());
    let mut opts = SimOptions::from_spec(spec);
    opts.record_every = Some(1.0);
    simulate(spec, net, &cert, &opts, None).expect("simulation runs")
}

#[test]
fn a_scrambled_ring_is_renumbered_and_reported_in_the_users_numbering() {
    let n = 700;
    let spec = scrambled_ring(n, 10.0);
    let net = network(&spec);
    // The scrambled graph's neighbours are far apart; the closed loop renumbers it.
    let model = ClosedLoop::new(&spec, &net, &ModelOptions::default())
        .expect("model")
        .in_local_order(&net);
    let order = model.order().expect("an explicit graph is renumbered");
    // Ring neighbours k, k + 1 sit 257 or 700 - 257 = 443 apart.
    assert_eq!(bandwidth(net.graph(), None), 443);
    assert_eq!(bandwidth(net.graph(), Some(order)), 2);
    // The family in its own numbering is left alone.
    let (ring, ring_net, _) = certified(
        "examples/ring.toml",
        &[&format!("topology.agents={n}"), "simulation.horizon=10.0"],
    );
    let family = ClosedLoop::new(&ring, &ring_net, &ModelOptions::default())
        .expect("model")
        .in_local_order(&ring_net);
    assert!(family.order().is_none());

    let a = simulate_recorded(&spec, &net);
    let b = simulate_recorded(&ring, &ring_net);
    // Both runs are the same closed loop up to the numbering, so they agree up to their
    // integration allowances (each run's deviations are the true ones to within its own).
    let tol = a.max_allowance.expect("certified") + b.max_allowance.expect("certified");
    assert!(tol < 1e-4, "allowance {tol}");
    let mut worst = 0.0_f64;
    for k in 0..n {
        let (x, y) = (a.max_deviation[label(k, n)], b.max_deviation[k]);
        worst = worst.max((x - y).abs());
        assert!((x - y).abs() <= tol, "agent {k}: {x} against {y}");
    }
    // Not vacuous: the disturbed agent moved by far more than the tolerance.
    assert!(b.max_deviation[0] > 100.0 * tol, "{}", b.max_deviation[0]);
    let (ta, tb) = (
        a.trajectory.as_ref().expect("recorded"),
        b.trajectory.as_ref().expect("recorded"),
    );
    assert_eq!(ta.times, tb.times);
    for row in 0..ta.times.len() {
        for k in 0..n {
            let (x, y) = (
                ta.deviations[row * n + label(k, n)],
                tb.deviations[row * n + k],
            );
            assert!((x - y).abs() <= tol, "t = {}, agent {k}", ta.times[row]);
        }
    }
    eprintln!("scrambled ring against the family: worst difference {worst:e}, allowance {tol:e}");
}

/// Splitmix64: a fixed stream of test values in [-1, 1).
fn values(seed: u64, count: usize) -> Vec<f64> {
    let mut s = seed;
    (0..count)
        .map(|_| {
            s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        })
        .collect()
}

#[test]
fn a_renumbered_closed_loop_is_the_same_right_hand_side() {
    // The weighted example (30 agents, weights from a CSV matrix, the general model) and a
    // scrambled ring, each under a fixed scrambling permutation and under its reverse
    // Cuthill-McKee order: dy of the renumbered closed loop at the renumbered state is dy
    // of the original at the original state, renumbered. Rows are re-sorted in the new
    // numbering, so a neighbour sum may add its terms in another order: equal to a few
    // ulps of the sum of the terms' sizes, 1e-13 here.
    let weighted = load("examples/weighted.toml", &[]);
    let ring = scrambled_ring(60, 10.0);
    for spec in [&weighted, &ring] {
        let net = network(spec);
        let n = net.agents();
        let model = ClosedLoop::new(spec, &net, &ModelOptions::default()).expect("model");
        let scramble = Order::from_agents((0..n as u32).map(|p| (7 * p + 3) % n as u32).collect());
        for order in [scramble, reverse_cuthill_mckee(net.graph())] {
            let renumbered = model.clone().renumbered(&net, order.clone());
            let dim = model.dim();
            let block = dim / n;
            let width = model.delayed_components().len() / n;
            let y = values(1, dim);
            let z = values(2, width * n);
            let mut dy = vec![0.0; dim];
            model.rhs(0.7, &y, &z, &mut dy);
            let mut dy_r = vec![0.0; dim];
            renumbered.rhs(
                0.7,
                &order.gather(&y, block),
                &order.gather(&z, width),
                &mut dy_r,
            );
            let back = order.scatter(&dy_r, block);
            for (k, (a, b)) in dy.iter().zip(&back).enumerate() {
                assert!(
                    (a - b).abs() <= 1e-13 * (1.0 + a.abs()),
                    "entry {k}: {a} against {b}"
                );
            }
            assert!(
                dy.iter().any(|v| v.abs() > 1e-3),
                "a right-hand side that moves"
            );
            // The deviation of position p is that of agent order.agent[p].
            let (mut e, mut e_r) = (vec![0.0; model.dimension()], vec![0.0; model.dimension()]);
            let y_r = order.gather(&y, block);
            for p in [0, n / 2, n - 1] {
                let i = order.agent[p] as usize;
                model.deviation(0.7, &y, i, &mut e);
                renumbered.deviation(0.7, &y_r, p, &mut e_r);
                assert_eq!(e, e_r);
            }
        }
    }
}

#[test]
fn progress_sees_every_step_and_a_raised_flag_cancels() {
    let (spec, net, cert) = certified("examples/seed.toml", &["simulation.horizon=5.0"]);
    let opts = SimOptions::from_spec(&spec);
    let times = Mutex::new(Vec::new());
    let progress = |t: f64| times.lock().expect("lock").push(t);
    let watch = Watch {
        progress: Some(&progress),
        ..Default::default()
    };
    let sim = simulate(&spec, &net, &cert, &opts, Some(&watch)).expect("runs");
    let times = times.into_inner().expect("lock");
    assert_eq!(times.len(), sim.steps);
    assert!(times.windows(2).all(|w| w[0] < w[1]));
    assert_eq!(times.last().copied(), Some(5.0));

    let flag = AtomicBool::new(true);
    let watch = Watch {
        cancel: Some(&flag),
        ..Default::default()
    };
    match simulate(&spec, &net, &cert, &opts, Some(&watch)) {
        Err(RunError::Integrator(SimError::Cancelled { t })) => assert_eq!(t, 0.0),
        other => panic!("expected a cancellation, got {:?}", other.map(|s| s.steps)),
    }
}
