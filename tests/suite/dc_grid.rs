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
//! the dense f64 values are backward stable to ~1e-15 of the blocks' norms (entries <= 4), and
//! the file's decimals (0.05, 0.3, ...) are not doubles: the certifier encloses the numbers as
//! written, this test uses their doubles, ~1e-16 apart. So the certificate must be on the
//! safe side up to 1e-13 relative (the reference's own error, a hundred times over) and agree
//! within 1e-9 relative (outward rounding and verified eigenvalue bounds add ~1e-14). lambda_hat
//! is the root of g(lambda) = lambda - sigma_bar + sigma_under e^{lambda tau_max}, whose slope
//! is at least 1: the errors of sigma_bar and sigma_under move it by no more than their own
//! (times e^{lambda tau_max} < 1.1). Measured: 1.7e-13 relative at worst (gamma).
//!
//! # The simulation
//!
//! Classical RK4 with a fixed step h dividing every link's delay ([`rk4::reference`]): the
//! delayed states at a step's ends are stored grid values and at its midpoint the cubic
//! Hermite interpolant of the past step. `simulate --json`'s `max_deviation` and the series
//! of `simulate --out` must agree with it to 1e-6 relative (the issue's acceptance). The
//! reference's error is measured, not assumed: on a copy of the grid with its delays rounded
//! to multiples of 16 ms, h = 16, 8, 4 ms shows the differences falling 16 times per halving,
//! and at the comparison's h = 1 ms the Richardson estimate of its error against h = 0.5 ms
//! (16/15 of the difference) is asserted below 1e-8 relative, a hundred times below the
//! tolerance (measured: 1e-12 on the sups, 1e-10 on the series). The comparison can fail: a
//! reference with one link's delay 10% shorter is 1e-2 away.
//!
//! # Equal delays
//!
//! All ten links at one delay are the single-delay protocol (DESIGN.md): the outputs of
//! `certify`, `simulate` and `check` are those of the spec with `protocol.delay`, byte for byte.

mod grid;
mod rk4;

use crate::util::cli;
use grid::Grid;
use rk4::reference;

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

// ---------------------------------------------------------------------------------------
// The simulation against the fixed-step reference
// ---------------------------------------------------------------------------------------

/// Deviations below this are not compared relatively (rtol = 1e-10 with atol = 1e-13 resolves
/// them to about 1e-8 of their size only); every terminal's sup lies above it.
const FLOOR: f64 = 1e-5;
/// The series' spacing, `simulate --out`'s 0.05 s.
const EVERY_US: u32 = 50_000;

/// `simulate PATH --json --out DIR`: `max_deviation` and the rows of `deviations.csv`
/// (|e_i| of every terminal at t = 0, 0.05, ..., 40 s).
fn simulated() -> (Vec<f64>, Vec<[f64; 5]>) {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().to_str().expect("utf-8 path");
    let (json, _) = cli::run(&["simulate", PATH, "--json", "--out", out], 0);
    let v: serde_json::Value = serde_json::from_str(&json).expect("one JSON object");
    let max: Vec<f64> = v["max_deviation"]
        .as_array()
        .expect("max_deviation")
        .iter()
        .map(|x| number(x, "a deviation"))
        .collect();
    let csv = std::fs::read_to_string(dir.path().join("deviations.csv")).expect("deviations.csv");
    let mut rows = Vec::new();
    for (s, line) in csv.lines().skip(1).enumerate() {
        let cells: Vec<f64> = line
            .split(',')
            .map(|c| c.parse().expect("a number"))
            .collect();
        assert_eq!(cells.len(), 6, "t and five terminals: {line}");
        let t = s as f64 * f64::from(EVERY_US) * 1e-6;
        assert!((cells[0] - t).abs() < 1e-9, "row {s} at t = {}", cells[0]);
        rows.push([cells[1], cells[2], cells[3], cells[4], cells[5]]);
    }
    (max, rows)
}

/// The worst relative difference of two series over the samples above [`FLOOR`] (the
/// simulation's are norms, |e_i|), and how many samples that was.
fn series_difference(sim: &[[f64; 5]], want: &[[f64; 5]]) -> (f64, usize) {
    assert_eq!(sim.len(), want.len(), "one row per sample time");
    let mut worst = 0.0_f64;
    let mut compared = 0;
    for (a, b) in sim.iter().zip(want) {
        for i in 0..5 {
            if b[i].abs() > FLOOR {
                compared += 1;
                worst = worst.max(relative(a[i].abs(), b[i].abs()));
            }
        }
    }
    (worst, compared)
}

