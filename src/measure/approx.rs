//! Fast approximate mu_p and ||.||_p of float matrices, for searches (not rigorous).
//! For p = 2 and matrices up to [`STACK_DIM`] x [`STACK_DIM`] nothing is allocated: the
//! symmetric matrix is copied to the stack, scaled by a power of 2, and reduced by cyclic Jacobi.

use super::eig::{jacobi_lambda_max, normalising_exponent, scale_f64, top_eigen, top_singular};
use super::imat::Mat;
use crate::spec::Norm;

/// Largest dimension handled on the stack.
const STACK_DIM: usize = 8;

fn max_abs(m: &Mat) -> f64 {
    m.as_slice().iter().fold(0.0, |a, x| a.max(x.abs()))
}

/// Approximately mu_p(M): the closed forms for p = 1, inf; lambda_max((M + M^T)/2) for p = 2.
///
/// # Panics
/// If `m` is not square or is empty.
pub fn mu_approx(m: &Mat, p: Norm) -> f64 {
    let n = m.rows();
    assert!(
        n > 0 && m.cols() == n,
        "mu_approx needs a non-empty square matrix"
    );
    let row_form = |get: &dyn Fn(usize, usize) -> f64| {
        (0..n)
            .map(|i| {
                get(i, i)
                    + (0..n)
                        .filter(|&j| j != i)
                        .map(|j| get(i, j).abs())
                        .sum::<f64>()
            })
            .fold(f64::NEG_INFINITY, f64::max)
    };
    match p {
        Norm::Inf => row_form(&|i, j| m.get(i, j)),
        Norm::One => row_form(&|i, j| m.get(j, i)),
        Norm::Two => {
            let k = normalising_exponent(max_abs(m));
            let sym = |i: usize, j: usize| scale_f64(0.5 * (m.get(i, j) + m.get(j, i)), k);
            let lam = if n <= STACK_DIM {
                let mut a = [0.0; STACK_DIM * STACK_DIM];
                for i in 0..n {
                    for j in 0..n {
                        a[i * n + j] = sym(i, j);
                    }
                }
                jacobi_lambda_max(&mut a[..n * n], n)
            } else {
                let s: Vec<f64> = (0..n * n).map(|t| sym(t / n, t % n)).collect();
                top_eigen(n, &s).map_or(f64::NAN, |(l, _)| l)
            };
            scale_f64(lam, -k)
        }
    }
}

/// Approximately ||M||_p: the closed forms for p = 1, inf; sigma_max(M) for p = 2, as
/// sqrt(lambda_max(G)) with the Gram matrix G = M^T M or M M^T, whichever is smaller.
///
/// # Panics
/// If `m` has no rows or no columns.
pub fn norm_approx(m: &Mat, p: Norm) -> f64 {
    let (r, c) = (m.rows(), m.cols());
    assert!(r > 0 && c > 0, "norm_approx needs a non-empty matrix");
    match p {
        Norm::Inf => (0..r)
            .map(|i| (0..c).map(|j| m.get(i, j).abs()).sum::<f64>())
            .fold(0.0, f64::max),
        Norm::One => (0..c)
            .map(|j| (0..r).map(|i| m.get(i, j).abs()).sum::<f64>())
            .fold(0.0, f64::max),
        Norm::Two => {
            let d = r.min(c);
            if d > STACK_DIM {
                return top_singular(m).map_or(f64::NAN, |(s, _, _)| s);
            }
            let k = normalising_exponent(max_abs(m));
            let x = |i: usize, j: usize| scale_f64(m.get(i, j), k);
            let mut g = [0.0; STACK_DIM * STACK_DIM];
            for a in 0..d {
                for b in 0..=a {
                    let v: f64 = if c <= r {
                        (0..r).map(|t| x(t, a) * x(t, b)).sum()
                    } else {
                        (0..c).map(|t| x(a, t) * x(b, t)).sum()
                    };
                    g[a * d + b] = v;
                    g[b * d + a] = v;
                }
            }
            let lam = jacobi_lambda_max(&mut g[..d * d], d);
            scale_f64(lam.max(0.0).sqrt(), -k)
        }
    }
}
