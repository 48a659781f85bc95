//! The integrator's contract: bounded history, breakpoints landed on exactly, dense output
//! consistent with the steps, the count of right-hand-side evaluations, early stops and
//! error paths with their messages.

use std::ops::ControlFlow;
use std::sync::atomic::AtomicBool;

use scalecert::sim::dde::DdeSystem;
use scalecert::sim::dde::{integrate, DdeSettings, SimError, StepView};

use crate::util::dde::Scalar;

/// n copies of y_i' = -(pi/2) y_i(t - tau) with histories
/// sin(pi t / 2 + i): for tau = 1 the exact solution is sin(pi t / 2 + i), periodic, so the
/// step sizes do not grow along the horizon.
struct Oscillators {
    n: usize,
    tau: f64,
    delayed: Vec<usize>,
}

impl Oscillators {
    fn new(n: usize, tau: f64) -> Self {
        Oscillators {
            n,
            tau,
            delayed: (0..n).collect(),
        }
    }
}

impl DdeSystem for Oscillators {
    fn dim(&self) -> usize {
        self.n
    }
    fn delayed_components(&self) -> &[usize] {
        &self.delayed
    }
    fn delays(&self, _t: f64, out: &mut [f64]) {
        out[0] = self.tau;
    }
    fn max_delay(&self) -> f64 {
        self.tau
    }
    fn constant_delay(&self) -> bool {
        true
    }
    fn rhs(&self, _t: f64, _y: &[f64], z: &[f64], dy: &mut [f64]) {
        for (d, z) in dy.iter_mut().zip(z) {
            *d = -std::f64::consts::FRAC_PI_2 * z;
        }
    }
    fn history(&self, t: f64, y: &mut [f64]) {
        for (i, y) in y.iter_mut().enumerate() {
            *y = (std::f64::consts::FRAC_PI_2 * t + i as f64).sin();
        }
    }
}

fn run_to_end(sys: &dyn DdeSystem, settings: &DdeSettings) -> scalecert::sim::dde::Stats {
    let mut obs = |_: &StepView<'_>| ControlFlow::Continue(());
    integrate(sys, settings, &mut obs, None).expect("integration succeeds")
}

#[test]
fn history_memory_does_not_grow_with_the_horizon() {
    // 10^4 delayed components over 10 and 100 delays: the ring holds the steps of one delay
    // window (+1), and the periodic solution keeps the step size steady, so the peaks agree
    // up to a few steps whatever the horizon.
    let sys = Oscillators::new(10_000, 1.0);
    let short = run_to_end(&sys, &DdeSettings::new(0.0, 10.0));
    let long = run_to_end(&sys, &DdeSettings::new(0.0, 100.0));
    assert!(long.steps > 8 * short.steps, "{short:?} {long:?}");
    assert!(
        long.history_peak_steps <= short.history_peak_steps + 2,
        "{short:?} {long:?}"
    );
    // Each held step costs 5 coefficients per delayed component.
    let per_step = 5 * 10_000 * 8;
    assert!(long.history_peak_bytes >= long.history_peak_steps * per_step);
    assert!(long.history_peak_bytes <= (long.history_peak_steps + 1) * (per_step + 64));
    // The window of one delay holds about steps / horizon + 1 steps, far fewer than all.
    assert!(long.history_peak_steps < long.steps / 20, "{long:?}");
}

#[test]
fn constant_delay_breakpoints_are_exact_step_ends() {
    let sys = Oscillators::new(1, 0.3);
    let t0 = 0.7;
    let settings = DdeSettings::new(t0, 5.0).with_tolerances(1e-6, 1e-9);
    let mut ends = Vec::new();
    let mut obs = |v: &StepView<'_>| {
        ends.push(v.t());
        ControlFlow::Continue(())
    };
    integrate(&sys, &settings, &mut obs, None).expect("integration succeeds");
    for k in 1..=6 {
        let bp = t0 + k as f64 * 0.3;
        assert!(
            ends.contains(&bp),
            "t0 + {k} tau = {bp} is not a step end: {ends:?}"
        );
    }
    assert_eq!(*ends.last().expect("steps"), 5.0);
}

