//! Damped Newton iteration for F(x) = 0, in floating point (the heuristic half of the solver;
//! the Krawczyk test proves or refuses the result).
//!
//! Each step solves J(x) d = -F(x) and takes x + t d with t = 1, 1/2, 1/4, ... the first that
//! decreases the residual enough: |F(x + t d)|_inf <= (1 - 1e-4 t) |F(x)|_inf. Near a simple
//! root the full step is taken and the convergence is quadratic. The iteration stops when the
//! step is at rounding level, |d|_inf <= 8 eps |x|_inf: a further step would only move x by
//! rounding noise.

use super::lu::{Lu, Singular};
use super::System;
use crate::numfmt::{format, Rounding};

/// Halvings of the step before the line search gives up.
const MAX_HALVINGS: usize = 40;
/// A step is at rounding level when |d|_inf <= ROUNDING_STEPS * eps * |x|_inf.
const ROUNDING_STEPS: f64 = 8.0;
/// Armijo constant of the sufficient decrease.
const ARMIJO: f64 = 1e-4;
/// When the line search cannot decrease |F| any further and the step is below this relative
/// size, the residual is at its rounding floor: taken as converged.
const STAGNATION: f64 = 1e-8;

/// Where Newton stopped.
pub(super) struct NewtonRun {
    /// The last iterate (the start point if no step was taken).
    pub x: Vec<f64>,
    /// F(x) in floating point.
    pub f: Vec<f64>,
    pub steps: usize,
    /// |d|_inf of the Newton direction at x: 0 when F(x) = 0, and when Newton stopped early
    /// the last direction computed (0 if none was).
    pub last_step: f64,
    /// Why Newton did not converge, `None` when it did.
    pub failure: Option<NewtonFailure>,
}

/// Why Newton stopped without converging.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum NewtonFailure {
    /// The start point or F there is not finite: nothing further can be tried.
    NotFinite(String),
    /// Stopped at a finite point that is not converged; the Krawczyk test may still succeed.
    Stopped(String),
}

/// Jacobi sweeps before Newton: the most taken.
pub(super) const FIXED_POINT_SWEEPS: usize = 200;

/// The fixed-point start: x <- x - F(x) / diag J(x), while each sweep shrinks the residual.
/// For a diagonally dominant Jacobian (a contracting Hopfield network, for instance) this
/// converges linearly at O(nnz) per sweep and needs no factorisation; when it converges to
/// rounding level Newton is not needed at all. Returns the point reached, the sweeps taken
/// and, when converged, the run to verify.
pub(super) fn fixed_point_start(
    sys: &impl System,
    start: &[f64],
    sweeps: usize,
) -> (Vec<f64>, usize, Option<NewtonRun>) {
    let m = start.len();
    let mut x = start.to_vec();
    if x.iter().any(|v| !v.is_finite()) {
        return (x, 0, None);
    }
    let mut f = vec![0.0; m];
    sys.eval(&x, &mut f);
    let mut fnorm = inf_norm(&f);
    if !fnorm.is_finite() {
        return (x, 0, None);
    }
    let mut trial_x = vec![0.0; m];
    let mut trial_f = vec![0.0; m];
    let mut diag = vec![0.0; m];
    for sweep in 0..sweeps {
        if fnorm == 0.0 {
            return (x.clone(), sweep, Some(run(x, f, 0, 0.0, None)));
        }
        sys.diagonal(&x, &mut diag);
        let mut dnorm = 0.0f64;
        for i in 0..m {
            let di = -f[i] / diag[i];
            if !di.is_finite() {
                return (x, sweep, None);
            }
            dnorm = dnorm.max(di.abs());
            trial_x[i] = x[i] + di;
        }
        if dnorm <= ROUNDING_STEPS * f64::EPSILON * inf_norm(&x) {
            return (x.clone(), sweep, Some(run(x, f, 0, dnorm, None)));
        }
        sys.eval(&trial_x, &mut trial_f);
        let tnorm = inf_norm(&trial_f);
        // Keep only sweeps that decrease the residual; else Newton takes over.
        if !(tnorm.is_finite() && tnorm < fnorm) {
            return (x, sweep, None);
        }
        std::mem::swap(&mut x, &mut trial_x);
        std::mem::swap(&mut f, &mut trial_f);
        fnorm = tnorm;
    }
    (x, sweeps, None)
}

