//! The delay-differential integrator against exact solutions: the method of steps in exact
//! rational arithmetic for y' = -y(t - tau) and u' = -u(t - 1/3) - u(t - 1/5), and
//! manufactured smooth solutions.

use std::ops::ControlFlow;

use scalecert::sim::dde::DdeSystem;
use scalecert::sim::dde::{integrate, DdeSettings, StepView};

use crate::util::dde::Scalar;

// ---------------------------------------------------------------------------------------------
// Exact rationals and the method of steps.

/// A rational n/d in lowest terms, d > 0 (i128: the denominators below stay under 10^10).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Q(i128, i128);

fn gcd(a: i128, b: i128) -> i128 {
    if b == 0 {
        a.abs()
    } else {
        gcd(b, a % b)
    }
}

impl Q {
    fn new(n: i128, d: i128) -> Q {
        let g = gcd(n, d).max(1) * d.signum();
        Q(n / g, d / g)
    }
    fn add(self, o: Q) -> Q {
        Q::new(self.0 * o.1 + o.0 * self.1, self.1 * o.1)
    }
    fn mul(self, o: Q) -> Q {
        Q::new(self.0 * o.0, self.1 * o.1)
    }
    fn f64(self) -> f64 {
        self.0 as f64 / self.1 as f64
    }
}

/// Polynomial in the local variable x in [0, 1], coefficients of x^0, x^1, ...
type Poly = Vec<Q>;

fn eval(p: &Poly, x: Q) -> Q {
    p.iter().rev().fold(Q(0, 1), |acc, &c| acc.mul(x).add(c))
}

/// The method of steps for u'(t) = -sum_m u(t - lag_m d), u(0) = 1, u(t) = before for t < 0,
/// on the grid of width d: u(t) = U_j((t - j d) / d) on [j d, (j + 1) d] with
/// U_j(x) = U_{j-1}(1) - d int_0^x sum_m U_{j - lag_m}(x') dx' (U_j = before for j < 0).
/// Exact because each U_j is a polynomial with rational coefficients.
fn method_of_steps(lags: &[usize], d: Q, before: Q, intervals: usize) -> Vec<Poly> {
    let mut pieces: Vec<Poly> = Vec::with_capacity(intervals);
    let mut start = Q(1, 1);
    for j in 0..intervals {
        let mut sum: Poly = Vec::new();
        for &lag in lags {
            let piece = if j >= lag {
                pieces[j - lag].clone()
            } else {
                vec![before]
            };
            if sum.len() < piece.len() {
                sum.resize(piece.len(), Q(0, 1));
            }
            for (s, c) in sum.iter_mut().zip(piece) {
                *s = s.add(c);
            }
        }
        let mut u = vec![start];
        for (i, c) in sum.into_iter().enumerate() {
            u.push(Q(-1, 1).mul(d).mul(c).mul(Q(1, i as i128 + 1)));
        }
        start = eval(&u, Q(1, 1));
        pieces.push(u);
    }
    pieces
}

/// The exact values u(d), u(2 d), ..., u(intervals d).
fn grid_values(pieces: &[Poly]) -> Vec<Q> {
    pieces.iter().map(|p| eval(p, Q(1, 1))).collect()
}

/// The exact solution at t in [0, intervals d], in f64 (Horner on the rounded coefficients).
fn exact_at(pieces: &[Poly], d: f64, t: f64) -> f64 {
    let j = ((t / d).floor() as usize).min(pieces.len() - 1);
    let x = t / d - j as f64;
    pieces[j].iter().rev().fold(0.0, |acc, c| acc * x + c.f64())
}

#[test]
fn lead_values_for_unit_delay_with_constant_history_are_the_method_of_steps_values() {
    // y' = -y(t - 1), y = 1 for t <= 0: y(5) = sum_{k<=5} (-1)^k (6-k)^k / k! = 19/120.
    let values = grid_values(&method_of_steps(&[1], Q(1, 1), Q(1, 1), 10));
    assert_eq!(values[0], Q(0, 1)); // y(1) = 1 - 1
    assert_eq!(values[1], Q(-1, 2)); // y(2) = 1 - 2 + 1/2
    assert_eq!(values[4], Q(19, 120));
    assert_eq!(values[9], Q(10493, 518400));
}

