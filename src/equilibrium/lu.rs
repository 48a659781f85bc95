//! LU factorisations of a sparse point matrix: the Jacobians of the equilibrium solver and the
//! certifier's eta system (I - diag(c)^-1 A) eta = 1; the only place the crate touches faer's LU.
//!
//! Small matrices (m <= [`DENSE_LU_MAX`]) are factorised densely with partial pivoting; larger
//! ones with faer's sparse LU (partial pivoting, fill-reducing ordering), whose cost follows the
//! fill of the factors rather than m^3. Neither is part of the proof: the Krawczyk test accepts
//! any preconditioner, so a poor factorisation can only make the test fail, never pass wrongly;
//! an eta from a poor solve is checked by the certifier's rigorous evaluation like any other.

use super::sparse::SparseRows;
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::sparse::linalg::solvers::Lu as SparseLu;
use faer::sparse::{SparseRowMat, SymbolicSparseRowMat};
use faer::Mat;

/// Up to this many unknowns the factorisation is dense: below it the symbolic analysis of the
/// sparse LU costs more than the O(m^3) dense elimination it saves.
pub(super) const DENSE_LU_MAX: usize = 64;

/// A factorised square matrix J = P L U.
pub(crate) enum Lu {
    Dense(PartialPivLu<f64>),
    Sparse(SparseLu<usize, f64>),
}

/// Why a matrix could not be factorised or solved with.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Singular {
    /// The sparsity pattern alone makes the matrix singular (e.g. an empty column).
    Structural,
    /// A pivot was zero, or the solution overflowed: numerically singular.
    Numerical,
}

impl Lu {
    /// Factorises the square matrix `j`.
    ///
    /// # Panics
    /// If `j` is not square.
    pub(crate) fn factor(j: &SparseRows<f64>) -> Result<Lu, Singular> {
        let m = j.nrows();
        assert_eq!(m, j.ncols(), "Lu::factor: the Jacobian must be square");
        if m <= DENSE_LU_MAX {
            let mut a = Mat::<f64>::zeros(m, m);
            for i in 0..m {
                let (cols, vals) = j.row(i);
                for (&c, &v) in cols.iter().zip(vals) {
                    a[(i, c)] = v;
                }
            }
            return Ok(Lu::Dense(a.partial_piv_lu()));
        }
        let (offsets, cols) = j.pattern();
        // SparseRows guarantees sorted, in-range columns, so faer's checks cannot fail.
        let symbolic =
            SymbolicSparseRowMat::new_checked(m, m, offsets.to_vec(), None, cols.to_vec());
        let mat = SparseRowMat::new(symbolic, j.values().to_vec());
        mat.sp_lu().map(Lu::Sparse).map_err(|e| match e {
            faer::sparse::linalg::LuError::SymbolicSingular { .. } => Singular::Structural,
            faer::sparse::linalg::LuError::Generic(_) => Singular::Numerical,
        })
    }

    /// Solves J x = b in place (`b` becomes x).
    pub(crate) fn solve_in_place(&self, b: &mut [f64]) -> Result<(), Singular> {
        let mut rhs = Mat::<f64>::from_fn(b.len(), 1, |i, _| b[i]);
        match self {
            Lu::Dense(lu) => lu.solve_in_place(&mut rhs),
            Lu::Sparse(lu) => lu.solve_in_place(&mut rhs),
        }
        for (i, v) in b.iter_mut().enumerate() {
            *v = rhs[(i, 0)];
        }
        finite_or_singular(b)
    }

    /// J^-1, row-major (entry (i, k) at `i * m + k`), by solving against the identity.
    pub(super) fn inverse(&self, m: usize) -> Result<Vec<f64>, Singular> {
        let mut rhs = Mat::<f64>::identity(m, m);
        match self {
            Lu::Dense(lu) => lu.solve_in_place(&mut rhs),
            Lu::Sparse(lu) => lu.solve_in_place(&mut rhs),
        }
        let mut y = vec![0.0; m * m];
        for k in 0..m {
            for i in 0..m {
                y[i * m + k] = rhs[(i, k)];
            }
        }
        finite_or_singular(&y)?;
        Ok(y)
    }
}

/// A zero pivot shows as an infinite or NaN entry of the solution.
fn finite_or_singular(v: &[f64]) -> Result<(), Singular> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(Singular::Numerical)
    }
}