/// The grid with its delays rounded to multiples of 16 ms (still distinct, tau_ij != tau_ji),
/// so that steps of 16, 8 and 4 ms divide them.
fn coarse_grid() -> Grid {
    Grid {
        delays_us: [
            48_000, 128_000, 64_000, 272_000, 192_000, 16_000, 224_000, 96_000, 160_000, 208_000,
        ],
        ..Grid::example()
    }
}

/// RK4's order, measured: halving h = 16 ms twice, the largest differences of the series
/// (e_i every 0.4 s, the integrator's own grid values) fall by ratios near 2^4 = 16 on every
/// terminal. A delayed state read a step off, or a midpoint stage without its delayed state,
/// would fall to order 1 or 2 (ratios 2 or 4). The sups add the Hermite interpolant's error
/// in locating the peak, also O(h^4) but of its own sign, so their ratios are noisier: they
/// must shrink at least 8 times per halving.
#[test]
fn dc_grid_reference_converges_at_fourth_order() {
    let grid = coarse_grid();
    let [a, b, c] = [16_000, 8_000, 4_000].map(|h| reference(&grid, h, 400_000));
    let (mut series, mut sups) = (Vec::new(), Vec::new());
    for i in 0..5 {
        let diff = |x: &rk4::Run, y: &rk4::Run| {
            x.samples
                .iter()
                .zip(&y.samples)
                .map(|(p, q)| (p[i] - q[i]).abs())
                .fold(0.0, f64::max)
        };
        let ratio = diff(&a, &b) / diff(&b, &c);
        series.push(ratio);
        assert!(
            (12.0..=20.0).contains(&ratio),
            "terminal {i}: series error ratio {ratio} between halvings of h, 16 expected"
        );
        // The sups of terminals 0 and 3 are their offsets at t = 0, exact at every h.
        if (b.max[i] - c.max[i]).abs() > 1e-12 * c.max[i] {
            let ratio = (a.max[i] - b.max[i]) / (b.max[i] - c.max[i]);
            sups.push(ratio);
            assert!(
                ratio.abs() >= 8.0,
                "terminal {i}: sup error ratio {ratio} between halvings of h"
            );
        }
    }
    assert!(
        sups.len() >= 3,
        "the sups of terminals 1, 2 and 4 move with h"
    );
    let show = |v: &[f64]| {
        v.iter()
            .map(|r| format!("{r:.1}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    crate::util::report_count(
        "dc-grid reference",
        format!("{} (series), {} (sups)", show(&series), show(&sups)),
        "error ratios between halvings of h (16 for order 4)",
    );
}

/// `simulate --json`'s max_deviation and the series of `simulate --out` against the reference
/// at h = 1 ms, to 1e-6 relative; the reference's own error, estimated against h = 0.5 ms
/// (16/15 of the difference, Richardson at the measured order 4), is asserted below 1e-8.
#[test]
fn dc_grid_simulation_matches_the_reference() {
    let grid = Grid::example();
    let coarse = reference(&grid, 1_000, EVERY_US);
    let fine = reference(&grid, 500, EVERY_US);
    let own = (0..5)
        .map(|i| 16.0 / 15.0 * relative(coarse.max[i], fine.max[i]))
        .fold(0.0, f64::max);
    let (own_series, _) = series_difference(&coarse.samples, &fine.samples);
    let own_series = 16.0 / 15.0 * own_series;
    crate::util::report_count(
        "dc-grid reference",
        format!("{own:.1e} (sups), {own_series:.1e} (series)"),
        &format!("estimated error at h = {} s, relative", coarse.h),
    );
    assert!(
        own < 1e-8 && own_series < 1e-8,
        "reference error {own:e}, {own_series:e}"
    );
    let (max, series) = simulated();
    assert_eq!(max.len(), 5, "one sup per terminal");
    let mut worst = 0.0_f64;
    for (i, (&got, &want)) in max.iter().zip(&coarse.max).enumerate() {
        assert!(want > FLOOR, "terminal {i} sup {want}");
        let rel = relative(got, want);
        worst = worst.max(rel);
        assert!(
            rel < TOL,
            "terminal {i}: simulated sup {got:e}, reference {want:e} (relative {rel:e})"
        );
    }
    let (worst_series, compared) = series_difference(&series, &coarse.samples);
    // A few times of the series, for the record (the assertion covers every sample).
    let at: Vec<String> = [0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 40.0]
        .iter()
        .map(|&t| {
            let s = (t / 0.05_f64).round() as usize;
            match series_difference(&series[s..=s], &coarse.samples[s..=s]) {
                (_, 0) => format!("t = {t}: all below the floor"),
                (rel, _) => format!("t = {t}: {rel:.0e}"),
            }
        })
        .collect();
    crate::util::report_count(
        "dc-grid",
        at.join(", "),
        "worst relative difference over the terminals above the floor",
    );
    crate::util::report_count(
        "dc-grid",
        format!("{worst:.1e} (sups), {worst_series:.1e} (series, {compared} samples)"),
        "worst relative difference, simulate against the reference",
    );
    assert!(compared > 1000, "only {compared} samples above {FLOOR:e}");
    assert!(worst_series < TOL, "series: {worst_series:e}");
}

/// The comparison can fail: a reference whose link 1 <- 2 (the largest delay, on the path
/// from the disturbed terminal) takes 0.2475 s instead of 0.275 s (10% shorter; h = 0.5 ms
/// divides it) is far from the simulation of the true delays.
#[test]
fn dc_grid_comparison_tells_a_changed_link_delay() {
    let mut grid = Grid::example();
    assert_eq!(grid.links[3], (1, 2));
    grid.delays_us[3] = 247_500;
    let wrong = reference(&grid, 500, EVERY_US);
    let (max, series) = simulated();
    let rel = relative(max[1], wrong.max[1]);
    let (worst_series, _) = series_difference(&series, &wrong.samples);
    crate::util::report_count(
        "dc-grid, link 1 <- 2 at 0.2475 s",
        format!("{rel:.1e} (terminal 1's sup), {worst_series:.1e} (series)"),
        "relative difference to the simulation",
    );
    assert!(
        rel > 100.0 * TOL,
        "a changed delay moves terminal 1's sup by {rel:e} only"
    );
    assert!(worst_series > 100.0 * TOL, "{worst_series:e}");
}

// ---------------------------------------------------------------------------------------
// Equal delays are the single delay
// ---------------------------------------------------------------------------------------

/// The example's text with its `delays = ` line replaced by `delays` (`None`: removed) and,
/// when `delay` is given, `delay = ...` added to `[protocol]`.
fn variant(delays: Option<&str>, delay: Option<&str>) -> String {
    let src = std::fs::read_to_string(crate::util::repo().join(PATH)).expect("example");
    assert_eq!(
        src.lines().filter(|l| l.starts_with("delays = ")).count(),
        1
    );
    let mut out = String::new();
    for line in src.lines() {
        if line.starts_with("delays = ") {
            if let Some(d) = delays {
                out.push_str(&format!("delays = {d}\n"));
            }
            continue;
        }
        out.push_str(line);
        out.push('\n');
        if line == "[protocol]" {
            if let Some(d) = delay {
                out.push_str(&format!("delay = {d}\n"));
            }
        }
    }
    out
}

/// stdout of `scalecert ARGS` run in `dir` (exit `code`).
fn run_in(dir: &std::path::Path, args: &[&str], code: i32) -> Vec<u8> {
    let out = crate::util::scalecert()
        .current_dir(dir)
        .args(args)
        .assert()
        .code(code)
        .get_output()
        .clone();
    out.stdout
}

/// The grid with all ten links at 0.15 s (`topology.delays`) and the grid with
/// `protocol.delay = 0.15` and no per-link delays: `certify --json`, `simulate --json` and
/// `check --json` print the same bytes. Both files are `dc-grid.toml` with the same name, in
/// two directories, each run from its own.
#[test]
fn dc_grid_equal_delays_are_the_single_delay_byte_for_byte() {
    let per_link = variant(Some(&format!("[{}]", ["0.15"; 10].join(", "))), None);
    let single = variant(None, Some("0.15"));
    assert!(per_link.contains("delays = [0.15, 0.15,") && !per_link.contains("\ndelay = "));
    assert!(single.contains("\ndelay = 0.15\n") && !single.contains("delays = "));
    let dirs = [
        tempfile::tempdir().expect("temp dir"),
        tempfile::tempdir().expect("temp dir"),
    ];
    for (dir, text) in dirs.iter().zip([&per_link, &single]) {
        std::fs::write(dir.path().join("dc-grid.toml"), text).expect("write spec");
    }
    for args in [
        &["certify", "dc-grid.toml", "--json"][..],
        &["simulate", "dc-grid.toml", "--json"],
        &["check", "dc-grid.toml", "--json"],
    ] {
        let [a, b] = [0, 1].map(|k| run_in(dirs[k].path(), args, 0));
        let text = String::from_utf8(a.clone()).expect("utf-8");
        assert!(text.len() > 500, "{args:?}: {text}");
        assert!(
            text.contains("sigma_bar") || text.contains("max_deviation"),
            "{args:?}: {text}"
        );
        assert!(
            a == b,
            "{args:?}: the outputs differ:\n{text}\n---\n{}",
            String::from_utf8_lossy(&b)
        );
        crate::util::report_count(
            "dc-grid, equal delays",
            a.len(),
            &format!("identical bytes from {args:?}"),
        );
    }
}
