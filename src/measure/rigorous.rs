//! Rigorous bounds of mu_p and ||.||_p over interval matrices, and of |.|_p over interval
//! vectors, p in {1, 2, inf}.

use super::eig::{normalising_exponent, scale_interval, scale_up, top_eigen, top_singular};
use super::imat::IMat;
use super::verify::lambda_max_upper;
use super::MeasureError;
use crate::interval::{
    add_down, add_up, div_down, max_nan, mul_down, mul_up, sqrt_down, sqrt_up, Interval,
};
use crate::spec::Norm;

fn assert_square(m: &IMat, what: &str) {
    assert!(
        m.rows() > 0 && m.rows() == m.cols(),
        "{what} needs a non-empty square matrix, got {}x{}",
        m.rows(),
        m.cols()
    );
}

fn assert_nonempty(m: &IMat, what: &str) {
    assert!(
        m.rows() > 0 && m.cols() > 0,
        "{what} needs a non-empty matrix, got {}x{}",
        m.rows(),
        m.cols()
    );
}

/// A NaN (impossible by construction, but cheap to exclude) becomes the trivial lower bound.
fn or_neg_inf(x: f64) -> f64 {
    if x.is_nan() {
        f64::NEG_INFINITY
    } else {
        x
    }
}

/// max_i f(i) over 0..n; NaN when some f(i) is (an upper bound that failed must not pass as
/// the largest of the others; lower bounds turn NaN into the trivial bound explicitly).
fn max_over(n: usize, f: impl Fn(usize) -> f64) -> f64 {
    (0..n).map(f).fold(f64::NEG_INFINITY, max_nan)
}

/// An upper bound of sup { mu_p(M) : M in `[M]` }.
///
/// - p = inf: max_i (sup m_ii + sum_{j != i} mag m_ij), rounded up (exact up to rounding,
///   since each row's expression is maximised at one corner of the box);
/// - p = 1: the same on columns (mu_1(M) = mu_inf(M^T));
/// - p = 2: mu_2(M) = lambda_max((M + M^T) / 2), bounded by a verified lambda_max bound of the
///   interval symmetric part (see the `verify` module).
///
/// The result may be +inf if it overflows f64.
///
/// # Errors
/// `NonFinite` if an entry has an infinite endpoint.
///
/// # Panics
/// If `m` is not square or is empty.
pub fn mu_upper(m: &IMat, p: Norm) -> Result<f64, MeasureError> {
    assert_square(m, "mu_upper");
    m.check_finite()?;
    let n = m.rows();
    let row_form = |get: &dyn Fn(usize, usize) -> Interval| {
        max_over(n, |i| {
            (0..n).fold(get(i, i).hi(), |acc, j| {
                if j == i {
                    acc
                } else {
                    add_up(acc, get(i, j).mag())
                }
            })
        })
    };
    Ok(match p {
        Norm::Inf => row_form(&|i, j| m.get(i, j)),
        Norm::One => row_form(&|i, j| m.get(j, i)),
        Norm::Two => lambda_max_upper(&m.symmetric_part())?,
    })
}

/// An upper bound of sup { ||M||_p : M in `[M]` }.
///
/// - p = inf: max_i sum_j mag m_ij, rounded up; p = 1: the same on columns;
/// - p = 2: sigma_max(M) = lambda_max([[0, M], [M^T, 0]]), bounded by a verified lambda_max
///   bound of the interval embedding.
///
/// # Errors
/// `NonFinite` if an entry has an infinite endpoint.
///
/// # Panics
/// If `m` has no rows or no columns.
pub fn norm_upper(m: &IMat, p: Norm) -> Result<f64, MeasureError> {
    assert_nonempty(m, "norm_upper");
    m.check_finite()?;
    let (r, c) = (m.rows(), m.cols());
    Ok(match p {
        Norm::Inf => max_over(r, |i| (0..c).fold(0.0, |a, j| add_up(a, m.get(i, j).mag()))),
        Norm::One => max_over(c, |j| (0..r).fold(0.0, |a, i| add_up(a, m.get(i, j).mag()))),
        Norm::Two => {
            let e = IMat::from_fn(r + c, r + c, |i, j| {
                if i < r && j >= r {
                    m.get(i, j - r)
                } else if i >= r && j < r {
                    m.get(j, i - r)
                } else {
                    Interval::ZERO
                }
            });
            max_nan(lambda_max_upper(&e)?, 0.0)
        }
    })
}

/// A lower bound of inf { mu_p(M) : M in `[M]` }.
///
/// - p = inf: max_i (inf m_ii + sum_{j != i} mig m_ij), rounded down (the lower corner
///   minimises every row at once, so this is exact up to rounding); p = 1: on columns;
/// - p = 2: for any v != 0, mu_2(M) >= v^T M v / v^T v (Rayleigh); v ranges over the unit
///   vectors e_i and an approximate top eigenvector of the midpoint's symmetric part, the
///   quotient evaluated in interval arithmetic over `[M]` (lower endpoint).
///
/// Never fails: with infinite entries the bound may be -inf.
///
/// # Panics
/// If `m` is not square or is empty.
pub fn mu_lower(m: &IMat, p: Norm) -> f64 {
    assert_square(m, "mu_lower");
    let n = m.rows();
    let row_form = |get: &dyn Fn(usize, usize) -> Interval| {
        max_over(n, |i| {
            (0..n).fold(get(i, i).lo(), |acc, j| {
                if j == i {
                    acc
                } else {
                    add_down(acc, get(i, j).mig())
                }
            })
        })
    };
    or_neg_inf(match p {
        Norm::Inf => row_form(&|i, j| m.get(i, j)),
        Norm::One => row_form(&|i, j| m.get(j, i)),
        Norm::Two => {
            let diag = max_over(n, |i| m.get(i, i).lo());
            let s_mid = m.symmetric_part().mid();
            let rayleigh = top_eigen(n, s_mid.as_slice()).map_or(f64::NEG_INFINITY, |(_, v)| {
                let num = bilinear(m, &v, &v);
                let den: Interval = v.iter().map(|&x| Interval::point(x).sqr()).sum();
                if den.lo() > 0.0 {
                    (num / den).lo()
                } else {
                    f64::NEG_INFINITY
                }
            });
            max_nan(diag, or_neg_inf(rayleigh))
        }
    })
}

