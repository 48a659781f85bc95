//! Verified upper bounds of lambda_max over an interval symmetric matrix.
//!
//! A candidate u is accepted when the interval Cholesky factorisation of u I - `[S]` runs to the
//! end with every pivot's lower endpoint > 0. For any symmetric member S of `[S]`, the exact
//! Cholesky factorisation of u I - S computes, step by step, real numbers lying inside the
//! intervals computed here (inclusion property of interval arithmetic; only the lower triangle
//! is read, and a symmetric member is determined by its lower triangle). So all its pivots are
//! positive, u I - S = L L^T with L nonsingular, u I - S is positive definite and
//! lambda_max(S) < u.

use super::eig::{normalising_exponent, scale_interval, scale_up, top_eigen};
use super::imat::IMat;
use super::MeasureError;
use crate::interval::{add_up, mul_up, sqrt_up, Interval};

/// Number of shifts tried on the midpoint matrix, each 4 times the previous one.
const SHIFT_ATTEMPTS: u32 = 8;
/// Bisection steps between lambda_max(S_mid) and the fallback bound for wide matrices.
const BISECTION_STEPS: u32 = 24;

/// Whether u I - S is proved positive definite for every symmetric S in `[S]` (module doc).
/// `work` is scratch space for the interval factor L.
fn shifted_is_pd(s: &IMat, u: f64, work: &mut [Interval]) -> bool {
    let n = s.rows();
    for j in 0..n {
        let mut d = Interval::point(u) - s.get(j, j);
        for k in 0..j {
            d -= work[j * n + k].sqr();
        }
        if d.lo() <= 0.0 {
            return false;
        }
        let Some(ljj) = d.sqrt() else {
            return false;
        };
        work[j * n + j] = ljj;
        for i in j + 1..n {
            let mut x = -s.get(i, j);
            for k in 0..j {
                x -= work[i * n + k] * work[j * n + k];
            }
            work[i * n + j] = x / ljj;
        }
    }
    true
}

/// Gershgorin: lambda_max(S) <= max_i (s_ii + sum_{j != i} |s_ij|) for every member, rounded up.
fn gershgorin_upper(s: &IMat) -> f64 {
    let n = s.rows();
    (0..n)
        .map(|i| {
            (0..n).fold(s.get(i, i).hi(), |acc, j| {
                if j == i {
                    acc
                } else {
                    add_up(acc, s.get(i, j).mag())
                }
            })
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// An upper bound of ||R||_2 for the entry-wise radius R of `[S]`: min(||R||_F, ||R||_inf)
/// (R is symmetric, so ||R||_2 <= sqrt(||R||_1 ||R||_inf) = ||R||_inf), rounded up.
fn radius_norm_upper(s: &IMat) -> f64 {
    let n = s.rows();
    let r = s.rad();
    let frob2 = r
        .as_slice()
        .iter()
        .fold(0.0, |acc, &x| add_up(acc, mul_up(x, x)));
    let inf = (0..n)
        .map(|i| (0..n).fold(0.0, |acc, j| add_up(acc, r.get(i, j))))
        .fold(0.0, f64::max);
    sqrt_up(frob2).min(inf)
}

/// A rigorous upper bound of sup { lambda_max(S) : S symmetric, S in `[S]` }.
///
/// Only the lower triangle of `s` is read. Tries, in order: the interval Cholesky test of
/// u I - S_mid for u just above an approximate lambda_max(S_mid) (shift 2^-44 |theta| +
/// 2 (n + 1) eps ||S||_F, four times larger on each retry); for a non-point `[S]`, a bisection
/// with the interval Cholesky test on `[S]` itself between theta and the fallback
/// lambda_max(S_mid) + ||S_rad||_2 (Weyl). Gershgorin's bound is always a candidate; the
/// smallest verified value is returned (possibly +inf on overflow).
///
/// # Panics
/// If `s` is not square or is empty.
pub(super) fn lambda_max_upper(s: &IMat) -> Result<f64, MeasureError> {
    let n = s.rows();
    assert!(
        n > 0 && s.cols() == n,
        "lambda_max_upper: need a non-empty square matrix"
    );
    s.check_finite()?;
    if n == 1 {
        return Ok(s.get(0, 0).hi());
    }
    let maxmag = s.max_mag();
    if maxmag == 0.0 {
        return Ok(0.0);
    }
    // Work with 2^k [S] (max entry near 1) so that no product overflows or underflows badly;
    // lambda_max scales by the same exact factor.
    let k = normalising_exponent(maxmag);
    let ss = IMat::from_fn(n, n, |i, j| {
        let (r, c) = if i >= j { (i, j) } else { (j, i) };
        scale_interval(s.get(r, c), k)
    });
    let gersh = gershgorin_upper(&ss);
    let mid = ss.mid();
    let Some((theta, _)) = top_eigen(n, mid.as_slice()) else {
        return Ok(scale_up(gersh, -k));
    };
    let frob = sqrt_up(
        ss.as_slice()
            .iter()
            .fold(0.0, |acc, x| add_up(acc, mul_up(x.mag(), x.mag()))),
    );
    let delta0 = theta.abs() * 2f64.powi(-44) + 2.0 * (n as f64 + 1.0) * f64::EPSILON * frob;
    let mut work = vec![Interval::ZERO; n * n];

    let point_mid = IMat::from_mat(&mid);
    let mut u_mid = gershgorin_upper(&point_mid);
    let mut shift = delta0;
    for _ in 0..SHIFT_ATTEMPTS {
        let u = theta + shift;
        if u >= u_mid {
            break;
        }
        if shifted_is_pd(&point_mid, u, &mut work) {
            u_mid = u;
            break;
        }
        shift *= 4.0;
    }
    if ss.is_point() {
        return Ok(scale_up(u_mid.min(gersh), -k));
    }

    let mut hi = add_up(u_mid, radius_norm_upper(&ss)).min(gersh);
    let mut lo = theta;
    for _ in 0..BISECTION_STEPS {
        if hi - lo <= delta0 {
            break;
        }
        let m = lo + 0.5 * (hi - lo);
        if shifted_is_pd(&ss, m, &mut work) {
            hi = m;
        } else {
            lo = m;
        }
    }
    Ok(scale_up(hi, -k))
}
