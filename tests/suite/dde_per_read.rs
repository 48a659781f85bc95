//! Per-delay read lists ([`DelayedReads`]): the same system with and without them, closed
//! forms with a delay per component, a ring with a delay per link against a fixed-step RK4,
//! the breakpoints of many delays, the error messages, and the history's memory.

use std::ops::ControlFlow;

use scalecert::sim::dde::{integrate, DdeSettings, DdeSystem, DelayedReads, Integrator, StepView};

use crate::util::dde::PerRead;

/// How [`uncoupled`] lays out z.
#[derive(Clone, Copy)]
enum Layout {
    /// No read lists: every delay reads every component (z[k n + c]).
    Blocks,
    /// Read lists naming every component at every delay: the same z.
    AllListed,
    /// Delay c reads component c only (z[c]).
    Own,
}

/// u_c' = -a_c u_c(t - tau_c): n scalar equations, each with its own delay, phi_c = phi.
fn uncoupled(a: Vec<f64>, taus: Vec<f64>, phi: fn(f64) -> f64, layout: Layout) -> PerRead {
    let n = a.len();
    let own: Vec<[u32; 1]> = (0..n as u32).map(|c| [c]).collect();
    let reads = match layout {
        Layout::Blocks => None,
        Layout::AllListed => Some(DelayedReads::all(n, n)),
        Layout::Own => Some(DelayedReads::from_lists(n, &own).expect("valid lists")),
    };
    PerRead {
        delayed: (0..n).collect(),
        taus,
        reads,
        f: Box::new(move |_, z, dy| {
            for (c, d) in dy.iter_mut().enumerate() {
                let delayed = match layout {
                    Layout::Blocks | Layout::AllListed => z[c * n + c],
                    Layout::Own => z[c],
                };
                *d = -a[c] * delayed;
            }
        }),
        phi: Box::new(move |t, y| y.fill(phi(t))),
    }
}

/// Every accepted step end (t, y).
fn step_ends(sys: &dyn DdeSystem, settings: &DdeSettings) -> Vec<(f64, Vec<f64>)> {
    let mut ends = Vec::new();
    let mut obs = |v: &StepView<'_>| {
        ends.push((v.t(), v.y().to_vec()));
        ControlFlow::Continue(())
    };
    integrate(sys, settings, &mut obs, None).expect("integration succeeds");
    ends
}

fn one(_t: f64) -> f64 {
    1.0
}

fn wave(t: f64) -> f64 {
    (3.0 * t).cos()
}

#[test]
fn read_lists_of_every_component_and_of_the_own_one_give_the_block_layout_bit_for_bit() {
    // The same five equations written three ways: each stage reads the same delayed values
    // (the history's evaluation does not depend on which other positions are read) and f
    // does the same arithmetic, so the integrations agree exactly.
    let a = vec![1.0, 0.5, 2.0, 1.5, 0.25];
    let taus = vec![0.3, 0.17, 0.45, 0.05, 0.3];
    let blocks = uncoupled(a.clone(), taus.clone(), wave, Layout::Blocks);
    let listed = uncoupled(a.clone(), taus.clone(), wave, Layout::AllListed);
    let own = uncoupled(a, taus, wave, Layout::Own);
    let settings = DdeSettings::new(0.0, 4.0).with_tolerances(1e-9, 1e-12);
    let reference = step_ends(&blocks, &settings);
    assert!(reference.len() > 50, "{} steps", reference.len());
    assert_eq!(step_ends(&listed, &settings), reference);
    assert_eq!(step_ends(&own, &settings), reference);
}

/// The method of steps for u' = -a u(t - tau), u = 1 for t <= 0:
/// u(t) = sum_{k=0}^{n} (-a)^k (t - (k - 1) tau)^k / k! with n = floor(t / tau) + 1.
fn method_of_steps(a: f64, tau: f64, t: f64) -> f64 {
    let n = (t / tau).floor() as i32 + 1;
    let mut sum = 0.0;
    let mut fact = 1.0;
    for k in 0..=n {
        if k > 0 {
            fact *= k as f64;
        }
        let s = t - (k - 1) as f64 * tau;
        if s > 0.0 || k == 0 {
            sum += (-a).powi(k) * s.powi(k) / fact;
        }
    }
    sum
}

