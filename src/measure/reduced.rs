//! The reduced N x N matrices of Lemma 1 (seed paper, from Russo and Slotine).
//!
//! For a block matrix A = (A_ij) with n x n blocks and the G-norm
//! |x|_G = | [|x_1|_p, ..., |x_N|_p] |_S, Lemma 1 gives mu_G(A) <= mu_S(A_hat) and
//! ||A||_G <= ||A_bar||_S with A_hat_ii = mu_p(A_ii), A_hat_ij = ||A_ij||_p (i != j) and
//! A_bar_ij = ||A_ij||_p. The certificate uses S = the inf-norm (Remark 3), so mu_S = mu_inf
//! and ||.||_S = ||.||_inf, and both reduce to row maxima:
//!
//! mu_inf(A_hat) = max_i (A_hat_ii + sum_{j != i} A_hat_ij),   ||B_bar_hat||_inf = max_i sum_j |B_bar_hat_ij|.
//!
//! Both are non-decreasing in each A_hat_ii and in each A_hat_ij >= 0, so entries that are upper
//! bounds of the exact ones (per-block bounds from this module) give upper bounds here.
//!
//! The matrix is stored as a faer CSR matrix, one row per agent, built row by row without
//! triplet sorting (the rows of a network have a handful of entries each).

use super::MeasureError;
use crate::interval::add_up;
use faer::sparse::{SparseRowMat, SparseRowMatRef, SymbolicSparseRowMat};

/// A row maximum and the (first) row attaining it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RowBound {
    /// The bound, rounded upward.
    pub value: f64,
    /// The arg max row i (the worst agent).
    pub row: usize,
}

/// A reduced N x N matrix (A_hat or B_bar_hat of Lemma 1) in faer CSR form.
#[derive(Clone, Debug)]
pub struct ReducedMatrix {
    mat: SparseRowMat<usize, f64>,
}

fn invalid(row: usize, reason: String) -> MeasureError {
    MeasureError::InvalidReducedEntry { row, reason }
}

/// Check one entry (i, j, v): finite, j < n, and v >= 0 off the diagonal.
fn check_entry(n: usize, i: usize, j: usize, v: f64) -> Result<(), MeasureError> {
    if j >= n {
        return Err(invalid(i, format!("column {j} out of range (N = {n})")));
    }
    if !v.is_finite() {
        return Err(invalid(i, format!("entry ({i}, {j}) is not finite: {v}")));
    }
    if j != i && v < 0.0 {
        return Err(invalid(
            i,
            format!("off-diagonal entry ({i}, {j}) = {v} is negative (it bounds a norm)"),
        ));
    }
    Ok(())
}

impl ReducedMatrix {
    /// From CSR arrays: row i holds columns `col_idx[row_ptr[i]..row_ptr[i + 1]]`, strictly
    /// increasing, with values `val[..]` at the same positions. A missing diagonal entry is 0.
    ///
    /// # Errors
    /// `EmptyReduced` for N = 0; `InvalidReducedEntry` for malformed arrays, an unsorted or
    /// out-of-range column, a non-finite value or a negative off-diagonal value.
    pub fn from_csr(
        n: usize,
        row_ptr: Vec<usize>,
        col_idx: Vec<usize>,
        val: Vec<f64>,
    ) -> Result<ReducedMatrix, MeasureError> {
        if n == 0 {
            return Err(MeasureError::EmptyReduced);
        }
        if row_ptr.len() != n + 1 {
            return Err(MeasureError::RowCount {
                expected: n,
                got: row_ptr.len().saturating_sub(1),
            });
        }
        if row_ptr[0] != 0 || row_ptr[n] != col_idx.len() || col_idx.len() != val.len() {
            return Err(invalid(
                0,
                format!(
                    "inconsistent CSR arrays: row_ptr[0] = {}, row_ptr[N] = {}, {} columns, {} values",
                    row_ptr[0],
                    row_ptr[n],
                    col_idx.len(),
                    val.len()
                ),
            ));
        }
        for i in 0..n {
            let (a, b) = (row_ptr[i], row_ptr[i + 1]);
            if a > b {
                return Err(invalid(i, "row_ptr decreases".to_string()));
            }
            for t in a..b {
                check_entry(n, i, col_idx[t], val[t])?;
                if t > a && col_idx[t] <= col_idx[t - 1] {
                    return Err(invalid(i, "columns not strictly increasing".to_string()));
                }
            }
        }
        // Validated above, so faer's own checks cannot fail.
        let symbolic = SymbolicSparseRowMat::new_checked(n, n, row_ptr, None, col_idx);
        Ok(ReducedMatrix {
            mat: SparseRowMat::new(symbolic, val),
        })
    }

    /// N, the number of rows (agents).
    pub fn nrows(&self) -> usize {
        self.mat.nrows()
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.mat.val().len()
    }

