//! An equilibrium x* of a network, F(x*) = 0, computed and verified.
//!
//! Networks such as Hopfield neural networks x_i' = -c_i x_i + sum_j w_ij tanh(x_j) + u_i have a
//! nonzero equilibrium; a certificate about deviations e = x - x* needs x* to exist. [`solve`]
//! finds an approximation x~ by damped Newton and then proves, with an interval Krawczyk test,
//! that exactly one zero of F lies in the box x~ + [-r, r]^m and that it lies within `error`
//! of x~ (inf-norm). Newton is only a heuristic; the proof is the Krawczyk test, in interval
//! arithmetic with outward rounding throughout.
//!
//! # Method
//!
//! - Newton: J(x) d = -F(x), backtracking on |F|_inf, stopping when the step is at rounding level
//!   (`newton`). Linear solves: a dense LU up to 64 unknowns, faer's sparse LU above.
//! - Krawczyk (`krawczyk`): K(Z) = -Y F([x~]) + (I - Y J(X)) Z with Z = [-r, r]^m, accepted when
//!   K(Z) is in the interior of Z. The preconditioner Y is J(x~)^-1 (dense) for
//!   m <= [`Settings::dense_limit`] (default [`DENSE_LIMIT`]), with the inverse of the diagonal
//!   of J(x~) as a second try (it is the tighter one over wide boxes); above the limit only the
//!   inverse diagonal, which verifies diagonally dominant Jacobians (contracting Hopfield
//!   networks: c_i > sum_j |w_ij| sup tanh'), not general ones.
//! - The radius: epsilon-inflation from a multiple of the last Newton step and of |Y F(x~)|,
//!   growing geometrically; or a radius the caller asks for ([`Settings::radius`]).
//!
//! Every failure (a singular Jacobian, NaN, a Newton that does not converge, no radius that
//! verifies) is an [`Equilibrium`] with `verified = false` and the reason in words, never a
//! panic. The computation is sequential and deterministic.

mod imat;
mod krawczyk;
mod lu;
mod newton;
mod sparse;

pub(crate) use lu::Lu;
pub use sparse::SparseRows;

use crate::interval::Interval;
use newton::NewtonFailure;

/// Above this many unknowns the preconditioner is the inverse diagonal instead of the dense
/// J(x~)^-1. The dense Y costs m^2 doubles (32 MB at m = 2000), m sparse solves to form it and
/// m nnz(J) interval operations per radius tried for Y J(X): the 2000-neuron Hopfield chain
/// (3 entries per row) takes about 0.9 s in a debug build, 0.18 s at m = 1000, and the cost
/// grows quadratically in m for such sparse networks, so beyond 2000 only the O(nnz) diagonal
/// preconditioner is used.
pub const DENSE_LIMIT: usize = 2000;

/// F: R^m -> R^m with a sparse Jacobian.
///
/// The enclosures must hold for F and its Jacobian on the *whole* box: where F is not defined
/// (or not continuously differentiable) on part of it, return [`Undefined`] rather than an
/// enclosure of the restriction to the domain (as `Interval::sqrt` gives for a box reaching
/// below 0). Krawczyk's theorem needs F to be C^1 on the box; an enclosure of the restriction
/// would be no proof about F.
pub trait System {
    fn dim(&self) -> usize;
    /// F(x) in floating point.
    fn eval(&self, x: &[f64], out: &mut [f64]);
    /// Rigorous enclosure of F over the box x (used with point boxes for the residual).
    fn eval_interval(&self, x: &[Interval], out: &mut [Interval]) -> Result<(), Undefined>;
    /// Jacobian at a point, row by row: (column, value), sorted by column.
    fn jacobian(&self, x: &[f64]) -> SparseRows<f64>;
    /// Rigorous enclosure of the Jacobian over the box, same sparsity pattern (or a superset).
    fn jacobian_enclosure(&self, x: &[Interval]) -> Result<SparseRows<Interval>, Undefined>;
    /// The Jacobian's diagonal at a point (the fixed-point start's sweeps); by default taken
    /// from [`System::jacobian`], which a system with many entries per row should avoid.
    fn diagonal(&self, x: &[f64], out: &mut [f64]) {
        let j = self.jacobian(x);
        for (i, o) in out.iter_mut().enumerate() {
            *o = j.get(i, i).copied().unwrap_or(0.0);
        }
    }
}

