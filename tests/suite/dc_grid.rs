//! The multi-terminal DC grid of `examples/dc-grid.toml` (DESIGN.md, "General networks: spec
//! version 2 additions": custom dynamics, weights, a delay per link), through the real binary,
//! against values computed here without the library.
//!
//! # The closed loop, in deviations e_i = x_i (x* = 0)
//!
//! Terminal i (n = 1, q = 2, every terminal hearing the leader, psi(x) = x) with line sum
//! S_i = sum_j w_ij over the two ring neighbours it hears:
//!
//! ```text
//! e_i'     = -g_i e_i - a_0 e_i + b_0 L_i + c_0 L_i^tau + r_{i,1} + d_i
//! r_{i,1}' = -a_1 e_i + b_1 L_i + c_1 L_i^tau + r_{i,2}
//! r_{i,2}' = -a_2 e_i + b_2 L_i + c_2 L_i^tau
//! L_i = sum_j w_ij (e_j - e_i),   L_i^tau = sum_j w_ij (e_j(t - tau_ij) - e_i(t - tau_ij))
//! ```
//!
//! with d_2 = 0.05 + 0.01 t + 0.2 e^{-t/4} sin(3 t) for t >= 0, the history e_i = offset_i,
//! r = 0. [`grid::Grid`] holds the numbers, and its `matches` asserts that the file holds
//! them bit for bit.
//!
//! # The certificate
//!
//! The blocks of the seed's eq. (4) are written as dense 3 x 3 matrices from the partial
//! derivatives of h_{i,k} and h_{i,k}^tau ([`grid::Grid::blocks`]), transformed by T and
//! T^-1 (nalgebra's LU), and C2_i = mu_2(T A_bar_ii T^-1) + sum_{j != i} ||T A_bar_ij T^-1||_2
//! (symmetric eigenvalues, singular values), C3_i = sum_j ||T B_bar_ij T^-1||_2. Tolerance:
//! the dense f64 values are backward stable to ~1e-15 of the blocks' norms (entries <= 6), and
//! the file's decimals (0.05, 0.3, ...) are not doubles: the certifier encloses the numbers as
//! written, this test uses their doubles, ~1e-16 apart. So the certificate must be on the
//! safe side up to 1e-13 relative (the reference's own error, a hundred times over) and agree
//! within 1e-9 relative (outward rounding and verified eigenvalue bounds add ~1e-14). lambda_hat
//! is the root of g(lambda) = lambda - sigma_bar + sigma_under e^{lambda tau_max}, whose slope
//! is at least 1: the errors of sigma_bar and sigma_under move it by no more than their own.
//!
//! # The simulation
//!
//! Classical RK4 with a fixed step h dividing every link's delay ([`rk4::reference`]): the
//! delayed states at a step's ends are stored grid values and at its midpoint the cubic
//! Hermite interpolant of the past step. `simulate --json`'s `max_deviation` and the series
//! of `simulate --out` must agree with it to 1e-6 relative (the issue's acceptance). The
//! reference's error is measured, not assumed: on a copy of the grid with its delays rounded
//! to multiples of 16 ms, h = 16, 8, 4 ms shows the differences falling 16 times per halving,
//! and at the comparison's h = 1 ms the difference to h = 0.5 ms stays below 1e-9 relative.

mod grid;

use crate::util::cli;
use grid::Grid;

const PATH: &str = "examples/dc-grid.toml";
/// The safe-side slack: the dense reference's own error (see the module documentation).
const REFERENCE: f64 = 1e-13;
/// The certificate's numbers agree with the test's to this, relative.
const AGREE: f64 = 1e-9;
/// The simulation's acceptance, relative.
const TOL: f64 = 1e-6;

fn certify_json(sets: &[&str], code: i32) -> serde_json::Value {
    let mut args = vec!["certify", PATH, "--json"];
    for s in sets {
        args.extend(["--set", s]);
    }
    let (out, _) = cli::run(&args, code);
    serde_json::from_str(&out).expect("one JSON object")
}

fn number(v: &serde_json::Value, what: &str) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("{what} is a number: {v}"))
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Asserts `got` is an upper bound of `want` (to [`REFERENCE`]) within [`AGREE`]; returns
/// the relative difference.
#[track_caller]
fn upper(what: &str, got: f64, want: f64) -> f64 {
    assert!(
        got >= want - REFERENCE * want.abs(),
        "{what}: {got} below the test's {want}"
    );
    let rel = relative(got, want);
    assert!(rel <= AGREE, "{what}: {got} vs {want} (relative {rel:e})");
    rel
}

