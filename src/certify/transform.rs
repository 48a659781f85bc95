//! The block transform T_i = upper bidiagonal with ones on the diagonal and alpha_1..alpha_q
//! above it (Kronecker I_n), the same for every agent, and its inverse in closed form.

use crate::interval::Interval;
use crate::measure::IMat;

/// T(alpha) for alpha in an interval box (a point box for a fixed transform).
pub fn t_matrix(alpha: &[Interval]) -> IMat {
    let m = alpha.len() + 1;
    let mut t = IMat::identity(m);
    for (k, &a) in alpha.iter().enumerate() {
        t.set(k, k + 1, a);
    }
    t
}

/// T(alpha)^-1: (T^-1)_{k,m} = prod_{l=k}^{m-1} (-alpha_l) for m >= k, zero below.
/// Each alpha appears at most once in each entry, so over a box the entries are the exact
/// ranges up to rounding.
pub fn t_inverse(alpha: &[Interval]) -> IMat {
    let m = alpha.len() + 1;
    let mut ti = IMat::identity(m);
    for k in 0..m {
        let mut p = Interval::ONE;
        for (l, &a) in alpha.iter().enumerate().skip(k) {
            p *= -a;
            ti.set(k, l + 1, p);
        }
    }
    ti
}

/// The first row of T^-1, e_0^T T^-1 = (1, -alpha_1, alpha_1 alpha_2, ...).
pub fn t_inverse_first_row(alpha: &[Interval]) -> Vec<Interval> {
    let mut row = Vec::with_capacity(alpha.len() + 1);
    let mut p = Interval::ONE;
    row.push(p);
    for &a in alpha {
        p *= -a;
        row.push(p);
    }
    row
}

/// T u for a column vector u: (T u)_k = u_k + alpha_k u_{k+1}.
pub fn t_times(alpha: &[Interval], u: &[Interval]) -> Vec<Interval> {
    (0..u.len())
        .map(|k| {
            if k < alpha.len() {
                u[k] + alpha[k] * u[k + 1]
            } else {
                u[k]
            }
        })
        .collect()
}
