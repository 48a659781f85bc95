//! The four general-network examples (spec version 2: custom agents, weights, the neighbour
//! coupling form, the equilibrium as the desired solution) through the real binary, against
//! independent fixed-step references written here from DESIGN.md's model ("The model" and
//! "General networks: spec version 2 additions"), not from the library's model, integrator or
//! equilibrium solver: `simulate --json`'s per-agent `max_deviation` agrees with them to 1e-5
//! relative on every agent whose deviation exceeds 1e-4 (the acceptance of the issue).
//!
//! # The closed loops, in deviations e_i = x_i - x_i*
//!
//! * `hopfield-chain.toml`, `hopfield-chain-growing.toml` (n = 1, q = 0, neighbour form,
//!   no leader, a_0 = b_0 = 0, c_0 = 1): neuron i hears i - 1 and i - 2 with w = 15, and
//!   x_i' = -c x_i + sum_j w_ij tanh(x_j(t - tau)) + u + d_i. The equilibrium solves
//!   c x_i* = u + sum_j w_ij tanh(x_j*); the chain is lower triangular, so the test computes
//!   x* by forward substitution, neuron by neuron, and in deviations
//!   e_i' = -c e_i + sum_j w_ij (tanh(x_j* + e_j(t - tau)) - tanh(x_j*)) + d_i.
//! * `fhn-ring.toml` (n = 2, q = 0, difference form, every agent hearing the leader):
//!   f(v, w) = (v - v^3/3 - w + I, eps (v + a - b w)), the ring's agent i hearing i -+ 1, and
//!   e_i' = f(x* + e_i) - f(x*) - a_0 e_i + c_0 sum_j tanh(e_j - e_i)(t - tau) + d_i,
//!   componentwise tanh. Every agent rests at the same x*, FitzHugh-Nagumo's one equilibrium:
//!   w = (v + a)/b and v - v^3/3 - (v + a)/b + I = 0, solved by Newton on the cubic.
//! * `weighted.toml` (hand-position, n = 2, q = 2, the seed's gains and tanh(0.1 x)), the
//!   weights read here from `examples/weighted-w.csv`:
//!   e_i' = -a_0 e_i + c_0 S_i(t - tau) + r_{i,1} + d_i,
//!   r_{i,1}' = -a_1 e_i + c_1 S_i(t - tau) + r_{i,2},
//!   r_{i,2}' = -a_2 e_i + c_2 S_i(t - tau), S_i = sum_j w_ij tanh(0.1 (e_j - e_i)).
//!
//! History: every agent at x_i* (no offsets in these specs) and every layer at zero, so
//! e = r = 0 for s <= 0; the disturbances act from t = 0 (for the weighted formation the
//! polynomial part makes e_0' jump there).
//!
//! # The reference
//!
//! Classical RK4 with h = tau / m, as `platoon.rs`: the delayed state at a step's start and end
//! is a stored grid value, exactly, and at its midpoint the cubic Hermite interpolant of that
//! past step (error h^4/384 max |e''''|, RK4's order kept). The grid is aligned with the
//! breakpoints t = k tau, so every step lies within one smooth piece. The sup over t of
//! |e_i(t)|_2 is taken on the same Hermite interpolant of every step: |p(s)|_2^2 sampled at
//! s = 0, 1/8, ..., 1 and refined by golden section around the best sample, so a peak between
//! steps is located to the interpolant's O(h^4), not the grid's O(h^2).
//!
//! The reference's own error is measured, not assumed: the order test halves h twice and
//! finds the differences of the maxima shrinking by ratios near 16, and every comparison runs
//! the reference at h and h/2 and asserts the Richardson estimate 16/15 |M_h - M_{h/2}| of the
//! coarse run's error below 1e-7 relative on each compared agent, a hundred times below the
//! tolerance.

mod loops;
mod rk4;

use crate::util::cli;
use loops::{Fhn, Hopfield, Loop, Weighted};
use rk4::reference;

