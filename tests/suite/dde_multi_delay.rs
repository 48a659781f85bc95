//! Several delays: breakpoints as sums of the delays, equal delays against the one-delay
//! problem, the breakpoint cap, time-varying delays, and the error messages.

use std::ops::ControlFlow;

use scalecert::sim::dde::DdeSystem;
use scalecert::sim::dde::{integrate, DdeSettings, Integrator, StepView};

use crate::util::dde::Scalar;

/// u' = -sum_k a_k u(t - tau_k) with constant delays, u = 0 before 0 and u(0) = 1.
struct Constant {
    a: Vec<f64>,
    taus: Vec<f64>,
}

impl DdeSystem for Constant {
    fn dim(&self) -> usize {
        1
    }
    fn delayed_components(&self) -> &[usize] {
        &[0]
    }
    fn delay_count(&self) -> usize {
        self.taus.len()
    }
    fn delays(&self, _t: f64, out: &mut [f64]) {
        out.copy_from_slice(&self.taus);
    }
    fn max_delay(&self) -> f64 {
        self.taus.iter().copied().fold(0.0, f64::max)
    }
    fn constant_delay(&self) -> bool {
        true
    }
    fn rhs(&self, _t: f64, _y: &[f64], z: &[f64], dy: &mut [f64]) {
        dy[0] = -self.a.iter().zip(z).map(|(a, z)| a * z).sum::<f64>();
    }
    fn history(&self, t: f64, y: &mut [f64]) {
        y[0] = if t < 0.0 { 0.0 } else { 1.0 };
    }
}

/// Every accepted step end (t, y).
fn step_ends(sys: &dyn DdeSystem, settings: &DdeSettings) -> Vec<(f64, f64)> {
    let mut ends = Vec::new();
    let mut obs = |v: &StepView<'_>| {
        ends.push((v.t(), v.y()[0]));
        ControlFlow::Continue(())
    };
    integrate(sys, settings, &mut obs, None).expect("integration succeeds");
    ends
}

fn breakpoints(sys: &dyn DdeSystem, t0: f64, t_end: f64) -> Vec<f64> {
    let settings = DdeSettings::new(t0, t_end);
    Integrator::new(sys, &settings)
        .expect("valid setup")
        .breakpoints()
        .to_vec()
}

/// The distinct values n = 5 i + 3 j < limit with 1 <= i + j <= 6: t = n / 15 = i/3 + j/5.
fn sums_of_thirds_and_fifths(limit: usize) -> Vec<usize> {
    let mut n: Vec<usize> = (0..=6)
        .flat_map(|i| (0..=6 - i).map(move |j| (i, j)))
        .filter(|&(i, j)| i + j >= 1)
        .map(|(i, j)| 5 * i + 3 * j)
        .filter(|&n| n < limit)
        .collect();
    n.sort_unstable();
    n.dedup();
    n
}

#[test]
fn breakpoints_of_two_constant_delays_are_their_sums_up_to_order_six() {
    let sys = Constant {
        a: vec![1.0, 1.0],
        taus: vec![1.0 / 3.0, 1.0 / 5.0],
    };
    // Below 1: 3/15 = 1/5, 5/15 = 1/3, 6/15 = 2/5, 8/15 = 1/3 + 1/5, ..., 14/15.
    let below_one = sums_of_thirds_and_fifths(15);
    assert_eq!(below_one, [3, 5, 6, 8, 9, 10, 11, 12, 13, 14]);
    // Up to 3: the order cap leaves out e.g. 8/3 = 8 (1/3) = 5 (1/3) + 5 (1/5), and 1 = 3 (1/3)
    // = 5 (1/5) appears once.
    let expected = sums_of_thirds_and_fifths(45);
    assert!(!expected.contains(&40) && expected.contains(&15));
    let bps = breakpoints(&sys, 0.0, 3.0);
    assert_eq!(bps.len(), expected.len(), "{bps:?}");
    for (&bp, &n) in bps.iter().zip(&expected) {
        // Each is a sum of at most 6 rounded delays: within a few ulps of n / 15.
        assert!((bp - n as f64 / 15.0).abs() < 1e-14, "{bp} vs {n}/15");
    }
    // And each is an exact step end.
    let ends = step_ends(
        &sys,
        &DdeSettings::new(0.0, 3.0).with_tolerances(1e-8, 1e-10),
    );
    for bp in bps {
        assert!(
            ends.iter().any(|&(t, _)| t == bp),
            "breakpoint {bp} is not a step end"
        );
    }
}

