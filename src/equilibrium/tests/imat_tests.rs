//! The interval matrix-vector helpers against exact rational arithmetic.

use crate::equilibrium::imat::{dense_mat_vec, Preconditioner};
use crate::equilibrium::SparseRows;
use crate::interval::Interval;
use num_rational::BigRational;
use num_traits::{Signed, Zero};

fn rat(x: f64) -> BigRational {
    BigRational::from_float(x).expect("finite double")
}

/// The exact range {y x : x in v} of a real y times an interval, as rationals.
fn exact_scaled(y: f64, v: Interval) -> (BigRational, BigRational) {
    let (a, b) = (rat(y) * rat(v.lo()), rat(y) * rat(v.hi()));
    if a <= b {
        (a, b)
    } else {
        (b, a)
    }
}

/// Inexact doubles (thirds, tenths) so every product and sum rounds.
const Y: [f64; 9] = [
    1.0 / 3.0,
    -0.1,
    2.0,
    0.7,
    1e-3,
    -1.0 / 7.0,
    0.0,
    5.0 / 3.0,
    -0.3,
];

fn v() -> Vec<Interval> {
    vec![
        Interval::new(0.1, 0.2),
        Interval::new(-1.0 / 3.0, 0.25),
        Interval::new(-0.7, -0.6),
    ]
}

#[test]
fn dense_mat_vec_encloses_the_exact_range_tightly() {
    let v = v();
    let out = dense_mat_vec(3, &Y, &v);
    for (i, got) in out.iter().enumerate() {
        // The exact range of a sum of independent terms is the sum of their ranges.
        let (mut lo, mut hi) = (BigRational::zero(), BigRational::zero());
        for k in 0..3 {
            let (a, b) = exact_scaled(Y[i * 3 + k], v[k]);
            lo += a;
            hi += b;
        }
        assert!(
            rat(got.lo()) <= lo,
            "row {i}: {got} misses the exact lower end"
        );
        assert!(
            rat(got.hi()) >= hi,
            "row {i}: {got} misses the exact upper end"
        );
        // Outward rounding of 3 products and 3 sums: a few ulps, no more.
        let slack = rat(8.0 * f64::EPSILON);
        assert!(
            lo - rat(got.lo()) <= slack.clone(),
            "row {i} too wide below"
        );
        assert!(rat(got.hi()) - hi <= slack, "row {i} too wide above");
    }
}

#[test]
fn contraction_rows_bound_the_exact_row_sums() {
    // J with interval entries in a sparse pattern; c_i must bound sum_j |(I - Y J)_ij| for
    // every J in it, i.e. sum_j max |.| over the exact range of each entry.
    let mut jx = SparseRows::new(3);
    jx.push_row([(0, Interval::new(2.9, 3.1)), (2, Interval::new(-0.2, 0.1))]);
    // Row 1 has no diagonal entry (the diagonal preconditioner adds the 1 of I).
    jx.push_row([(0, Interval::new(1.0 / 3.0, 0.5))]);
    jx.push_row([(0, Interval::new(0.1, 0.1)), (2, Interval::new(-4.0, -3.9))]);
    let dense = Preconditioner::Dense {
        m: 3,
        y: Y.to_vec(),
    };
    let got = dense.contraction_rows(&jx);
    for (i, &ci) in got.iter().enumerate() {
        let mut exact = BigRational::zero();
        for j in 0..3 {
            // Entry (i, j) = delta_ij - sum_k y_ik J_kj, each J_kj independent.
            let delta = if i == j { 1.0 } else { 0.0 };
            let (mut lo, mut hi) = (rat(delta), rat(delta));
            for k in 0..3 {
                if let Some(&jkj) = jx.get(k, j) {
                    let (a, b) = exact_scaled(Y[i * 3 + k], jkj);
                    lo -= b;
                    hi -= a;
                }
            }
            exact += lo.abs().max(hi.abs());
        }
        assert!(rat(ci) >= exact, "row {i}: {ci} below the exact row sum");
        assert!(rat(ci) - exact <= rat(1e-14), "row {i}: {ci} not tight");
    }
    // The diagonal preconditioner: row i is e_i - d_i J_i.
    let d = vec![1.0 / 3.0, 2.5, -0.25];
    let got = Preconditioner::Diagonal(d.clone()).contraction_rows(&jx);
    for (i, &ci) in got.iter().enumerate() {
        let mut exact = BigRational::zero();
        let mut diagonal_seen = false;
        let (cols, vals) = jx.row(i);
        for (&j, &jij) in cols.iter().zip(vals) {
            let (a, b) = exact_scaled(d[i], jij);
            let delta = if i == j {
                diagonal_seen = true;
                rat(1.0)
            } else {
                BigRational::zero()
            };
            let (lo, hi) = (&delta - b, delta - a);
            exact += lo.abs().max(hi.abs());
        }
        if !diagonal_seen {
            exact += rat(1.0);
        }
        assert!(
            rat(ci) >= exact,
            "diagonal row {i}: {ci} below the exact row sum"
        );
        assert!(
            rat(ci) - exact <= rat(1e-14),
            "diagonal row {i}: {ci} not tight"
        );
    }
}