#[test]
fn lead_value_for_two_delays_with_a_jump_is_the_method_of_steps_value() {
    // u' = -u(t - 1/3) - u(t - 1/5), u = 0 before 0, u(0) = 1: grid 1/15, lags 5 and 3.
    // (Integrated in two_delays_with_a_jump_match_the_method_of_steps below.)
    let values = grid_values(&method_of_steps(&[5, 3], Q(1, 15), Q(0, 1), 15));
    assert_eq!(values[2], Q(1, 1)); // u = 1 until the first delayed jump arrives at 1/5
    assert_eq!(values[14], Q(-8407, 243000));
}

// ---------------------------------------------------------------------------------------------
// y' = -a y(t - tau).

/// (t, y) at every accepted step end, and the largest dense-output error against `exact`
/// at 4 interior points of every step.
fn run(
    sys: &dyn DdeSystem,
    settings: &DdeSettings,
    exact: &dyn Fn(f64) -> f64,
) -> (Vec<(f64, f64)>, f64) {
    let mut ends = Vec::new();
    let mut dense_err: f64 = 0.0;
    let mut obs = |v: &StepView<'_>| {
        ends.push((v.t(), v.y()[0]));
        for q in 1..=4 {
            let s = v.t_prev() + v.h() * q as f64 / 5.0;
            dense_err = dense_err.max((v.dense_component(s, 0) - exact(s)).abs());
        }
        ControlFlow::Continue(())
    };
    integrate(sys, settings, &mut obs, None).expect("integration succeeds");
    (ends, dense_err)
}

#[test]
fn unit_delay_constant_history_matches_the_method_of_steps_at_every_integer() {
    let pieces = method_of_steps(&[1], Q(1, 1), Q(1, 1), 10);
    let exact = grid_values(&pieces);
    let sys = Scalar::linear(1.0, 1.0, |_| 1.0);
    let settings = DdeSettings::new(0.0, 10.0).with_tolerances(1e-10, 1e-12);
    let (ends, dense_err) = run(&sys, &settings, &|t| exact_at(&pieces, 1.0, t));
    // Breakpoints 1..6 and t_end are step ends; 7..9 need not be, compare those by dense output.
    for k in (1..=6).chain([10]) {
        let &(_, y) = ends
            .iter()
            .find(|(t, _)| *t == k as f64)
            .expect("integer breakpoint is a step end");
        // DOPRI5 keeps the local error near rtol |y| + atol per step; the solution is bounded
        // by 1 and not growing, so a few hundred steps accumulate well under 1e-9.
        assert!((y - exact[k - 1].f64()).abs() < 1e-9, "y({k}) = {y}");
    }
    // The 4th-order continuous extension is one order less accurate than the step values,
    // but at these step sizes (<= 0.1) still within 1e-9.
    assert!(dense_err < 1e-9, "dense output error {dense_err:e}");
}

#[test]
fn jump_of_the_history_at_t0_is_integrated_exactly() {
    // u' = -u(t - 1/3), u = 0 before 0, u(0) = 1: u = 1 on [0, 1/3], 2/3 at 2/3, 7/18 at 1.
    let pieces = method_of_steps(&[1], Q(1, 3), Q(0, 1), 9);
    let exact = grid_values(&pieces);
    assert_eq!(exact[1], Q(2, 3));
    assert_eq!(exact[2], Q(7, 18));
    let sys = Scalar::linear(1.0, 1.0 / 3.0, Scalar::jump);
    let settings = DdeSettings::new(0.0, 3.0).with_tolerances(1e-10, 1e-12);
    let (ends, dense_err) = run(&sys, &settings, &|t| exact_at(&pieces, 1.0 / 3.0, t));
    for (k, value) in exact.iter().enumerate().take(6) {
        let tk = (k + 1) as f64 * (1.0 / 3.0);
        let &(_, y) = ends
            .iter()
            .find(|(t, _)| *t == tk)
            .expect("breakpoint is a step end");
        // As above; a wrong side of the jump at a breakpoint would be an O(h) error instead.
        assert!(
            (y - value.f64()).abs() < 1e-9,
            "u({tk}) = {y}, exact {}",
            value.f64()
        );
    }
    let last = ends.last().expect("steps").1;
    assert!((last - exact[8].f64()).abs() < 1e-9);
    assert!(dense_err < 1e-9, "dense output error {dense_err:e}");
}