#[test]
fn two_equal_delays_are_the_one_delay_problem_with_the_doubled_coefficient() {
    // u' = -u(t - 0.3) - u(t - 0.3) is u' = -2 u(t - 0.3): both blocks of z hold the same
    // value, -z_1 - z_2 = -2 z_1 exactly in floating point, and the breakpoints coincide,
    // so the two integrations do the same arithmetic and agree bit for bit.
    let two = Constant {
        a: vec![1.0, 1.0],
        taus: vec![0.3, 0.3],
    };
    // u' = -2 u(t - 0.3), the same history, written with the one-delay defaults of the trait.
    let one = Scalar::linear(2.0, 0.3, Scalar::jump);
    assert_eq!(breakpoints(&two, 0.7, 5.0), breakpoints(&one, 0.7, 5.0));
    let settings = DdeSettings::new(0.0, 3.0).with_tolerances(1e-10, 1e-12);
    let ends_two = step_ends(&two, &settings);
    let ends_one = step_ends(&one, &settings);
    assert_eq!(ends_two, ends_one);
    // The one-delay problem itself: u = 1 on [0, 0.3] (the delayed value is the history 0),
    // then u' = -2, so u(0.6) = 0.4 (a polynomial of degree 1: the step is exact).
    let at = ends_one
        .iter()
        .find(|(t, _)| (t - 0.6).abs() < 1e-15)
        .expect("0.6 is a step end");
    assert!((at.1 - 0.4).abs() < 1e-13, "u(0.6) = {}", at.1);
}

#[test]
fn breakpoints_of_many_delays_are_capped_at_the_earliest_two_thousand() {
    // 8 delays 0.5 + 0.1 sqrt(p), p prime: 1 and the sqrt(p) are linearly independent over
    // the rationals, so the C(14, 6) - 1 = 3002 sums of order <= 6 are distinct (and all
    // below t_end).
    let taus: Vec<f64> = [2.0_f64, 3.0, 5.0, 7.0, 11.0, 13.0, 17.0, 19.0]
        .iter()
        .map(|p| 0.5 + 0.1 * p.sqrt())
        .collect();
    let sys = Constant {
        a: vec![0.1; 8],
        taus: taus.clone(),
    };
    let bps = breakpoints(&sys, 0.0, 100.0);
    // Brute force, independently of the integrator's enumeration: every count vector
    // (j_1..j_8) in 0..=6 with 1 <= sum j_k <= 6.
    let mut all = Vec::new();
    for code in 0..7usize.pow(8) {
        let mut rest = code;
        let mut order = 0;
        let mut t = 0.0;
        for tau in &taus {
            let j = rest % 7;
            rest /= 7;
            order += j;
            t += j as f64 * tau;
        }
        if (1..=6).contains(&order) {
            all.push(t);
        }
    }
    all.sort_by(f64::total_cmp);
    assert_eq!(all.len(), 3002);
    assert_eq!(bps.len(), 2000);
    for (bp, t) in bps.iter().zip(&all) {
        // The two sums add the same terms in different orders: a few ulps apart.
        assert!((bp - t).abs() < 1e-13, "{bp} vs {t}");
    }
    // 20 such delays: C(26, 6) - 1 = 230229 sums, so the enumeration has to discard points
    // on the way; the reference lists every count vector by recursion, without pruning.
    let primes = [
        2.0_f64, 3.0, 5.0, 7.0, 11.0, 13.0, 17.0, 19.0, 23.0, 29.0, 31.0, 37.0, 41.0, 43.0, 47.0,
        53.0, 59.0, 61.0, 67.0, 71.0,
    ];
    let taus: Vec<f64> = primes.iter().map(|p| 0.5 + 0.01 * p.sqrt()).collect();
    fn every_sum(taus: &[f64], offset: f64, order: usize, out: &mut Vec<f64>) {
        match taus.split_first() {
            None if order > 0 => out.push(offset),
            None => {}
            Some((tau, rest)) => {
                for j in 0..=6 - order {
                    every_sum(rest, offset + j as f64 * tau, order + j, out);
                }
            }
        }
    }
    let mut all = Vec::new();
    every_sum(&taus, 0.0, 0, &mut all);
    all.sort_by(f64::total_cmp);
    assert_eq!(all.len(), 230_229);
    let sys = Constant {
        a: vec![0.01; 20],
        taus,
    };
    let bps = breakpoints(&sys, 0.0, 100.0);
    assert_eq!(bps.len(), 2000);
    for (bp, t) in bps.iter().zip(&all) {
        assert!((bp - t).abs() < 1e-13, "{bp} vs {t}");
    }
}