/// Agents whose sup deviation the comparison covers: the issue asks for 1e-5 relative on
/// deviations above 1e-4 (below it a relative comparison says more about rtol's absolute
/// floor than about the model).
const FLOOR: f64 = 1e-4;
/// The acceptance tolerance, relative.
const TOL: f64 = 1e-5;
/// What the reference's own error must stay below, relative, on every compared agent.
const BUDGET: f64 = 1e-7;

/// `scalecert simulate PATH --json` (exit `code`): max_deviation and, when the spec asks for
/// one, equilibrium.x.
fn simulated(path: &str, sets: &[&str], code: i32) -> (Vec<f64>, Option<Vec<f64>>) {
    let mut args = vec!["simulate", path, "--json"];
    for s in sets {
        args.extend(["--set", s]);
    }
    let (out, _) = cli::run(&args, code);
    let v: serde_json::Value = serde_json::from_str(&out).expect("one JSON object");
    let max = numbers(&v["max_deviation"]);
    let x = v.get("equilibrium").map(|e| numbers(&e["x"]));
    (max, x)
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The reference at h = tau/m, its error on every agent above [`FLOOR`] estimated against
/// h/2 (16/15 of the difference, Richardson at the order measured in
/// [`general_references_converge_at_fourth_order`]) and asserted below [`BUDGET`] relative.
fn reference_within(l: &dyn Loop, m: usize, name: &str) -> Vec<f64> {
    let coarse = reference(l, m);
    let fine = reference(l, 2 * m);
    let mut worst = 0.0_f64;
    for i in 0..coarse.len() {
        if fine[i] > FLOOR {
            let error = 16.0 / 15.0 * relative(coarse[i], fine[i]);
            worst = worst.max(error);
            assert!(
                error < BUDGET,
                "{name}, agent {i}: reference at h = tau/{m} off by {error:e} relative, {BUDGET:e} wanted"
            );
        }
    }
    crate::util::report_count(
        name,
        format!("{worst:.1e}"),
        "worst estimated reference error (relative)",
    );
    coarse
}

/// Asserts `sim` agrees with `want` to [`TOL`] relative on every agent above [`FLOOR`];
/// returns the worst relative difference and how many agents were compared.
fn agree(name: &str, sim: &[f64], want: &[f64]) -> (f64, usize) {
    assert_eq!(sim.len(), want.len(), "{name}: one maximum per agent");
    let mut worst = 0.0_f64;
    let mut compared = 0;
    for i in 0..want.len() {
        if want[i] > FLOOR {
            compared += 1;
            let rel = relative(sim[i], want[i]);
            worst = worst.max(rel);
            assert!(
                rel < TOL,
                "{name}, agent {i}: simulated {:e}, reference {:e} (relative {rel:e})",
                sim[i],
                want[i]
            );
        }
    }
    crate::util::report_count(
        name,
        format!("{worst:.1e}"),
        &format!("worst relative difference, simulate against the reference, over {compared} agents above {FLOOR:e}"),
    );
    (worst, compared)
}

/// The four examples with the step m of the comparison (h = tau/m = 0.01 s for each) and the
/// exit code of `simulate` (1 for the growing chain, which is not certified).
fn examples() -> Vec<(&'static str, Box<dyn Loop>, usize, i32)> {
    vec![
        (
            "examples/hopfield-chain.toml",
            Box::new(Hopfield::certified()) as Box<dyn Loop>,
            80,
            0,
        ),
        (
            "examples/hopfield-chain-growing.toml",
            Box::new(Hopfield::growing()),
            80,
            1,
        ),
        ("examples/fhn-ring.toml", Box::new(Fhn::new()), 10, 0),
        ("examples/weighted.toml", Box::new(Weighted::new()), 33, 0),
    ]
}

/// The test's closed loops are the example files' (parameters, graphs, disturbances bit for
/// bit), and the test's equilibria are scalecert's `equilibrium.x` to 1e-14 (absolute, the
/// values are of order 1): forward substitution down the chain and Newton on FitzHugh-Nagumo's
/// cubic against the library's Newton + Krawczyk on the whole network.
#[test]
fn general_references_describe_the_examples_and_their_equilibria() {
    Hopfield::certified().matches("examples/hopfield-chain.toml");
    Hopfield::growing().matches("examples/hopfield-chain-growing.toml");
    Fhn::new().matches("examples/fhn-ring.toml");
    Weighted::new().matches("examples/weighted.toml");
    let close = |path: &str, got: &[f64], want: &[f64]| {
        assert_eq!(got.len(), want.len(), "{path}: x* length");
        for (k, (g, w)) in got.iter().zip(want).enumerate() {
            assert!(
                (g - w).abs() < 1e-14,
                "{path}: x*[{k}] = {g:e}, the test has {w:e}"
            );
        }
    };
    for (path, h) in [
        ("examples/hopfield-chain.toml", Hopfield::certified()),
        ("examples/hopfield-chain-growing.toml", Hopfield::growing()),
    ] {
        let code = if h.u == 0.0 { 1 } else { 0 };
        let (_, x) = simulated(path, &[], code);
        close(path, &x.expect("an equilibrium"), &h.x_star);
    }
    let f = Fhn::new();
    let (_, x) = simulated("examples/fhn-ring.toml", &[], 0);
    close(
        "examples/fhn-ring.toml",
        &x.expect("an equilibrium"),
        &f.x_star.repeat(f.agents),
    );
    // The certified chain's x* is not trivial: it rises from u/c down the chain.
    let h = Hopfield::certified();
    assert!(
        h.x_star[0] == 0.5 / 32.0 && h.x_star[49] > 0.1,
        "{:?}",
        h.x_star
    );
}

/// RK4's order, measured on every example: the maxima at h, h/2, h/4 differ by ratios near
/// 2^4 = 16 on each agent above the floor whose differences are above rounding. A delayed
/// state read one step off, or a midpoint stage missing the delayed state, would drop to order
/// 1 or 2 (ratios 2 or 4). The weighted formation runs to 79.2 s = 240 tau, a whole number of
/// steps for every h.
#[test]
fn general_references_converge_at_fourth_order() {
    let weighted = Weighted {
        horizon: 79.2,
        ..Weighted::new()
    };
    let cases: Vec<(&str, Box<dyn Loop>, usize)> = vec![
        ("hopfield", Box::new(Hopfield::certified()), 4),
        ("hopfield growing", Box::new(Hopfield::growing()), 4),
        ("fhn", Box::new(Fhn::new()), 2),
        ("weighted", Box::new(weighted), 11),
    ];
    for (name, l, m) in cases {
        let [a, b, c] = [m, 2 * m, 4 * m].map(|m| reference(l.as_ref(), m));
        let mut ratios = Vec::new();
        for i in 0..a.len() {
            // Differences near rounding (1e-13 of the value) carry no order.
            if c[i] > FLOOR && (b[i] - c[i]).abs() > 1e-11 * c[i] {
                let ratio = (a[i] - b[i]) / (b[i] - c[i]);
                ratios.push(ratio);
                assert!(
                    (8.0..=32.0).contains(&ratio),
                    "{name}, agent {i}: error ratio {ratio} between halvings of h, 16 expected"
                );
            }
        }
        assert!(ratios.len() >= 3, "{name}: only {} ratios", ratios.len());
        let (lo, hi) = ratios
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(lo, hi), &r| {
                (lo.min(r), hi.max(r))
            });
        crate::util::report_count(
            name,
            format!("{lo:.1}..{hi:.1}"),
            &format!("error ratios over {} agents (16 for order 4)", ratios.len()),
        );
    }
}