#[test]
fn observer_sees_consecutive_steps_with_consistent_dense_output() {
    let sys = Oscillators::new(3, 1.0);
    let settings = DdeSettings::new(0.0, 5.0).with_tolerances(1e-8, 1e-10);
    struct Check {
        started: Option<(f64, Vec<f64>)>,
        last: Option<(f64, Vec<f64>)>,
        steps: usize,
    }
    impl scalecert::sim::dde::Observer for Check {
        fn start(&mut self, t0: f64, y0: &[f64]) {
            self.started = Some((t0, y0.to_vec()));
            self.last = Some((t0, y0.to_vec()));
        }
        fn step(&mut self, v: &StepView<'_>) -> ControlFlow<()> {
            let (t_last, y_last) = self.last.take().expect("start was called");
            assert_eq!(v.t_prev(), t_last);
            assert_eq!(v.y_prev(), &y_last[..]);
            let mut out = [0.0; 3];
            // theta = 1 gives r_1 + r_2 = y_prev + (y - y_prev): y up to one rounding.
            v.dense(v.t(), &mut out);
            for (a, b) in out.iter().zip(v.y()) {
                assert!((a - b).abs() <= 4.0 * f64::EPSILON * b.abs().max(1.0));
            }
            v.dense(v.t_prev(), &mut out);
            assert_eq!(&out[..], v.y_prev());
            self.last = Some((v.t(), v.y().to_vec()));
            self.steps += 1;
            ControlFlow::Continue(())
        }
    }
    let mut check = Check {
        started: None,
        last: None,
        steps: 0,
    };
    let stats = integrate(&sys, &settings, &mut check, None).expect("integration succeeds");
    let (t0, y0) = check.started.expect("start was called");
    assert_eq!(t0, 0.0);
    assert_eq!(y0, vec![0.0, 1f64.sin(), 2f64.sin()]);
    assert_eq!(check.steps, stats.steps);
}

#[test]
fn rhs_evaluations_follow_first_same_as_last() {
    // Every attempt costs 6 evaluations (k_2..k_7; k_1 is the previous k_7), plus f(t0), one
    // for the initial-step heuristic, and a fresh k_1 after each of the 6 breakpoints.
    let sys = Oscillators::new(2, 1.0);
    let stats = run_to_end(
        &sys,
        &DdeSettings::new(0.0, 20.0).with_tolerances(1e-9, 1e-12),
    );
    let attempts = stats.steps + stats.rejected_steps;
    assert_eq!(stats.rhs_evaluations, 6 * attempts + 2 + 6, "{stats:?}");
}

#[test]
fn zero_delay_extrapolates_the_last_step_and_solves_the_ode() {
    // tau = 0: y_1' = -(pi/2) y_1, y_1(0) = sin(1), an ODE: y_1 = sin(1) e^{-pi t / 2}. Every
    // delayed value is the extrapolated continuous extension of the last step (of order 4,
    // and the error estimate does not see its error), so require only 1e-6 at rtol 1e-8.
    let sys = Oscillators::new(2, 0.0);
    let settings = DdeSettings::new(0.0, 3.0).with_tolerances(1e-8, 1e-10);
    let mut worst: f64 = 0.0;
    let mut obs = |v: &StepView<'_>| {
        let exact = 1f64.sin() * (-std::f64::consts::FRAC_PI_2 * v.t()).exp();
        worst = worst.max((v.y()[1] - exact).abs());
        ControlFlow::Continue(())
    };
    integrate(&sys, &settings, &mut obs, None).expect("integration succeeds");
    assert!(worst < 1e-6, "error {worst:e}");
}

#[test]
fn observer_break_ends_early_without_error() {
    let sys = Oscillators::new(1, 1.0);
    let mut seen = 0;
    let mut obs = |_: &StepView<'_>| {
        seen += 1;
        if seen == 3 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    };
    let stats = integrate(&sys, &DdeSettings::new(0.0, 10.0), &mut obs, None).expect("ok");
    assert_eq!(stats.steps, 3);
}

#[test]
fn raised_cancel_flag_stops_with_its_time() {
    let sys = Oscillators::new(1, 1.0);
    let flag = AtomicBool::new(true);
    let mut obs = |_: &StepView<'_>| ControlFlow::Continue(());
    let err = integrate(&sys, &DdeSettings::new(0.0, 10.0), &mut obs, Some(&flag)).unwrap_err();
    assert_eq!(err, SimError::Cancelled { t: 0.0 });
    assert_eq!(err.to_string(), "integration cancelled at t = 0");
}

#[test]
fn step_limit_is_an_error_not_success() {
    let sys = Oscillators::new(1, 1.0);
    let settings = DdeSettings {
        max_steps: 5,
        ..DdeSettings::new(0.0, 10.0)
    };
    let mut obs = |_: &StepView<'_>| ControlFlow::Continue(());
    let err = integrate(&sys, &settings, &mut obs, None).unwrap_err();
    let SimError::MaxSteps { t, steps } = err.clone() else {
        panic!("expected MaxSteps, got {err:?}");
    };
    assert_eq!(steps, 5);
    assert!(t > 0.0 && t < 10.0);
    assert_eq!(
        err.to_string(),
        format!("reached the limit of 5 accepted steps at t = {t} before t_end")
    );
}