/// y = sin t with tau_1(t) = 0.5 + 0.25 sin t and tau_2 = 0.3 (declared time-varying):
/// y' = cos t - (z_1 - sin(t - tau_1)) - 0.5 (z_2 - sin(t - tau_2)), exact on sin.
struct TwoVarying;

fn tau_1(t: f64) -> f64 {
    0.5 + 0.25 * t.sin()
}

impl DdeSystem for TwoVarying {
    fn dim(&self) -> usize {
        1
    }
    fn delayed_components(&self) -> &[usize] {
        &[0]
    }
    fn delay_count(&self) -> usize {
        2
    }
    fn delays(&self, t: f64, out: &mut [f64]) {
        out[0] = tau_1(t);
        out[1] = 0.3;
    }
    fn max_delay(&self) -> f64 {
        0.75
    }
    fn constant_delay(&self) -> bool {
        false
    }
    fn rhs(&self, t: f64, _y: &[f64], z: &[f64], dy: &mut [f64]) {
        dy[0] = t.cos() - (z[0] - (t - tau_1(t)).sin()) - 0.5 * (z[1] - (t - 0.3).sin());
    }
    fn history(&self, t: f64, y: &mut [f64]) {
        y[0] = t.sin();
    }
}

#[test]
fn time_varying_delays_propagate_breakpoints_along_each_delay() {
    let bps = breakpoints(&TwoVarying, 0.0, 2.0);
    // Level 1: 0.3 and xi with xi - tau_1(xi) = 0; level 2 mixes them: 0.6, and the points
    // reached from 0.3 along tau_1 and from xi along tau_2 (= xi + 0.3).
    let xi = bps
        .iter()
        .copied()
        .find(|&t| (t - tau_1(t)).abs() < 1e-13)
        .expect("first crossing of tau_1");
    assert!(xi > 0.5 && xi < 0.75, "xi = {xi}");
    for want in [0.3, 0.6, xi + 0.3] {
        assert!(
            bps.iter().any(|&t| (t - want).abs() < 1e-13),
            "{want} missing from {bps:?}"
        );
    }
    assert!(bps.iter().any(|&t| (t - tau_1(t) - 0.3).abs() < 1e-13));
    // Every breakpoint comes from an earlier one (or t0) along one of the delays.
    for (n, &t) in bps.iter().enumerate() {
        let from_earlier =
            |s: f64| s.abs() < 1e-13 || bps[..n].iter().any(|&p| (s - p).abs() < 1e-12);
        assert!(
            from_earlier(t - tau_1(t)) || from_earlier(t - 0.3),
            "{t} has no parent"
        );
    }
    assert!(bps.windows(2).all(|w| w[0] < w[1]));
    // The manufactured solution is reproduced: at rtol 1e-10 the global error stays ~1e-10.
    let settings = DdeSettings::new(0.0, 10.0).with_tolerances(1e-10, 1e-12);
    let ends = step_ends(&TwoVarying, &settings);
    let worst = ends
        .iter()
        .map(|&(t, y)| (y - t.sin()).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-8, "max error {worst:e}");
}