#[test]
fn a_delay_per_component_follows_the_method_of_steps() {
    // 150 components, delays tau_c in [0.1, 0.3) and rates a_c tau_c in [0.3, 1.2): 150
    // distinct delays are many (their level-1 and -2 points outnumber the budget), so this
    // runs the merged regime. u is continuous at 0 and u' jumps there, so each u_c is a
    // polynomial of degree <= 4 on each [j tau_c, (j + 1) tau_c] up to 3 tau_c. The steps land
    // on every tau_c (level 1, R_1 = 3e-9 merges none) and on the clusters of level 2 (the
    // 2 tau_c among them, within R_2 = 4e-5 after a point landed on).
    let n = 150;
    let golden = 0.5 * (5f64.sqrt() - 1.0);
    let taus: Vec<f64> = (0..n)
        .map(|c| 0.1 + 0.2 * ((c as f64 + 1.0) * golden).fract())
        .collect();
    let a: Vec<f64> = taus
        .iter()
        .enumerate()
        .map(|(c, tau)| (0.3 + 0.9 * ((c as f64 + 0.5) * 0.618).fract()) / tau)
        .collect();
    let sys = uncoupled(a.clone(), taus.clone(), one, Layout::Own);
    let settings = DdeSettings::new(0.0, 0.9).with_tolerances(1e-8, 1e-10);
    let mut worst: f64 = 0.0;
    let mut checked = 0;
    for (t, y) in step_ends(&sys, &settings) {
        for c in 0..n {
            if t <= 3.0 * taus[c] {
                worst = worst.max((y[c] - method_of_steps(a[c], taus[c], t)).abs());
                checked += 1;
            }
        }
    }
    assert!(checked > 1000, "{checked} values checked");
    // Between breakpoints each u_c is a polynomial of degree <= 4, which the 5th-order steps
    // and the 4th-order dense output reproduce up to rounding: the error is rounding
    // accumulated over the ~1,000 steps (measured 6e-15), against 1e-8 if a breakpoint were
    // missed or a read list wrong (then the error is of the order of the tolerance or more;
    // measured 9e-7 with steps that cross the breakpoints).
    assert!(worst < 1e-12, "max error {worst:e}");
}

/// x_i' = -x_i + 0.8 sum_{j = i +- 1} tanh(x_j - x_i)(t - tau_ij) on a ring of 6 agents,
/// x_i = sin(i) before 0 (constant in t); link e = 2 i + s (s = 0: j = i - 1, s = 1: j = i + 1)
/// has delay m_e / 64 with m_e = 5 + e, and reads x_i and x_j.
fn link_ring() -> PerRead {
    let lists: Vec<Vec<u32>> = (0..2 * AGENTS)
        .map(|e| {
            let (i, j) = link(e);
            let mut l = vec![i as u32, j as u32];
            l.sort_unstable();
            l
        })
        .collect();
    PerRead {
        delayed: (0..AGENTS).collect(),
        taus: lags().iter().map(|&m| m as f64 / 64.0).collect(),
        reads: Some(DelayedReads::from_lists(AGENTS, &lists).expect("valid lists")),
        f: Box::new(|y, z, dy| {
            for (d, y) in dy.iter_mut().zip(y) {
                *d = -y;
            }
            for e in 0..2 * AGENTS {
                let (i, j) = link(e);
                // z holds x_min(i,j) then x_max(i,j) at t - tau_e.
                let (lo, hi) = (z[2 * e], z[2 * e + 1]);
                let (xi, xj) = if i < j { (lo, hi) } else { (hi, lo) };
                dy[i] += coupling(xi, xj);
            }
        }),
        phi: Box::new(|_, y| {
            for (i, y) in y.iter_mut().enumerate() {
                *y = (i as f64).sin();
            }
        }),
    }
}

const AGENTS: usize = 6;

fn link(e: usize) -> (usize, usize) {
    let i = e / 2;
    let j = if e.is_multiple_of(2) {
        (i + AGENTS - 1) % AGENTS
    } else {
        (i + 1) % AGENTS
    };
    (i, j)
}

fn lags() -> Vec<usize> {
    (0..2 * AGENTS).map(|e| 5 + e).collect()
}

fn coupling(xi: f64, xj: f64) -> f64 {
    0.8 * (xj - xi).tanh()
}