    /// The faer view, for callers that want sparse linear algebra.
    pub fn as_faer(&self) -> SparseRowMatRef<'_, usize, f64> {
        self.mat.as_ref()
    }

    /// Entry (i, j), 0 if not stored.
    ///
    /// # Panics
    /// If i or j >= N.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let n = self.nrows();
        assert!(i < n && j < n, "ReducedMatrix::get out of range");
        let (cols, vals) = self.row(i);
        cols.binary_search(&j).map_or(0.0, |t| vals[t])
    }

    fn row(&self, i: usize) -> (&[usize], &[f64]) {
        let sym = self.mat.symbolic();
        let range = sym.row_range(i);
        (&sym.col_idx()[range.clone()], &self.mat.val()[range])
    }

    /// max_i f(row i), first arg max; NaN (at the first NaN row) when some row's value is NaN,
    /// so a failed row never passes as the largest of the others.
    fn row_max(&self, f: impl Fn(usize, &[usize], &[f64]) -> f64) -> RowBound {
        let mut best = RowBound {
            value: f64::NEG_INFINITY,
            row: 0,
        };
        for i in 0..self.nrows() {
            let (cols, vals) = self.row(i);
            let v = f(i, cols, vals);
            if v.is_nan() {
                return RowBound { value: v, row: i };
            }
            if v > best.value {
                best = RowBound { value: v, row: i };
            }
        }
        best
    }

    /// mu_inf(A_hat) = max_i (A_hat_ii + sum_{j != i} |A_hat_ij|), rounded upward, with the
    /// arg max row.
    pub fn mu_inf_upper(&self) -> RowBound {
        self.row_max(|i, cols, vals| {
            let mut diag = 0.0;
            let mut off = 0.0;
            for (&j, &v) in cols.iter().zip(vals) {
                if j == i {
                    diag = v;
                } else {
                    off = add_up(off, v.abs());
                }
            }
            add_up(diag, off)
        })
    }

    /// ||B_bar_hat||_inf = max_i sum_j |B_bar_hat_ij|, rounded upward, with the arg max row.
    pub fn norm_inf_upper(&self) -> RowBound {
        self.row_max(|_, _, vals| vals.iter().fold(0.0, |a, &v| add_up(a, v.abs())))
    }
}

/// Builds a [`ReducedMatrix`] row by row: row i = diagonal value d_i and off-diagonal
/// (j, b_ij) pairs in any order.
#[derive(Clone, Debug)]
pub struct ReducedBuilder {
    n: usize,
    row_ptr: Vec<usize>,
    col_idx: Vec<usize>,
    val: Vec<f64>,
    scratch: Vec<(usize, f64)>,
}

impl ReducedBuilder {
    /// A builder for N rows, with room for `nnz_hint` stored entries (diagonals included).
    pub fn new(n: usize, nnz_hint: usize) -> ReducedBuilder {
        let mut row_ptr = Vec::with_capacity(n + 1);
        row_ptr.push(0);
        ReducedBuilder {
            n,
            row_ptr,
            col_idx: Vec::with_capacity(nnz_hint),
            val: Vec::with_capacity(nnz_hint),
            scratch: Vec::new(),
        }
    }

    /// Append the next row i: A_hat_ii = `diag` and A_hat_ij = b for each (j, b) in `off`.
    /// Repeated columns are summed (rounded upward): by the triangle inequality the sum bounds
    /// the norm of the summed blocks.
    ///
    /// # Errors
    /// `RowCount` when all N rows are already pushed; `InvalidReducedEntry` for a column out of
    /// range or equal to i, a non-finite value or a negative b.
    pub fn push_row(&mut self, diag: f64, off: &[(usize, f64)]) -> Result<(), MeasureError> {
        let i = self.row_ptr.len() - 1;
        if i >= self.n {
            return Err(MeasureError::RowCount {
                expected: self.n,
                got: i + 1,
            });
        }
        check_entry(self.n, i, i, diag)?;
        self.scratch.clear();
        self.scratch.push((i, diag));
        for &(j, b) in off {
            if j == i {
                return Err(invalid(
                    i,
                    format!("off-diagonal entry given for column {i}"),
                ));
            }
            check_entry(self.n, i, j, b)?;
            self.scratch.push((j, b));
        }
        self.scratch.sort_unstable_by_key(|e| e.0);
        let start = self.col_idx.len();
        for &(j, b) in &self.scratch {
            if self.col_idx.len() > start && self.col_idx.last() == Some(&j) {
                let last = self.val.last_mut().expect("internal: entry just pushed");
                *last = add_up(*last, b);
            } else {
                self.col_idx.push(j);
                self.val.push(b);
            }
        }
        self.row_ptr.push(self.col_idx.len());
        Ok(())
    }

    /// The finished matrix.
    ///
    /// # Errors
    /// `RowCount` if fewer than N rows were pushed, `EmptyReduced` for N = 0.
    pub fn finish(self) -> Result<ReducedMatrix, MeasureError> {
        if self.n == 0 {
            return Err(MeasureError::EmptyReduced);
        }
        let got = self.row_ptr.len() - 1;
        if got != self.n {
            return Err(MeasureError::RowCount {
                expected: self.n,
                got,
            });
        }
        let symbolic =
            SymbolicSparseRowMat::new_checked(self.n, self.n, self.row_ptr, None, self.col_idx);
        Ok(ReducedMatrix {
            mat: SparseRowMat::new(symbolic, self.val),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::ReducedBuilder;

    #[test]
    fn a_nan_row_value_is_the_row_maximum() {
        let mut b = ReducedBuilder::new(3, 3);
        for _ in 0..3 {
            b.push_row(-1.0, &[]).expect("valid row");
        }
        let m = b.finish().expect("three rows");
        let r = m.row_max(|i, _, _| if i == 1 { f64::NAN } else { i as f64 });
        assert!(r.value.is_nan() && r.row == 1, "{r:?}");
        let r = m.row_max(|i, _, _| i as f64);
        assert!(r.value == 2.0 && r.row == 2);
    }
}
