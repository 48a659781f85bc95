//! Approximate symmetric eigenvalues and singular vectors (non-rigorous). These only propose
//! values; every rigorous bound built from them is verified or evaluated in interval arithmetic.

use super::imat::Mat;
use crate::interval::Interval;

/// 2^k as an f64, exactly, for -1022 <= k <= 1023.
fn pow2(k: i32) -> f64 {
    debug_assert!((-1022..=1023).contains(&k));
    f64::from_bits(((1023 + k) as u64) << 52)
}

/// An exponent k such that 2^k * x lies roughly in [1, 2] for x > 0 finite (0 for x = 0).
pub(super) fn normalising_exponent(x: f64) -> i32 {
    if x > 0.0 && x.is_finite() {
        -(x.log2().floor() as i32)
    } else {
        0
    }
}

/// x * 2^k (in two exact-power steps so that any |k| <= 2100 is representable); an f64 result,
/// rounded to nearest: for approximate values only.
pub(super) fn scale_f64(x: f64, k: i32) -> f64 {
    let k1 = k / 2;
    x * pow2(k1.clamp(-1022, 1023)) * pow2((k - k1).clamp(-1022, 1023))
}

/// An interval enclosing { x * 2^k : x in `[x]` }.
pub(super) fn scale_interval(x: Interval, k: i32) -> Interval {
    let k1 = k / 2;
    x * pow2(k1.clamp(-1022, 1023)) * pow2((k - k1).clamp(-1022, 1023))
}

/// An upper bound of x * 2^k.
pub(super) fn scale_up(x: f64, k: i32) -> f64 {
    scale_interval(Interval::point(x), k).hi()
}

/// An approximate largest eigenvalue and unit eigenvector of the symmetric n x n matrix `a`
/// (row-major, only the lower triangle is read), by nalgebra's SymmetricEigen on a copy scaled
/// by a power of 2. `None` if the result is not finite.
pub(super) fn top_eigen(n: usize, a: &[f64]) -> Option<(f64, Vec<f64>)> {
    let maxabs = a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if !maxabs.is_finite() {
        return None;
    }
    if maxabs == 0.0 {
        let mut v = vec![0.0; n];
        v[0] = 1.0;
        return Some((0.0, v));
    }
    let k = normalising_exponent(maxabs);
    let m = nalgebra::DMatrix::from_fn(n, n, |i, j| {
        let (r, c) = if i >= j { (i, j) } else { (j, i) };
        scale_f64(a[r * n + c], k)
    });
    let eig = nalgebra::SymmetricEigen::new(m);
    let (imax, &lam) = eig
        .eigenvalues
        .iter()
        .enumerate()
        .max_by(|x, y| x.1.total_cmp(y.1))?;
    let v: Vec<f64> = eig.eigenvectors.column(imax).iter().copied().collect();
    let lam = scale_f64(lam, -k);
    (lam.is_finite() && v.iter().all(|x| x.is_finite())).then_some((lam, v))
}

/// Approximate top singular triple (sigma_max, u, v) of `m` by nalgebra's SVD on a copy scaled
/// by a power of 2. `None` if not finite.
pub(super) fn top_singular(m: &Mat) -> Option<(f64, Vec<f64>, Vec<f64>)> {
    let maxabs = m.as_slice().iter().fold(0.0_f64, |a, x| a.max(x.abs()));
    if !maxabs.is_finite() {
        return None;
    }
    let k = normalising_exponent(maxabs);
    let scaled = nalgebra::DMatrix::from_fn(m.rows(), m.cols(), |i, j| scale_f64(m.get(i, j), k));
    let svd = nalgebra::linalg::SVD::new(scaled, true, true);
    let (imax, &s) = svd
        .singular_values
        .iter()
        .enumerate()
        .max_by(|x, y| x.1.total_cmp(y.1))?;
    let u: Vec<f64> = svd.u.as_ref()?.column(imax).iter().copied().collect();
    let v: Vec<f64> = svd.v_t.as_ref()?.row(imax).iter().copied().collect();
    let s = scale_f64(s, -k);
    (s.is_finite() && u.iter().chain(&v).all(|x| x.is_finite())).then_some((s, u, v))
}

/// Largest sweep count of [`jacobi_lambda_max`]; cyclic Jacobi converges quadratically, so
/// 6 to 10 sweeps suffice for n <= 8 in practice.
const MAX_SWEEPS: usize = 30;

/// Approximate lambda_max of the symmetric n x n matrix `a` (row-major, full storage, modified
/// in place) by the cyclic Jacobi method. No allocation.
pub(super) fn jacobi_lambda_max(a: &mut [f64], n: usize) -> f64 {
    debug_assert_eq!(a.len(), n * n);
    let frob2: f64 = a.iter().map(|x| x * x).sum();
    if !frob2.is_finite() {
        return f64::NAN;
    }
    let tol = frob2 * (f64::EPSILON * f64::EPSILON);
    for _ in 0..MAX_SWEEPS {
        let mut off = 0.0;
        for p in 0..n {
            for q in p + 1..n {
                off += a[p * n + q] * a[p * n + q];
            }
        }
        if off <= tol {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                rotate(a, n, p, q);
            }
        }
    }
    (0..n)
        .map(|i| a[i * n + i])
        .fold(f64::NEG_INFINITY, f64::max)
}

/// One Jacobi rotation annihilating a_pq (Numerical Recipes' formulas, stable form of t).
fn rotate(a: &mut [f64], n: usize, p: usize, q: usize) {
    let apq = a[p * n + q];
    if apq == 0.0 {
        return;
    }
    let theta = (a[q * n + q] - a[p * n + p]) / (2.0 * apq);
    let t = if theta.abs() > 1.0e150 {
        0.5 / theta
    } else {
        theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
    };
    let c = 1.0 / (t * t + 1.0).sqrt();
    let s = t * c;
    a[p * n + p] -= t * apq;
    a[q * n + q] += t * apq;
    a[p * n + q] = 0.0;
    a[q * n + p] = 0.0;
    for k in 0..n {
        if k == p || k == q {
            continue;
        }
        let akp = a[k * n + p];
        let akq = a[k * n + q];
        let new_p = c * akp - s * akq;
        let new_q = s * akp + c * akq;
        a[k * n + p] = new_p;
        a[p * n + k] = new_p;
        a[k * n + q] = new_q;
        a[q * n + k] = new_q;
    }
}
