//! Interval matrix-vector products of the Krawczyk operator, with outward rounding.
//!
//! The preconditioner Y is a matrix of doubles (any Y is valid for Krawczyk's theorem), the
//! vectors and the Jacobian enclosure are intervals. Every function returns enclosures of the
//! exact real results: interval operations for the products, `add_up` / `mul_up` for the bounds
//! of magnitudes.

use super::sparse::SparseRows;
use crate::interval::{add_up, Interval};

/// The preconditioner Y of the Krawczyk operator.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Preconditioner {
    /// A dense m x m matrix, row-major (entry (i, k) at `i * m + k`): J(x~)^-1.
    Dense { m: usize, y: Vec<f64> },
    /// A diagonal matrix diag(y_i), y_i = 1 / J_ii(x~).
    Diagonal(Vec<f64>),
}

impl Preconditioner {
    pub(super) fn dim(&self) -> usize {
        match self {
            Preconditioner::Dense { m, .. } => *m,
            Preconditioner::Diagonal(d) => d.len(),
        }
    }

    /// An enclosure of Y v for every real vector in the interval vector v.
    ///
    /// # Panics
    /// If `v.len()` is not the dimension of Y.
    pub(super) fn apply(&self, v: &[Interval]) -> Vec<Interval> {
        assert_eq!(
            v.len(),
            self.dim(),
            "Preconditioner::apply: length mismatch"
        );
        match self {
            Preconditioner::Dense { m, y } => dense_mat_vec(*m, y, v),
            Preconditioner::Diagonal(d) => d.iter().zip(v).map(|(&yi, &vi)| yi * vi).collect(),
        }
    }

    /// Upper bounds c_i >= sum_j |(I - Y J)_ij| for every real matrix J in the interval matrix
    /// `jx` (the row sums of the magnitude of I - Y jx); max_i c_i bounds ||I - Y J||_inf.
    ///
    /// # Panics
    /// If `jx` is not m x m for the dimension m of Y.
    pub(super) fn contraction_rows(&self, jx: &SparseRows<Interval>) -> Vec<f64> {
        let m = self.dim();
        assert!(
            jx.nrows() == m && jx.ncols() == m,
            "Preconditioner::contraction_rows: the Jacobian enclosure must be {m} x {m}"
        );
        match self {
            Preconditioner::Dense { y, .. } => dense_contraction_rows(m, y, jx),
            Preconditioner::Diagonal(d) => diagonal_contraction_rows(d, jx),
        }
    }
}

/// An enclosure of Y v for the dense row-major m x m matrix `y`.
///
/// # Panics
/// If `y.len() != m * m` or `v.len() != m`.
pub(super) fn dense_mat_vec(m: usize, y: &[f64], v: &[Interval]) -> Vec<Interval> {
    assert!(
        y.len() == m * m && v.len() == m,
        "dense_mat_vec: shape mismatch"
    );
    y.chunks_exact(m.max(1))
        .take(m)
        .map(|row| {
            row.iter()
                .zip(v)
                .filter(|(&yik, _)| yik != 0.0)
                .fold(Interval::ZERO, |acc, (&yik, &vk)| acc + yik * vk)
        })
        .collect()
}

/// Rows of |I - Y jx| for a dense Y: row i of Y jx is sum_k y_ik (row k of jx), accumulated
/// in a dense interval row, O(m nnz(jx)) in all.
fn dense_contraction_rows(m: usize, y: &[f64], jx: &SparseRows<Interval>) -> Vec<f64> {
    let mut acc = vec![Interval::ZERO; m];
    (0..m)
        .map(|i| {
            acc.fill(Interval::ZERO);
            acc[i] = Interval::ONE;
            for (k, &yik) in y[i * m..(i + 1) * m].iter().enumerate() {
                if yik == 0.0 {
                    continue;
                }
                let (cols, vals) = jx.row(k);
                for (&j, &jkj) in cols.iter().zip(vals) {
                    acc[j] -= yik * jkj;
                }
            }
            magnitude_sum(&acc)
        })
        .collect()
}

/// Rows of |I - D jx| for D = diag(d): row i is e_i - d_i (row i of jx), O(nnz(jx)).
fn diagonal_contraction_rows(d: &[f64], jx: &SparseRows<Interval>) -> Vec<f64> {
    d.iter()
        .enumerate()
        .map(|(i, &di)| {
            let (cols, vals) = jx.row(i);
            let mut diagonal_seen = false;
            let mut sum = 0.0;
            for (&j, &jij) in cols.iter().zip(vals) {
                let entry = if j == i {
                    diagonal_seen = true;
                    Interval::ONE - di * jij
                } else {
                    -(di * jij)
                };
                sum = add_up(sum, entry.mag());
            }
            if !diagonal_seen {
                sum = add_up(sum, 1.0);
            }
            sum
        })
        .collect()
}

/// An upper bound of sum_j mag(v_j).
pub(super) fn magnitude_sum(v: &[Interval]) -> f64 {
    v.iter().fold(0.0, |s, x| add_up(s, x.mag()))
}
