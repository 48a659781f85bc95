//! Matrix measures mu_p and induced norms ||.||_p, p in {1, 2, inf}, with rigorous bounds over
//! small dense interval matrices, and the reduced N x N matrices of Lemma 1.
//!
//! For a real m x m matrix A the seed paper defines mu_p(A) = lim_{h -> 0+} (||I + h A||_p - 1) / h.
//! The closed forms used here are the classical ones:
//!
//! - mu_inf(A) = max_i (a_ii + sum_{j != i} |a_ij|), ||A||_inf = max_i sum_j |a_ij|;
//! - mu_1(A) = mu_inf(A^T), ||A||_1 = ||A^T||_inf;
//! - mu_2(A) = lambda_max((A + A^T) / 2), ||A||_2 = sigma_max(A).
//!
//! The rigorous functions ([`mu_upper`], [`norm_upper`], [`mu_lower`], [`norm_lower`]) bound
//! the supremum (upper) or the infimum (lower) of these quantities over every real matrix in an
//! interval matrix [`IMat`], on the safe side despite floating point. For p = 2 the upper
//! bound is verified: u is accepted only when u I - S is proved positive definite for every
//! symmetric S in the interval symmetric part, by an interval Cholesky factorisation.
//!
//! The approximate functions ([`mu_approx`], [`norm_approx`]) are fast, non-rigorous, for
//! searches over transforms T.
//!
//! [`reduced`] holds the reduced matrices A_hat and B_bar_hat of Lemma 1 as faer sparse matrices
//! and their mu_inf and ||.||_inf (the G-norm with S = inf-norm).
//!
//! nalgebra and faer are used only inside this module.

mod approx;
mod eig;
mod imat;
pub mod reduced;
mod rigorous;
mod verify;

pub use approx::{mu_approx, norm_approx};
pub use imat::{IMat, Mat};
pub use reduced::{ReducedBuilder, ReducedMatrix, RowBound};
pub use rigorous::{mu_lower, mu_upper, norm_lower, norm_upper, vec_norm_lower, vec_norm_upper};

/// An approximate unit eigenvector for the largest eigenvalue of the symmetric part
/// (M + M^T)/2 of the square matrix `m`: a direction v in which v^T M v / v^T v is close to
/// mu_2(M), for minorants of mu_2 that are exact at the point where v was taken.
pub fn top_eigenvector_of_symmetric_part(m: &Mat) -> Option<Vec<f64>> {
    let n = m.rows();
    let sym: Vec<f64> = (0..n * n)
        .map(|k| 0.5 * (m.get(k / n, k % n) + m.get(k % n, k / n)))
        .collect();
    eig::top_eigen(n, &sym).map(|(_, v)| v)
}

/// Approximate top singular vectors (u, v) of `m`: u^T M v is close to ||M||_2.
pub fn top_singular_vectors(m: &Mat) -> Option<(Vec<f64>, Vec<f64>)> {
    eig::top_singular(m).map(|(_, u, v)| (u, v))
}

/// Why a rigorous bound could not be produced.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MeasureError {
    /// An entry of the matrix has an infinite endpoint: no finite bound can be verified.
    #[error("matrix entry ({row}, {col}) is not finite: {value}")]
    NonFinite {
        row: usize,
        col: usize,
        /// The entry as `[lo, hi]`.
        value: String,
    },
    /// A reduced-matrix entry is invalid (see the message).
    #[error("reduced matrix row {row}: {reason}")]
    InvalidReducedEntry { row: usize, reason: String },
    /// A reduced matrix needs at least one row (one agent).
    #[error("reduced matrix has no rows")]
    EmptyReduced,
    /// The reduced matrix was given a different number of rows than announced.
    #[error("reduced matrix: expected {expected} rows, got {got}")]
    RowCount { expected: usize, got: usize },
}