/// `simulate --json`'s max_deviation against the reference at h = 0.01 s (error asserted
/// below 1e-7 relative), to 1e-5 relative on every agent above 1e-4, on all four examples.
#[test]
fn general_simulations_match_the_references() {
    for (path, l, m, code) in examples() {
        let want = reference_within(l.as_ref(), m, path);
        let (sim, _) = simulated(path, &[], code);
        let (_, compared) = agree(path, &sim, &want);
        assert!(
            compared >= 5,
            "{path}: only {compared} agents above {FLOOR:e}"
        );
    }
}

/// The comparison can fail: each example's reference with a delay 10% short (0.18 s for the
/// chains, 0.09 s for the ring, 0.30 s for the formation; h = tau/m unchanged in size) is far
/// from the simulation of the true delay.
#[test]
fn general_comparison_tells_a_wrong_delay() {
    let weighted = Weighted {
        delay: 0.30,
        ..Weighted::new()
    };
    let cases: Vec<(&str, Box<dyn Loop>, usize, i32)> = vec![
        (
            "examples/hopfield-chain.toml",
            Box::new(Hopfield {
                delay: 0.18,
                ..Hopfield::certified()
            }),
            36,
            0,
        ),
        (
            "examples/hopfield-chain-growing.toml",
            Box::new(Hopfield {
                delay: 0.18,
                ..Hopfield::growing()
            }),
            36,
            1,
        ),
        (
            "examples/fhn-ring.toml",
            Box::new(Fhn {
                delay: 0.09,
                ..Fhn::new()
            }),
            9,
            0,
        ),
        ("examples/weighted.toml", Box::new(weighted), 30, 0),
    ];
    for (path, l, m, code) in cases {
        let wrong = reference(l.as_ref(), m);
        let (sim, _) = simulated(path, &[], code);
        let rels: Vec<f64> = (0..sim.len())
            .filter(|&i| wrong[i] > FLOOR)
            .map(|i| relative(sim[i], wrong[i]))
            .collect();
        let worst = rels.iter().fold(0.0_f64, |a, &r| a.max(r));
        let far = rels.iter().filter(|&&r| r > 10.0 * TOL).count();
        crate::util::report_count(
            path,
            format!("{worst:.1e}"),
            &format!("worst relative difference with the wrong delay; {far} of {} agents beyond 10 times the tolerance", rels.len()),
        );
        assert!(
            worst > 100.0 * TOL,
            "{path}: a wrong delay changes the maxima by {worst:e} only"
        );
        assert!(far + 2 >= rels.len(), "{path}: {rels:?}");
    }
}