#[test]
fn bad_settings_are_named_in_the_message() {
    let sys = Oscillators::new(1, 1.0);
    let base = DdeSettings::new(0.0, 1.0);
    let cases = [
        (
            DdeSettings { rtol: 0.0, ..base },
            "rtol = 0 must be positive and finite",
        ),
        (
            DdeSettings { atol: -1.0, ..base },
            "atol = -1 must be non-negative and finite",
        ),
        (
            DdeSettings { t_end: 0.0, ..base },
            "t_end = 0 must be greater than t0 = 0",
        ),
        (
            DdeSettings { h_max: 0.0, ..base },
            "h_max = 0 must be positive",
        ),
        (
            DdeSettings {
                h_init: Some(f64::NAN),
                ..base
            },
            "h_init = NaN must be positive and finite",
        ),
        (
            DdeSettings {
                max_steps: 0,
                ..base
            },
            "max_steps must be at least 1",
        ),
    ];
    let mut obs = |_: &StepView<'_>| ControlFlow::Continue(());
    for (settings, message) in cases {
        let err = integrate(&sys, &settings, &mut obs, None).unwrap_err();
        assert_eq!(
            err.to_string(),
            format!("invalid integration setup: {message}")
        );
    }
}

#[test]
fn bad_systems_are_named_in_the_message() {
    let mut obs = |_: &StepView<'_>| ControlFlow::Continue(());
    let settings = DdeSettings::new(0.0, 1.0);
    let mut unsorted = Oscillators::new(3, 1.0);
    unsorted.delayed = vec![2, 1];
    let err = integrate(&unsorted, &settings, &mut obs, None).unwrap_err();
    assert_eq!(
        err.to_string(),
        "invalid integration setup: delayed_components must be ascending and distinct"
    );
    let mut outside = Oscillators::new(3, 1.0);
    outside.delayed = vec![0, 3];
    let err = integrate(&outside, &settings, &mut obs, None).unwrap_err();
    assert_eq!(
        err.to_string(),
        "invalid integration setup: delayed component 3 is not below the dimension 3"
    );
}

#[test]
fn delay_beyond_its_declared_maximum_is_reported() {
    let mut obs = |_: &StepView<'_>| ControlFlow::Continue(());
    // Declares tau_max = 1 but delays by 2.
    let liar = Scalar {
        max: 1.0,
        ..Scalar::linear(1.0, 2.0, |_| 1.0)
    };
    let err = integrate(&liar, &DdeSettings::new(0.0, 1.0), &mut obs, None).unwrap_err();
    assert_eq!(
        err.to_string(),
        "invalid integration setup: the delay tau(t) = 2 at t = 0 is outside [0, tau_max = 1]"
    );
}

#[test]
fn finite_time_blow_up_stops_with_an_error_near_the_singularity() {
    // y' = y^2 (no delayed component), y(0) = 1: y = 1 / (1 - t) blows up at t = 1.
    struct BlowUp;
    impl DdeSystem for BlowUp {
        fn dim(&self) -> usize {
            1
        }
        fn delayed_components(&self) -> &[usize] {
            &[]
        }
        fn delays(&self, _t: f64, out: &mut [f64]) {
            out[0] = 0.0;
        }
        fn max_delay(&self) -> f64 {
            0.0
        }
        fn constant_delay(&self) -> bool {
            true
        }
        fn rhs(&self, _t: f64, y: &[f64], _z: &[f64], dy: &mut [f64]) {
            dy[0] = y[0] * y[0];
        }
        fn history(&self, _t: f64, y: &mut [f64]) {
            y[0] = 1.0;
        }
    }
    let mut obs = |_: &StepView<'_>| ControlFlow::Continue(());
    let err = integrate(&BlowUp, &DdeSettings::new(0.0, 2.0), &mut obs, None).unwrap_err();
    match err {
        SimError::StepTooSmall { t, .. } | SimError::NonFinite { t } => {
            assert!((t - 1.0).abs() < 1e-3, "stopped at {t}")
        }
        other => panic!("expected a step-size failure, got {other:?}"),
    }
}

#[test]
fn delay_much_shorter_than_the_step_stays_within_tolerance() {
    // y' = cos t - 2 (z - sin(t - tau)) with z = y(t - tau), tau = 1e-3, history sin: the
    // solution is sin t. Steps (~0.1) are 100x the delay, so every delayed argument falls in
    // the current step; the overlap iteration makes it implicit, and the error stays at the
    // tolerance level (measured ~1.5e-9 at rtol 1e-8; extrapolation alone gave ~1e-6).
    let settings = DdeSettings::new(0.0, 10.0).with_tolerances(1e-8, 1e-10);
    let mut worst: f64 = 0.0;
    let mut obs = |v: &StepView<'_>| {
        worst = worst.max((v.y()[0] - v.t().sin()).abs());
        ControlFlow::Continue(())
    };
    let short = Scalar {
        f: Box::new(|t, _, z| t.cos() - 2.0 * (z - (t - 1e-3).sin())),
        ..Scalar::linear(0.0, 1e-3, f64::sin)
    };
    let stats = integrate(&short, &settings, &mut obs, None).expect("integration succeeds");
    assert!(worst < 2e-8, "error {worst:e}");
    // The steps are not limited by the delay.
    assert!(stats.steps < 200, "{stats:?}");
}