/// F or its Jacobian is not defined everywhere on a box (a logarithm of a negative number, a
/// division by an interval containing 0), so no enclosure exists.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct Undefined {
    /// What is undefined, in words a user understands.
    pub message: String,
}

/// A computed equilibrium and whether it is proved.
#[derive(Clone, Debug, PartialEq)]
pub struct Equilibrium {
    /// The approximation x~ (the last Newton iterate).
    pub x: Vec<f64>,
    /// Whether the Krawczyk test proved exactly one zero within `radius` of `x`.
    pub verified: bool,
    /// Uniqueness radius r: F has exactly one zero in the box x +- r (inf-norm); 0 when not
    /// verified.
    pub radius: f64,
    /// Existence: the zero lies within this inf-distance of x (the Krawczyk image's radius,
    /// rounded up), error < radius; infinity when not verified.
    pub error: f64,
    /// Newton steps taken (after the fixed-point start).
    pub newton_steps: usize,
    /// Sweeps of the fixed-point start x <- x - F(x) / diag J(x) taken before Newton.
    pub fixed_point_sweeps: usize,
    /// max_i |F_i(x)| in floating point (for information; the proof uses the enclosure).
    pub residual: f64,
    /// Why not verified, in words a user understands; `None` when verified.
    pub failure: Option<String>,
}

/// Options of [`solve`].
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Newton steps before giving up (default 50).
    pub max_newton_steps: usize,
    /// The dense preconditioner J(x~)^-1 up to this many unknowns, the inverse diagonal above
    /// (default [`DENSE_LIMIT`]).
    pub dense_limit: usize,
    /// Radii tried by the epsilon-inflation (default 10).
    pub inflation_tries: usize,
    /// Factor between consecutive radii (default 10).
    pub inflation_growth: f64,
    /// `None`: the smallest radius of the inflation that verifies (a tight error, uniqueness
    /// only near x). `Some(r)`: uniqueness is proved over x +- r (or the result is not
    /// verified), for a caller that needs it over a given box; the error is still the
    /// tightest found.
    pub radius: Option<f64>,
}

impl Default for Settings {
    fn default() -> Settings {
        Settings {
            max_newton_steps: 50,
            dense_limit: DENSE_LIMIT,
            inflation_tries: 10,
            inflation_growth: 10.0,
            radius: None,
        }
    }
}

/// Computes an equilibrium F(x) = 0 by damped Newton from `start` and verifies it with the
/// Krawczyk test (see the module docs).
///
/// # Panics
/// If `start.len() != sys.dim()`, if the Jacobians `sys` returns are not `dim x dim`, or if
/// `settings.inflation_growth` is not above 1 (programming errors, not data).
pub fn solve(sys: &impl System, start: &[f64], settings: &Settings) -> Equilibrium {
    assert_eq!(
        start.len(),
        sys.dim(),
        "equilibrium::solve: the start point has the wrong length"
    );
    assert!(
        settings.inflation_growth > 1.0,
        "equilibrium::solve: inflation_growth must be above 1"
    );
    let (from, sweeps, converged) =
        newton::fixed_point_start(sys, start, newton::FIXED_POINT_SWEEPS);
    let run = converged.unwrap_or_else(|| newton::newton(sys, &from, settings.max_newton_steps));
    let residual = newton::inf_norm(&run.f);
    let unverified = |failure: String| Equilibrium {
        x: run.x.clone(),
        verified: false,
        radius: 0.0,
        error: f64::INFINITY,
        newton_steps: run.steps,
        fixed_point_sweeps: sweeps,
        residual,
        failure: Some(failure),
    };
    let newton_failure = match &run.failure {
        Some(NewtonFailure::NotFinite(msg)) => return unverified(msg.clone()),
        Some(NewtonFailure::Stopped(msg)) => Some(msg.clone()),
        None => None,
    };
    // The proof does not depend on how x was found: a Newton that stopped early may still
    // have stopped close enough.
    match krawczyk::verify(sys, &run.x, run.last_step, settings) {
        Ok(proof) => Equilibrium {
            x: run.x.clone(),
            verified: true,
            radius: proof.radius,
            error: proof.error,
            newton_steps: run.steps,
            fixed_point_sweeps: sweeps,
            residual,
            failure: None,
        },
        Err(reason) => unverified(match newton_failure {
            Some(n) => format!("{n}; {reason}"),
            None => reason,
        }),
    }
}

mod network;
#[cfg(test)]
mod tests;

pub use network::{desired, DesiredSolution, NetworkSystem};