/// Classical RK4 with step 1 / (64 r) on [0, t_end]: every delay is m_e r steps, so the
/// delayed value a stage needs is the stage of the same kind m_e r steps back (or phi,
/// exact, before 0). That is RK4 applied to the ODE in s in [0, h] of the pair (x(s + (n -
/// m) h), x(s + n h)), so the scheme keeps order 4 with no interpolation. Returns x(t_end).
fn rk4(r: usize, t_end: f64) -> Vec<f64> {
    let h = 1.0 / (64 * r) as f64;
    let steps = (t_end / h).round() as usize;
    let phi: Vec<f64> = (0..AGENTS).map(|i| (i as f64).sin()).collect();
    let lags: Vec<usize> = lags().iter().map(|m| m * r).collect();
    // stages[n][s]: the state at stage s (0: t_n, 1 and 2: t_n + h/2, 3: t_n + h) of step n.
    let mut stages: Vec<[Vec<f64>; 4]> = Vec::with_capacity(steps);
    let f = |x: &[f64], n: usize, s: usize, stages: &[[Vec<f64>; 4]]| -> Vec<f64> {
        let mut dx: Vec<f64> = x.iter().map(|v| -v).collect();
        for (e, &lag) in lags.iter().enumerate() {
            let (i, j) = link(e);
            let delayed = |c: usize| {
                if n >= lag {
                    stages[n - lag][s][c]
                } else {
                    phi[c]
                }
            };
            dx[i] += coupling(delayed(i), delayed(j));
        }
        dx
    };
    let mut x = phi.clone();
    for n in 0..steps {
        let y1 = x.clone();
        let k1 = f(&y1, n, 0, &stages);
        let y2: Vec<f64> = x.iter().zip(&k1).map(|(x, k)| x + 0.5 * h * k).collect();
        let k2 = f(&y2, n, 1, &stages);
        let y3: Vec<f64> = x.iter().zip(&k2).map(|(x, k)| x + 0.5 * h * k).collect();
        let k3 = f(&y3, n, 2, &stages);
        let y4: Vec<f64> = x.iter().zip(&k3).map(|(x, k)| x + h * k).collect();
        let k4 = f(&y4, n, 3, &stages);
        stages.push([y1, y2, y3, y4]);
        for c in 0..AGENTS {
            x[c] += h / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c]);
        }
    }
    x
}

#[test]
fn a_ring_with_a_delay_per_link_agrees_with_a_fixed_step_rk4() {
    let t_end = 3.0;
    let coarse = rk4(2, t_end);
    let fine = rk4(4, t_end);
    // Order 4: the fine run's error is about (coarse - fine) / 15.
    let richardson = coarse
        .iter()
        .zip(&fine)
        .map(|(c, f)| (c - f).abs() / 15.0)
        .fold(0.0, f64::max);
    assert!(richardson < 1e-10, "RK4 reference error ~{richardson:e}");
    let settings = DdeSettings::new(0.0, t_end).with_tolerances(1e-10, 1e-12);
    let ends = step_ends(&link_ring(), &settings);
    let (t, y) = ends.last().expect("steps");
    assert_eq!(*t, t_end);
    let worst = y
        .iter()
        .zip(&fine)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    // |x| <= 1, rtol 1e-10 over ~150 steps of a contracting loop: ~1e-9 at most, above the
    // reference's own ~5e-13 and far below any error in the read lists (a wrong position
    // or delay changes x(3) at the 1e-2 level). Measured: 3e-13.
    assert!(worst < 1e-8, "max |x(3) - x_rk4(3)| = {worst:e}");
}

/// phi = 0 before 0 and 1 from 0: a jump of y at t0.
fn jump(t: f64) -> f64 {
    if t < 0.0 {
        0.0
    } else {
        1.0
    }
}

/// Many delays, one component each (only the delays and phi matter to the breakpoints).
fn many(taus: &[f64], phi: fn(f64) -> f64) -> PerRead {
    uncoupled(vec![0.1; taus.len()], taus.to_vec(), phi, Layout::Own)
}

fn breakpoints_of(sys: &dyn DdeSystem, t_end: f64) -> Vec<f64> {
    Integrator::new(sys, &DdeSettings::new(0.0, t_end))
        .expect("valid setup")
        .breakpoints()
        .to_vec()
}

fn assert_bounded_and_sorted(bps: &[f64], t_end: f64) {
    assert!(
        !bps.is_empty() && bps.len() <= 2000,
        "{} breakpoints",
        bps.len()
    );
    assert!(bps.windows(2).all(|w| w[0] < w[1]), "not ascending");
    assert!(bps[0] > 0.0 && *bps.last().expect("some") < t_end);
}