#[test]
fn a_short_second_delay_triggers_the_iteration_inside_the_step() {
    // tau_2 = 1e-3 is far below the steps (~0.05 at this tolerance), so y(t - tau_2) lies in
    // the step being taken; only the in-step iteration keeps the error near the tolerance.
    struct Short;
    impl DdeSystem for Short {
        fn dim(&self) -> usize {
            1
        }
        fn delayed_components(&self) -> &[usize] {
            &[0]
        }
        fn delay_count(&self) -> usize {
            2
        }
        fn delays(&self, _t: f64, out: &mut [f64]) {
            out[0] = 1.0;
            out[1] = 1e-3;
        }
        fn max_delay(&self) -> f64 {
            1.0
        }
        fn constant_delay(&self) -> bool {
            true
        }
        fn rhs(&self, t: f64, _y: &[f64], z: &[f64], dy: &mut [f64]) {
            dy[0] = t.cos() - 5.0 * (z[1] - (t - 1e-3).sin()) + (z[0] - (t - 1.0).sin());
        }
        fn history(&self, t: f64, y: &mut [f64]) {
            y[0] = t.sin();
        }
    }
    let settings = DdeSettings::new(0.0, 5.0).with_tolerances(1e-8, 1e-10);
    let ends = step_ends(&Short, &settings);
    let worst = ends
        .iter()
        .map(|&(t, y)| (y - t.sin()).abs())
        .fold(0.0, f64::max);
    // Measured: 2.2e-8 (60 steps); with the iteration switched off the extrapolated value of
    // y(t - tau_2) inside the step is not seen by the error estimate and the error is 1.0e-5.
    assert!(worst < 2e-7, "max error {worst:e}");
}

#[test]
fn a_second_delay_out_of_range_and_no_delay_at_all_are_named_in_the_message() {
    let settings = DdeSettings::new(0.0, 1.0);
    let mut obs = |_: &StepView<'_>| ControlFlow::Continue(());
    let long = Constant {
        a: vec![1.0, 1.0],
        taus: vec![0.5, 2.0],
    };
    struct Liar(Constant);
    impl DdeSystem for Liar {
        fn dim(&self) -> usize {
            1
        }
        fn delayed_components(&self) -> &[usize] {
            &[0]
        }
        fn delay_count(&self) -> usize {
            self.0.delay_count()
        }
        fn delays(&self, t: f64, out: &mut [f64]) {
            self.0.delays(t, out);
        }
        fn max_delay(&self) -> f64 {
            1.0
        }
        fn constant_delay(&self) -> bool {
            true
        }
        fn rhs(&self, t: f64, y: &[f64], z: &[f64], dy: &mut [f64]) {
            self.0.rhs(t, y, z, dy);
        }
        fn history(&self, t: f64, y: &mut [f64]) {
            self.0.history(t, y);
        }
    }
    let err = integrate(&Liar(long), &settings, &mut obs, None).unwrap_err();
    assert_eq!(
        err.to_string(),
        "invalid integration setup: the delay tau_2(t) = 2 at t = 0 is outside [0, tau_max = 1]"
    );
    let none = Liar(Constant {
        a: vec![],
        taus: vec![],
    });
    let err = integrate(&none, &settings, &mut obs, None).unwrap_err();
    assert_eq!(
        err.to_string(),
        "invalid integration setup: delay_count must be at least 1"
    );
}