#[test]
fn periodic_solution_of_the_critical_delay_equation_stays_accurate_over_a_long_horizon() {
    // y' = -(pi/2) y(t - 1) has the solution sin(pi t / 2) (its characteristic roots +-i pi/2
    // are simple, so errors grow at most linearly): at rtol 1e-10 over 100 delays, < 1e-7.
    let exact = |t: f64| (std::f64::consts::FRAC_PI_2 * t).sin();
    let settings = DdeSettings::new(0.0, 100.0).with_tolerances(1e-10, 1e-12);
    let critical = Scalar::linear(std::f64::consts::FRAC_PI_2, 1.0, exact);
    let (ends, dense_err) = run(&critical, &settings, &exact);
    let worst = ends
        .iter()
        .map(|&(t, y)| (y - exact(t)).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-7, "max error {worst:e}");
    assert!(dense_err < 1e-7, "dense output error {dense_err:e}");
}

// ---------------------------------------------------------------------------------------------
// u' = -u(t - 1/3) - u(t - 1/5): two delays.

/// u' = -u(t - 1/3) - u(t - 1/5), u = 0 before 0 and u(0) = 1.
struct TwoDelays;

impl DdeSystem for TwoDelays {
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
        out[0] = 1.0 / 3.0;
        out[1] = 1.0 / 5.0;
    }
    fn max_delay(&self) -> f64 {
        1.0 / 3.0
    }
    fn constant_delay(&self) -> bool {
        true
    }
    fn rhs(&self, _t: f64, _y: &[f64], z: &[f64], dy: &mut [f64]) {
        dy[0] = -z[0] - z[1];
    }
    fn history(&self, t: f64, y: &mut [f64]) {
        y[0] = if t < 0.0 { 0.0 } else { 1.0 };
    }
}

#[test]
fn two_delays_with_a_jump_match_the_method_of_steps() {
    // On the grid 1/15 the delays are lags 5 and 3; u(1) = -8407/243000 (checked above).
    let pieces = method_of_steps(&[5, 3], Q(1, 15), Q(0, 1), 30);
    let exact = grid_values(&pieces);
    let settings = DdeSettings::new(0.0, 2.0).with_tolerances(1e-10, 1e-12);
    let (ends, dense_err) = run(&TwoDelays, &settings, &|t| exact_at(&pieces, 1.0 / 15.0, t));
    // The breakpoints below 1 are k/15 for k in {3, 5, 6, 8, 9, 10, 11, 12, 13, 14} (sums
    // i/3 + j/5); at each, a step ends and the value is the exact one. A jump read from the
    // wrong side, or a missed breakpoint, would be an O(h) or O(h^2) error instead of ~1e-11.
    for k in [3, 5, 6, 8, 9, 10, 11, 12, 13, 14] {
        let tk = k as f64 / 15.0;
        let &(_, y) = ends
            .iter()
            .find(|(t, _)| (t - tk).abs() < 1e-14)
            .expect("breakpoint is a step end");
        let value = exact[k - 1].f64();
        assert!((y - value).abs() < 1e-9, "u({k}/15) = {y}, exact {value}");
    }
    let u1 = ends
        .iter()
        .find(|(t, _)| (t - 1.0).abs() < 1e-14)
        .map(|&(_, y)| y)
        .expect("1 = 3 (1/3) = 5 (1/5) is a breakpoint and a step end");
    let err1 = (u1 - (-8407.0 / 243000.0)).abs();
    // Measured: 2.8e-17 at u(1), 1.7e-12 at the worst step end, 3.0e-11 dense, 63 steps.
    assert!(err1 < 1e-9, "u(1) = {u1}, error {err1:e}");
    let last = ends.last().expect("steps").1;
    assert!((last - exact[29].f64()).abs() < 1e-9, "u(2) = {last}");
    assert!(dense_err < 1e-9, "dense output error {dense_err:e}");
}