/// Asserts `got` is a lower bound of `want` (to [`REFERENCE`]) within [`AGREE`].
#[track_caller]
fn lower(what: &str, got: f64, want: f64) -> f64 {
    assert!(
        got <= want + REFERENCE * want.abs(),
        "{what}: {got} above the test's {want}"
    );
    let rel = relative(got, want);
    assert!(rel <= AGREE, "{what}: {got} vs {want} (relative {rel:e})");
    rel
}

/// The positive root of lambda - sb + su e^{tau lambda} = 0 (sb > su >= 0) by bisection to
/// adjacent doubles: the left side rises strictly, is su - sb < 0 at 0 and su e^{tau sb} >= 0
/// at sb.
fn lambda_root(sb: f64, su: f64, tau: f64) -> f64 {
    let g = |l: f64| l - sb + su * (tau * l).exp();
    let (mut lo, mut hi) = (0.0, sb);
    assert!(g(lo) < 0.0 && g(hi) >= 0.0);
    loop {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            return lo;
        }
        if g(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
}

/// The example is the grid the test describes.
#[test]
fn dc_grid_example_is_the_grid_of_the_test() {
    let grid = Grid::example();
    grid.matches(PATH);
    // Ten directed links, all delays distinct, tau_ij != tau_ji, inside (0, 0.3) s.
    let mut taus = grid.delays_us.to_vec();
    taus.sort_unstable();
    taus.dedup();
    assert_eq!(taus.len(), 10, "distinct delays");
    assert!(taus[0] > 0 && taus[9] < 300_000);
    for (l, &(i, j)) in grid.links.iter().enumerate() {
        let back = grid
            .links
            .iter()
            .position(|&e| e == (j, i))
            .expect("both ways");
        assert_ne!(grid.delays_us[l], grid.delays_us[back]);
        assert_eq!(
            grid.weights[l].to_bits(),
            grid.weights[back].to_bits(),
            "w_ij = w_ji: one line"
        );
    }
}

/// sigma_bar, sigma_under, margin, lambda_hat, kappa, gamma and every terminal's C2_i, C3_i
/// of `certify --json` against the dense computation at the certificate's transform: on the
/// safe side and within 1e-9 relative.
#[test]
fn dc_grid_certificate_matches_the_dense_conditions() {
    let grid = Grid::example();
    let v = certify_json(&[], 0);
    assert_eq!(v["certified"], true);
    assert_eq!(v["norm"], "2");
    assert_eq!(v["agents"], 5);
    assert_eq!(v["layers"], 2);
    assert_eq!(v["max_in_degree"], 2);
    assert_eq!(v["uniform_in_n"], false, "an explicit edge list");
    assert_eq!(v["rejects_polynomial"], true);
    assert_eq!(v["polynomial_degree"], 1);
    let alpha: Vec<f64> = v["transform"]
        .as_array()
        .expect("transform")
        .iter()
        .map(|a| number(a, "alpha"))
        .collect();
    assert_eq!(alpha.len(), 2);
    let alpha = [alpha[0], alpha[1]];
    for (a, b) in alpha.iter().zip(grid.transform) {
        assert!(
            relative(*a, b) <= 4.0 * f64::EPSILON,
            "the fixed transform: {a} vs {b}"
        );
    }
    let rows: Vec<(f64, f64)> = (0..5).map(|i| grid.conditions(i, alpha)).collect();
    let mut worst = 0.0_f64;
    let classes = v["classes"].as_array().expect("classes");
    assert_eq!(classes.len(), 5, "every terminal its own row");
    for class in classes {
        let i = class["first_agent"].as_u64().expect("first agent") as usize;
        assert_eq!(class["agents"], 1);
        let (c2, c3) = rows[i];
        worst = worst.max(upper(&format!("C2_{i}"), number(&class["c2"], "c2"), c2));
        worst = worst.max(upper(&format!("C3_{i}"), number(&class["c3"], "c3"), c3));
    }
    let c2_max = rows.iter().map(|r| r.0).fold(f64::NEG_INFINITY, f64::max);
    let c3_max = rows.iter().map(|r| r.1).fold(0.0, f64::max);
    // Terminal 0: the largest line sum (0.105, shared with terminal 3) and a_0 + g_0 does not
    // make up for it; C3 depends on S_i alone, so terminals 0 and 3 tie.
    assert_eq!(v["conditions"]["c2"]["worst_agent"], 0);
    assert!(rows[0].0 >= c2_max, "{rows:?}");
    assert!(relative(rows[0].1, c3_max) < 1e-15 && relative(rows[3].1, c3_max) < 1e-15);
    let (sb, su) = (-c2_max, c3_max);
    let (tau, link) = grid.tau_max();
    assert_eq!(link, 3, "terminal 1 hearing terminal 2");
    let lambda = lambda_root(sb, su, tau);
    let (t, ti) = grid::transform(alpha);
    let kappa = grid::norm2(&t) * grid::norm2(&ti);
    let got = |k: &str| number(&v[k], k);
    for (what, rel) in [
        ("sigma_bar", lower("sigma_bar", got("sigma_bar"), sb)),
        ("sigma_under", upper("sigma_under", got("sigma_under"), su)),
        ("margin", lower("margin", got("margin"), sb - su)),
        ("lambda_hat", lower("lambda_hat", got("lambda_hat"), lambda)),
        ("kappa", upper("kappa", got("kappa"), kappa)),
        ("gamma", upper("gamma", got("gamma"), kappa / (sb - su))),
    ] {
        worst = worst.max(rel);
        crate::util::report_count(
            "dc-grid",
            format!("{rel:.1e}"),
            &format!("relative difference of {what}"),
        );
    }
    crate::util::report_count(
        "dc-grid",
        format!("sigma_bar {sb:.10} sigma_under {su:.10} margin {:.10} lambda_hat {lambda:.10} kappa {kappa:.10} gamma {:.10}", sb - su, kappa / (sb - su)),
        "(the test's own values)",
    );
    crate::util::report_count(
        "dc-grid",
        format!("{worst:.1e}"),
        "worst relative difference of the certificate",
    );
    // Comfortably certified: the delayed couplings take a quarter of sigma_bar.
    assert!(
        su < 0.3 * sb && sb - su > 0.2,
        "sigma_bar {sb}, sigma_under {su}"
    );
}

/// `tau_max` and `link_delays` of `certify --json` are the spec's: 10 links, 10 distinct, the
/// smallest and largest delays as written, the link attaining the largest.
#[test]
fn dc_grid_link_delays_are_the_specs() {
    let grid = Grid::example();
    let v = certify_json(&[], 0);
    let d = &v["link_delays"];
    let (tau, link) = grid.tau_max();
    let smallest = (0..10).map(|l| grid.delay(l)).fold(f64::INFINITY, f64::min);
    let bits = |x: &serde_json::Value| number(x, "a delay").to_bits();
    assert_eq!(d["links"], 10);
    assert_eq!(d["distinct"], 10);
    // The doubles the file's decimals parse to, bit for bit.
    assert_eq!(bits(&d["smallest"]), smallest.to_bits(), "{d}");
    assert_eq!(bits(&d["largest"]), tau.to_bits(), "{d}");
    assert_eq!(bits(&v["tau_max"]), tau.to_bits(), "{v}");
    let (i, j) = grid.links[link];
    assert_eq!(d["largest_link"], serde_json::json!([i, j]));
    assert_eq!(d["time_varying"], 0);
    assert_eq!(d["file"], serde_json::Value::Null);
}

/// Why every terminal hears the nominal voltage: with terminal 0 alone, `certify` fails on C2,
/// and the dense computation finds max_i C2_i >= 0 over a grid of transforms in [-10, 10]^2
/// (the consensus mode of the layers is neutral for a terminal without a reference: see the
/// example's header).
#[test]
fn dc_grid_with_one_reference_terminal_fails_c2() {
    let v = certify_json(&["topology.leader=[0]"], 1);
    assert_eq!(v["certified"], false);
    assert_eq!(v["verdict"]["condition"], "C2", "{}", v["verdict"]);
    let grid = Grid {
        hears: [true, false, false, false, false],
        ..Grid::example()
    };
    let mut best = f64::INFINITY;
    for a in -20..=20 {
        for b in -20..=20 {
            let alpha = [f64::from(a) / 2.0, f64::from(b) / 2.0];
            let c2 = (1..5)
                .map(|i| grid.conditions(i, alpha).0)
                .fold(f64::NEG_INFINITY, f64::max);
            best = best.min(c2);
        }
    }
    crate::util::report_count(
        "dc-grid, leader [0]",
        format!("{best:.4}"),
        "smallest max_i C2_i over the transforms (>= 0)",
    );
    assert!(
        best >= 0.0,
        "a transform makes every terminal without a reference pass C2: {best}"
    );
}