/// The growing chain (c = 25 below the row sums 30, x* = 0, tanh'(0) = 1): each neuron passes
/// on up to 30/25 of the deviation it hears, and both the reference and the simulation show
/// the peak grow down the chain (neuron 40 above neuron 10, by over five times measured: 0.78
/// against 0.14), while `certify` refuses it on C3 (sigma_under = 30 >= sigma_bar = 25) and
/// `simulate` exits 1 claiming no resolution. The certified chain's peaks fall instead.
#[test]
fn growing_chain_grows_down_the_chain_and_is_not_certified() {
    let want = reference(&Hopfield::growing(), 80);
    let (sim, _) = simulated("examples/hopfield-chain-growing.toml", &[], 1);
    for (what, m) in [("reference", &want), ("simulation", &sim)] {
        assert!(
            m[40] > 5.0 * m[10],
            "{what}: neuron 40 peaks at {:e}, neuron 10 at {:e}",
            m[40],
            m[10]
        );
        assert!(
            m[49] > m[40] && m[40] > m[20] && m[20] > m[10],
            "{what}: {m:?}"
        );
    }
    let certified = reference(&Hopfield::certified(), 80);
    assert!(
        certified[40] < certified[10],
        "certified chain: neuron 40 {:e}, neuron 10 {:e}",
        certified[40],
        certified[10]
    );
    let (json, _) = cli::run(
        &["certify", "examples/hopfield-chain-growing.toml", "--json"],
        1,
    );
    let v: serde_json::Value = serde_json::from_str(&json).expect("one JSON object");
    assert_eq!(v["certified"], false);
    assert_eq!(v["verdict"]["kind"], "not_certified");
    assert_eq!(v["verdict"]["condition"], "C3");
    assert_eq!(v["sigma_bar"].as_f64(), Some(25.0));
    assert_eq!(v["sigma_under"].as_f64(), Some(30.0));
    let (out, _) = cli::run(
        &["simulate", "examples/hopfield-chain-growing.toml", "--json"],
        1,
    );
    let v: serde_json::Value = serde_json::from_str(&out).expect("one JSON object");
    assert!(
        v["max_deviation_resolution"].is_null(),
        "no allowance without C1-C3"
    );
}
