//! Time-varying delay: a manufactured smooth solution, the observed order of convergence, and
//! the breakpoint chain xi_{k+1} - tau(xi_{k+1}) = xi_k.

use std::ops::ControlFlow;

use scalecert::sim::dde::DdeSystem;
use scalecert::sim::dde::{integrate, DdeSettings, Integrator, StepView};

/// y_0 = cos t (not delayed), y_1 = sin t (delayed), tau(t) = 0.5 + 0.25 sin t:
/// y_0' = -sin t + (z - sin(t - tau)),
/// y_1' = cos t + (z - sin(t - tau)) - (y_1 - sin t) + 0.5 (y_0 - cos t),
/// with z = y_1(t - tau(t)); every bracket vanishes on the exact solution, so it solves it.
struct Manufactured;

fn tau(t: f64) -> f64 {
    0.5 + 0.25 * t.sin()
}

impl DdeSystem for Manufactured {
    fn dim(&self) -> usize {
        2
    }
    fn delayed_components(&self) -> &[usize] {
        &[1]
    }
    fn delays(&self, t: f64, out: &mut [f64]) {
        out[0] = tau(t);
    }
    fn max_delay(&self) -> f64 {
        0.75
    }
    fn constant_delay(&self) -> bool {
        false
    }
    fn rhs(&self, t: f64, y: &[f64], z: &[f64], dy: &mut [f64]) {
        let defect = z[0] - (t - tau(t)).sin();
        dy[0] = -t.sin() + defect;
        dy[1] = t.cos() + defect - (y[1] - t.sin()) + 0.5 * (y[0] - t.cos());
    }
    fn history(&self, t: f64, y: &mut [f64]) {
        y[0] = t.cos();
        y[1] = t.sin();
    }
}

/// The largest error at step ends and of the dense output at step midpoints.
fn max_errors(settings: &DdeSettings) -> (f64, f64) {
    let mut at_ends: f64 = 0.0;
    let mut dense: f64 = 0.0;
    let mut obs = |v: &StepView<'_>| {
        let t = v.t();
        at_ends = at_ends.max((v.y()[0] - t.cos()).abs().max((v.y()[1] - t.sin()).abs()));
        let s = v.t_prev() + 0.5 * v.h();
        let mut out = [0.0; 2];
        v.dense(s, &mut out);
        dense = dense.max((out[0] - s.cos()).abs().max((out[1] - s.sin()).abs()));
        ControlFlow::Continue(())
    };
    integrate(&Manufactured, settings, &mut obs, None).expect("integration succeeds");
    (at_ends, dense)
}

#[test]
fn manufactured_solution_with_a_time_varying_delay_is_reproduced() {
    // At rtol 1e-10 (atol 1e-12) the local errors are ~1e-10 |y| and the system contracts
    // (the -(y_1 - sin t) term), so over 10 time units the error stays well below 1e-8.
    let settings = DdeSettings::new(0.0, 10.0).with_tolerances(1e-10, 1e-12);
    let (at_ends, dense) = max_errors(&settings);
    assert!(at_ends < 1e-8, "error at step ends {at_ends:e}");
    assert!(dense < 1e-8, "dense output error {dense:e}");
}

#[test]
fn fixed_steps_converge_at_order_five() {
    // Tolerances so loose that every attempt is accepted: the steps are h_max = 2^-m (exact
    // binary fractions; the breakpoints of this smooth problem only shorten a few steps).
    // tau >= 0.25 > h, so no delayed argument needs extrapolation. DOPRI5 is of order 5 and
    // its continuous extension of order 4 enters only through an integral, so the error
    // should fall by ~2^5 per halving; a least-squares slope in [4.5, 5.8] rules out order 4.
    let hs = [1.0 / 8.0, 1.0 / 16.0, 1.0 / 32.0, 1.0 / 64.0];
    let errors: Vec<f64> = hs
        .iter()
        .map(|&h| {
            let settings = DdeSettings::new(0.0, 4.0)
                .with_tolerances(1e6, 1e6)
                .with_h_max(h);
            max_errors(&settings).0
        })
        .collect();
    let xs: Vec<f64> = hs.iter().map(|h| h.ln()).collect();
    let ys: Vec<f64> = errors.iter().map(|e| e.ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    let slope = sxy / sxx;
    assert!(
        (4.5..=5.8).contains(&slope),
        "fitted order {slope}, errors {errors:?}"
    );
}

#[test]
fn tolerance_proportionality() {
    // Tightening rtol 100x must shrink the error substantially: the controller keeps the
    // local error per step near rtol, so the global error scales like rtol^p with p close to
    // 1 (measured: ~120x and ~400x per 100x here); at least 20x per 100x rules out a
    // tolerance that is ignored or an error estimate that does not see the delayed terms.
    let err =
        |rtol: f64| max_errors(&DdeSettings::new(0.0, 10.0).with_tolerances(rtol, 1e-2 * rtol)).0;
    let (e6, e8, e10) = (err(1e-6), err(1e-8), err(1e-10));
    assert!(e6 / e8 > 20.0 && e8 / e10 > 20.0, "{e6:e} {e8:e} {e10:e}");
}

#[test]
fn breakpoints_of_a_time_varying_delay_follow_the_chain_and_are_landed_on() {
    let settings = DdeSettings::new(0.0, 10.0).with_tolerances(1e-8, 1e-10);
    let integrator = Integrator::new(&Manufactured, &settings).expect("valid setup");
    let bps = integrator.breakpoints().to_vec();
    // xi - tau(xi) is increasing (tau' <= 0.25 < 1) and advances by >= 0.25 per level, so all
    // 6 levels lie before 6 * 0.75 < 10.
    assert_eq!(bps.len(), 6);
    let mut prev = 0.0;
    for &xi in &bps {
        // Bisection to a few ulps: the residual of xi - tau(xi) = xi_prev is ~1e-15.
        assert!((xi - tau(xi) - prev).abs() < 1e-13, "xi = {xi}");
        assert!(xi > prev);
        prev = xi;
    }
    let mut ends = Vec::new();
    let mut obs = |v: &StepView<'_>| {
        ends.push(v.t());
        ControlFlow::Continue(())
    };
    integrate(&Manufactured, &settings, &mut obs, None).expect("integration succeeds");
    for xi in bps {
        assert!(ends.contains(&xi), "breakpoint {xi} is not a step end");
    }
}