/// Runs damped Newton from `start` for at most `max_steps` steps.
pub(super) fn newton(sys: &impl System, start: &[f64], max_steps: usize) -> NewtonRun {
    let m = start.len();
    let mut x = start.to_vec();
    let mut f = vec![0.0; m];
    if let Some(i) = x.iter().position(|v| !v.is_finite()) {
        let msg = format!("the start point is not finite (coordinate {i} is {})", x[i]);
        return run(x, f, 0, 0.0, Some(NewtonFailure::NotFinite(msg)));
    }
    sys.eval(&x, &mut f);
    if let Some(i) = f.iter().position(|v| !v.is_finite()) {
        let msg = format!("F is not finite at the start point (F_{i} = {})", f[i]);
        return run(x, f, 0, 0.0, Some(NewtonFailure::NotFinite(msg)));
    }
    let mut fnorm = inf_norm(&f);
    let mut last_step = 0.0;
    let mut trial_x = vec![0.0; m];
    let mut trial_f = vec![0.0; m];
    for step in 0..max_steps {
        if fnorm == 0.0 {
            // The Newton step from x is 0; the previous one says nothing about x's error.
            return run(x, f, step, 0.0, None);
        }
        let stopped = |msg: String| Some(NewtonFailure::Stopped(msg));
        let j = sys.jacobian(&x);
        assert!(
            j.nrows() == m && j.ncols() == m,
            "System::jacobian returned a {} x {} matrix for dimension {m}",
            j.nrows(),
            j.ncols()
        );
        if j.values().iter().any(|v| !v.is_finite()) {
            let msg = format!("the Jacobian has a non-finite entry at Newton step {step}");
            return run(x, f, step, last_step, stopped(msg));
        }
        let mut d: Vec<f64> = f.iter().map(|v| -v).collect();
        if let Err(s) = Lu::factor(&j).and_then(|lu| lu.solve_in_place(&mut d)) {
            let msg = format!(
                "the Jacobian is singular at Newton step {step} ({})",
                singular_words(&s)
            );
            return run(x, f, step, last_step, stopped(msg));
        }
        let dnorm = inf_norm(&d);
        last_step = dnorm;
        let xnorm = inf_norm(&x);
        if dnorm <= ROUNDING_STEPS * f64::EPSILON * xnorm {
            return run(x, f, step, last_step, None);
        }
        let mut t = 1.0;
        let mut accepted = false;
        for _ in 0..=MAX_HALVINGS {
            for ((xt, &xi), &di) in trial_x.iter_mut().zip(&x).zip(&d) {
                *xt = xi + t * di;
            }
            sys.eval(&trial_x, &mut trial_f);
            let tnorm = inf_norm(&trial_f);
            if tnorm.is_finite() && tnorm <= (1.0 - ARMIJO * t) * fnorm {
                std::mem::swap(&mut x, &mut trial_x);
                std::mem::swap(&mut f, &mut trial_f);
                fnorm = tnorm;
                accepted = true;
                break;
            }
            t *= 0.5;
        }
        if !accepted {
            if dnorm <= STAGNATION * xnorm.max(f64::MIN_POSITIVE) {
                // The residual is at its rounding floor: no step decreases it.
                return run(x, f, step, last_step, None);
            }
            let msg = format!(
                "Newton's line search found no point with a smaller residual at step {step} \
                 (residual {}, Newton step {})",
                format(fnorm, 3, Rounding::Nearest),
                format(dnorm, 3, Rounding::Nearest)
            );
            return run(x, f, step, last_step, stopped(msg));
        }
    }
    if fnorm == 0.0 {
        return run(x, f, max_steps, 0.0, None);
    }
    let msg = format!(
        "Newton did not converge in {max_steps} steps (last step {}, residual {}); \
         slow convergence suggests a singular Jacobian at the solution",
        format(last_step, 3, Rounding::Nearest),
        format(fnorm, 3, Rounding::Nearest)
    );
    run(
        x,
        f,
        max_steps,
        last_step,
        Some(NewtonFailure::Stopped(msg)),
    )
}

fn run(
    x: Vec<f64>,
    f: Vec<f64>,
    steps: usize,
    last_step: f64,
    failure: Option<NewtonFailure>,
) -> NewtonRun {
    NewtonRun {
        x,
        f,
        steps,
        last_step,
        failure,
    }
}

/// max_i |v_i|, NaN if any entry is NaN.
pub(super) fn inf_norm(v: &[f64]) -> f64 {
    v.iter()
        .fold(0.0, |acc: f64, x| crate::interval::max_nan(acc, x.abs()))
}

/// Why a factorisation failed, in words.
pub(super) fn singular_words(s: &Singular) -> &'static str {
    match s {
        Singular::Structural => "its sparsity pattern leaves an unknown without an equation",
        Singular::Numerical => "a zero pivot in its LU factorisation",
    }
}