#[test]
fn ten_thousand_constant_delays_give_a_bounded_set_that_keeps_the_earliest_of_each_cluster() {
    // 2,000 groups of 5 delays 1e-8 apart: 10^4 distinct delays. phi is continuous, so a
    // level-1 point is a jump of y'' and the radius R_1 = tau_max rtol = 3e-7 (rtol 1e-6)
    // merges each group into its earliest delay; the groups are >= 1e-4 apart, so none merge
    // with each other. The 2,000 level-1 clusters fill the budget.
    let golden = 0.5 * (5f64.sqrt() - 1.0);
    let starts: Vec<f64> = (0..2000)
        .map(|g| 0.05 + 0.25 * (g as f64 + 0.5) / 2000.0 + 1e-5 * ((g as f64) * golden).fract())
        .collect();
    let taus: Vec<f64> = starts
        .iter()
        .flat_map(|&s| (0..5).map(move |i| s + i as f64 * 1e-8))
        .collect();
    assert_eq!(taus.len(), 10_000);
    let bps = breakpoints_of(&many(&taus, one), 40.0);
    assert_bounded_and_sorted(&bps, 40.0);
    assert_eq!(bps.len(), 2000);
    for (bp, start) in bps.iter().zip(&starts) {
        assert_eq!(bp, start, "a cluster keeps its earliest point");
    }
    // The same delays with phi jumping at 0: level 1 is a jump of y', never merged (its cost
    // does not shrink with the distance), so the budget holds the earliest 2,000 delays.
    let bps = breakpoints_of(&many(&taus, jump), 40.0);
    assert_eq!(bps.len(), 2000);
    assert_eq!(&bps[..5], &taus[..5]);
    assert_eq!(bps[1999], taus[1999]);
}

#[test]
fn many_constant_delays_reach_higher_levels_when_level_one_merges() {
    // 400 distinct delays in 8 groups, 2e-5 apart within a group (above R_1 = 1.7e-7, below
    // R_2 = 2.4e-4): level 1, in [0.1, 0.171), keeps its 400 points; level 2, in
    // [0.2, 0.342), merges its 80,200 sums into clusters of R_2, and every point kept stays
    // a sum of two delays (the earliest of its cluster).
    let taus: Vec<f64> = (0..400)
        .map(|k| 0.1 + 0.01 * (k / 50) as f64 + 2e-5 * (k % 50) as f64)
        .collect();
    let bps = breakpoints_of(&many(&taus, one), 10.0);
    assert_bounded_and_sorted(&bps, 10.0);
    let level_1 = bps.iter().filter(|&&t| t < 0.2).count();
    assert_eq!(level_1, 400);
    let level_2: Vec<f64> = bps
        .iter()
        .copied()
        .filter(|&t| (0.2..0.3).contains(&t))
        .collect();
    assert!(
        !level_2.is_empty() && level_2.len() < 400,
        "{}",
        level_2.len()
    );
    for &t in &level_2 {
        let is_sum = taus
            .iter()
            .any(|&a| taus.iter().any(|&b| (a + b - t).abs() < 1e-15));
        assert!(is_sum, "{t} is not tau_a + tau_b");
    }
}

/// u' = -0.1 mean_k u(t - tau_k(t)) with tau_k(t) = c_k + 0.05 sin(t + k).
struct ManyVarying {
    c: Vec<f64>,
}

impl ManyVarying {
    fn tau(&self, k: usize, t: f64) -> f64 {
        self.c[k] + 0.05 * (t + k as f64).sin()
    }
}

impl DdeSystem for ManyVarying {
    fn dim(&self) -> usize {
        1
    }
    fn delayed_components(&self) -> &[usize] {
        &[0]
    }
    fn delay_count(&self) -> usize {
        self.c.len()
    }
    fn delays(&self, t: f64, out: &mut [f64]) {
        for (k, o) in out.iter_mut().enumerate() {
            *o = self.tau(k, t);
        }
    }
    fn delay(&self, k: usize, t: f64, _scratch: &mut [f64]) -> f64 {
        self.tau(k, t)
    }
    fn max_delay(&self) -> f64 {
        0.35
    }
    fn constant_delay(&self) -> bool {
        false
    }
    fn rhs(&self, _t: f64, _y: &[f64], z: &[f64], dy: &mut [f64]) {
        dy[0] = -0.1 * z.iter().sum::<f64>() / z.len() as f64;
    }
    fn history(&self, _t: f64, y: &mut [f64]) {
        y[0] = 1.0;
    }
}