/// An enclosure of { u^T M v : M in `[M]` }.
fn bilinear(m: &IMat, u: &[f64], v: &[f64]) -> Interval {
    let mut acc = Interval::ZERO;
    for (i, &ui) in u.iter().enumerate() {
        for (j, &vj) in v.iter().enumerate() {
            acc += Interval::point(ui) * Interval::point(vj) * m.get(i, j);
        }
    }
    acc
}

/// A lower bound of inf { ||M||_p : M in `[M]` }.
///
/// - p = inf: max_i sum_j mig m_ij, rounded down; p = 1: on columns;
/// - p = 2: ||M||_2 >= |u^T M v| / (|u|_2 |v|_2) for any u, v != 0 (Cauchy-Schwarz), with u, v
///   approximate top singular vectors of the midpoint, evaluated over `[M]`; and
///   ||M||_2 >= max_ij mig m_ij.
///
/// # Panics
/// If `m` has no rows or no columns.
pub fn norm_lower(m: &IMat, p: Norm) -> f64 {
    assert_nonempty(m, "norm_lower");
    let (r, c) = (m.rows(), m.cols());
    let lower = match p {
        Norm::Inf => max_over(r, |i| {
            (0..c).fold(0.0, |a, j| add_down(a, m.get(i, j).mig()))
        }),
        Norm::One => max_over(c, |j| {
            (0..r).fold(0.0, |a, i| add_down(a, m.get(i, j).mig()))
        }),
        Norm::Two => {
            let entry = m
                .as_slice()
                .iter()
                .fold(0.0_f64, |a, x| max_nan(a, x.mig()));
            let sv = top_singular(&m.mid()).map_or(0.0, |(_, u, v)| {
                let num = bilinear(m, &u, &v).mig();
                let den = mul_up(vec_norm2_upper_f64(&u), vec_norm2_upper_f64(&v));
                if den > 0.0 && den.is_finite() {
                    div_down(num, den)
                } else {
                    0.0
                }
            });
            max_nan(entry, sv)
        }
    };
    or_neg_inf(lower).max(0.0)
}

fn vec_norm2_upper_f64(x: &[f64]) -> f64 {
    sqrt_up(x.iter().fold(0.0, |a, &y| add_up(a, mul_up(y, y))))
}

/// An upper bound of sup { |x|_p : x in `[x]` } (0 for an empty vector; +inf if an entry is
/// unbounded). For rank-one blocks, ||u v^T||_p = |u|_p |v|_{p*} with p* = `p.dual()`.
pub fn vec_norm_upper(x: &[Interval], p: Norm) -> f64 {
    match p {
        Norm::One => x.iter().fold(0.0, |a, y| add_up(a, y.mag())),
        Norm::Inf => x.iter().fold(0.0_f64, |a, y| max_nan(a, y.mag())),
        Norm::Two => {
            let maxmag = x.iter().fold(0.0_f64, |a, y| max_nan(a, y.mag()));
            if !maxmag.is_finite() {
                return f64::INFINITY;
            }
            // sqrt(sum (2^k |x_i|)^2) * 2^-k, every step rounded up.
            let k = normalising_exponent(maxmag);
            let sum = x.iter().fold(0.0, |a, y| {
                let s = scale_up(y.mag(), k);
                add_up(a, mul_up(s, s))
            });
            scale_up(sqrt_up(sum), -k)
        }
    }
}

/// A lower bound of inf { |x|_p : x in `[x]` }: the p-norm of the vector of mignitudes, rounded
/// down (each component is minimised independently).
pub fn vec_norm_lower(x: &[Interval], p: Norm) -> f64 {
    match p {
        Norm::One => x.iter().fold(0.0, |a, y| add_down(a, y.mig())),
        Norm::Inf => x.iter().fold(0.0_f64, |a, y| max_nan(a, y.mig())),
        Norm::Two => {
            let maxmig = x.iter().fold(0.0_f64, |a, y| max_nan(a, y.mig()));
            let k = normalising_exponent(maxmig);
            let sum = x.iter().fold(0.0, |a, y| {
                let s = scale_interval(Interval::point(y.mig()), k).lo();
                add_down(a, mul_down(s, s))
            });
            scale_interval(Interval::point(sqrt_down(sum)), -k)
                .lo()
                .max(0.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_nan_term_makes_the_maximum_nan() {
        assert!(max_over(3, |i| if i == 2 { f64::NAN } else { 1.0 }).is_nan());
        assert!(max_over(3, |i| i as f64) == 2.0);
    }
}