#[test]
fn a_few_hundred_time_varying_delays_give_a_bounded_set_of_roots() {
    let c: Vec<f64> = (0..300).map(|k| 0.1 + 0.2 * k as f64 / 300.0).collect();
    let sys = ManyVarying { c };
    let bps = breakpoints_of(&sys, 20.0);
    assert_bounded_and_sorted(&bps, 20.0);
    // Below 0.1 (every tau >= 0.05, so 2 tau > 0.1) all points are level 1: roots of
    // t - tau_k(t) = 0 for some k, to the bisection's few ulps.
    let level_1: Vec<f64> = bps.iter().copied().filter(|&t| t < 0.1).collect();
    assert!(!level_1.is_empty());
    for &t in &level_1 {
        let root = (0..300).any(|k| (t - sys.tau(k, t)).abs() < 1e-13);
        assert!(root, "{t} is not a level-1 root");
    }
    // And the tree went past level 1.
    assert!(
        bps.iter().any(|&t| t > 0.45),
        "only level 1: {:?}",
        bps.last()
    );
}

#[test]
fn read_lists_of_the_wrong_shape_are_named_in_the_message() {
    let msg = |r: Result<DelayedReads, scalecert::sim::dde::SimError>| {
        r.expect_err("rejected").to_string()
    };
    assert_eq!(
        msg(DelayedReads::new(3, vec![1, 2], vec![0, 1])),
        "invalid integration setup: delayed_reads: the offsets must start at 0 (one per delay, \
         and one more)"
    );
    assert_eq!(
        msg(DelayedReads::new(3, vec![0, 2, 1], vec![0, 1])),
        "invalid integration setup: delayed_reads: the offsets must not decrease and must end \
         at the number of reads, 2"
    );
    assert_eq!(
        msg(DelayedReads::from_lists(3, &[vec![0, 1], vec![3]])),
        "invalid integration setup: delayed_reads: tau_2 reads position 3, not below the 3 \
         delayed components"
    );
    assert_eq!(
        msg(DelayedReads::from_lists(3, &[vec![2, 1]])),
        "invalid integration setup: delayed_reads: the positions tau_1 reads must be \
         ascending and distinct, found 2 then 1"
    );
    // Lists that do not match the system.
    let mut sys = uncoupled(vec![1.0; 3], vec![0.1, 0.2, 0.3], one, Layout::Own);
    sys.reads = Some(DelayedReads::from_lists(3, &[[0u32], [1]]).expect("valid"));
    let mut obs = |_: &StepView<'_>| ControlFlow::Continue(());
    let settings = DdeSettings::new(0.0, 1.0);
    let err = integrate(&sys, &settings, &mut obs, None).expect_err("rejected");
    assert_eq!(
        err.to_string(),
        "invalid integration setup: delayed_reads has lists for 2 delays, but delay_count is 3"
    );
    sys.reads = Some(DelayedReads::from_lists(4, &[[0u32], [1], [3]]).expect("valid"));
    let err = integrate(&sys, &settings, &mut obs, None).expect_err("rejected");
    assert_eq!(
        err.to_string(),
        "invalid integration setup: delayed_reads indexes 4 delayed components, but \
         delayed_components lists 3"
    );
}

#[test]
fn history_memory_of_a_per_read_system_does_not_grow_with_the_horizon() {
    // u_c' = -(pi/2) u_c(t - 1), each of 2,000 components reading only itself at its own
    // (equal) delay, with phi_c = sin(pi t / 2): the periodic solution keeps the steps
    // steady, so the ring holds one delay window's steps whatever the horizon.
    fn sine(t: f64) -> f64 {
        (std::f64::consts::FRAC_PI_2 * t).sin()
    }
    let n = 2000;
    let sys = uncoupled(
        vec![std::f64::consts::FRAC_PI_2; n],
        vec![1.0; n],
        sine,
        Layout::Own,
    );
    let stats = |t_end: f64| {
        let mut obs = |_: &StepView<'_>| ControlFlow::Continue(());
        integrate(&sys, &DdeSettings::new(0.0, t_end), &mut obs, None).expect("integrates")
    };
    let (short, long) = (stats(10.0), stats(100.0));
    assert!(long.steps > 5 * short.steps, "{short:?} {long:?}");
    assert!(long.history_peak_steps <= short.history_peak_steps + 2);
    assert!(long.history_peak_bytes <= short.history_peak_bytes + 2 * (5 * n * 8 + 64));
    // Each held step costs 5 coefficients per delayed component, and the ring holds the
    // steps of one delay window (the first, where the steps are shortest), far fewer than all.
    let per_step = 5 * n * 8;
    assert!(long.history_peak_bytes >= long.history_peak_steps * per_step);
    assert!(long.history_peak_bytes <= (long.history_peak_steps + 1) * (per_step + 64));
    assert!(long.history_peak_steps < long.steps / 20, "{long:?}");
}
