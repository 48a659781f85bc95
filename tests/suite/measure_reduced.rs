//! The reduced matrices of Lemma 1 against a direct dense computation, and the approximate
//! measures against the double-double references.

use crate::util::measure::{ref_mu2, ref_mu_row, ref_norm2, ref_norm_row};
use crate::util::proptest_config;
use proptest::prelude::*;
use scalecert::measure::{
    mu_approx, norm_approx, Mat, MeasureError, ReducedBuilder, ReducedMatrix,
};
use scalecert::spec::Norm;

/// A random graph on n nodes: per row a diagonal value and off-diagonal (j, b) pairs, j != i,
/// possibly repeated.
/// One row: the diagonal value and the off-diagonal (column, value) pairs.
type Row = (f64, Vec<(usize, f64)>);

fn graph() -> impl Strategy<Value = (usize, Vec<Row>)> {
    (1usize..=12).prop_flat_map(|n| {
        let row = (
            -10.0f64..10.0,
            prop::collection::vec((0..n, 0.0f64..5.0), 0..=4),
        );
        (Just(n), prop::collection::vec(row, n)).prop_map(|(n, rows)| {
            let rows = rows
                .into_iter()
                .enumerate()
                .map(|(i, (d, off))| (d, off.into_iter().filter(|&(j, _)| j != i).collect()))
                .collect();
            (n, rows)
        })
    })
}

/// The dense N x N matrix of the rows (repeated columns summed).
fn dense(n: usize, rows: &[Row]) -> Vec<Vec<f64>> {
    let mut a = vec![vec![0.0; n]; n];
    for (i, (d, off)) in rows.iter().enumerate() {
        a[i][i] = *d;
        for &(j, b) in off {
            a[i][j] += b;
        }
    }
    a
}

fn build(n: usize, rows: &[Row]) -> ReducedMatrix {
    let mut b = ReducedBuilder::new(n, 5 * n);
    for (d, off) in rows {
        b.push_row(*d, off).unwrap();
    }
    b.finish().unwrap()
}

proptest! {
    #![proptest_config(proptest_config(300))]

    /// mu_inf(A_hat) and ||A_hat||_inf against the dense closed forms: the sparse sums add
    /// at most 6 terms with upward rounding, so they are within 1e-14 (relative to the row's
    /// absolute sum, <= 30) of the dense sums, never below the exact ones by more than the
    /// dense rounding; the arg max row attains the maximum.
    #[test]
    fn row_maxima_match_dense((n, rows) in graph()) {
        let a = dense(n, &rows);
        let r = build(n, &rows);
        prop_assert_eq!(r.nrows(), n);
        for (i, row) in a.iter().enumerate() {
            for (j, &x) in row.iter().enumerate() {
                prop_assert!((r.get(i, j) - x).abs() <= 1e-14 * (1.0 + x.abs()));
            }
        }
        let mu_rows: Vec<f64> = (0..n)
            .map(|i| a[i][i] + (0..n).filter(|&j| j != i).map(|j| a[i][j].abs()).sum::<f64>())
            .collect();
        let norm_rows: Vec<f64> = (0..n).map(|i| a[i].iter().map(|x| x.abs()).sum()).collect();
        let mu = r.mu_inf_upper();
        let nb = r.norm_inf_upper();
        let max_mu = mu_rows.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let max_norm = norm_rows.iter().copied().fold(0.0, f64::max);
        prop_assert!(mu.value >= max_mu - 1e-13 && mu.value <= max_mu + 1e-13);
        prop_assert!(nb.value >= max_norm - 1e-13 && nb.value <= max_norm + 1e-13);
        prop_assert!((mu_rows[mu.row] - max_mu).abs() <= 1e-13);
        prop_assert!((norm_rows[nb.row] - max_norm).abs() <= 1e-13);
        // from_csr on the builder's own arrays gives the same matrix.
        let f = r.as_faer();
        let again = ReducedMatrix::from_csr(
            n,
            f.symbolic().row_ptr().to_vec(),
            f.symbolic().col_idx().to_vec(),
            f.val().to_vec(),
        ).unwrap();
        prop_assert_eq!(again.mu_inf_upper(), mu);
        prop_assert_eq!(again.norm_inf_upper(), nb);
    }
}

#[test]
fn exact_dyadic_sums_are_exact() {
    // Row 0: -3 + (0.5 + 0.25) = -2.25; row 1: -1 + 1.5 = 0.5; row 2: -4 (no neighbours).
    // ||.||_inf rows: 3.75, 2.5, 4 => 4 at row 2; mu_inf = 0.5 at row 1.
    let mut b = ReducedBuilder::new(3, 6);
    b.push_row(-3.0, &[(2, 0.25), (1, 0.5)]).unwrap();
    b.push_row(-1.0, &[(0, 1.0), (0, 0.5)]).unwrap(); // repeated column: summed to 1.5
    b.push_row(-4.0, &[]).unwrap();
    let r = b.finish().unwrap();
    assert_eq!(r.nnz(), 6);
    assert_eq!(r.get(1, 0), 1.5);
    assert_eq!(r.mu_inf_upper().value, 0.5);
    assert_eq!(r.mu_inf_upper().row, 1);
    assert_eq!(r.norm_inf_upper().value, 4.0);
    assert_eq!(r.norm_inf_upper().row, 2);
}

#[test]
fn million_row_ring() {
    // A ring of 10^6 agents: A_hat_ii = -3 - (i mod 7) / 8, A_hat_{i, i+-1} = 1. Row sums
    // d_i + 2 are largest (-1) where i mod 7 = 0, first at row 0; ||.||_inf = 3 + 6/8 + 2 at row 6.
    let n = 1_000_000;
    let mut b = ReducedBuilder::new(n, 3 * n);
    for i in 0..n {
        let d = -3.0 - (i % 7) as f64 / 8.0;
        b.push_row(d, &[((i + 1) % n, 1.0), ((i + n - 1) % n, 1.0)])
            .unwrap();
    }
    let r = b.finish().unwrap();
    assert_eq!(r.nnz(), 3 * n);
    let mu = r.mu_inf_upper();
    assert_eq!((mu.value, mu.row), (-1.0, 0));
    let nb = r.norm_inf_upper();
    assert_eq!((nb.value, nb.row), (5.75, 6));
}

#[test]
fn invalid_entries_are_errors_with_messages() {
    let mut b = ReducedBuilder::new(2, 4);
    let e = b.push_row(-1.0, &[(1, -0.5)]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "reduced matrix row 0: off-diagonal entry (0, 1) = -0.5 is negative (it bounds a norm)"
    );
    let e = b.push_row(-1.0, &[(2, 0.5)]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "reduced matrix row 0: column 2 out of range (N = 2)"
    );
    let e = b.push_row(f64::NAN, &[]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "reduced matrix row 0: entry (0, 0) is not finite: NaN"
    );
    let e = b.push_row(-1.0, &[(0, 0.5)]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "reduced matrix row 0: off-diagonal entry given for column 0"
    );
    b.push_row(-1.0, &[(1, 0.5)]).unwrap();
    let e = b.clone().finish().unwrap_err();
    assert_eq!(
        e,
        MeasureError::RowCount {
            expected: 2,
            got: 1
        }
    );
    assert_eq!(e.to_string(), "reduced matrix: expected 2 rows, got 1");
    b.push_row(-1.0, &[]).unwrap();
    let e = b.push_row(-1.0, &[]).unwrap_err();
    assert_eq!(e.to_string(), "reduced matrix: expected 2 rows, got 3");
    assert_eq!(
        ReducedBuilder::new(0, 0).finish().unwrap_err().to_string(),
        "reduced matrix has no rows"
    );
    let e =
        ReducedMatrix::from_csr(2, vec![0, 2, 3], vec![1, 0, 1], vec![1.0, 1.0, 1.0]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "reduced matrix row 0: columns not strictly increasing"
    );
    let e = ReducedMatrix::from_csr(2, vec![0, 1, 3], vec![0, 1], vec![1.0, 1.0]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "reduced matrix row 0: inconsistent CSR arrays: row_ptr[0] = 0, row_ptr[N] = 3, 2 columns, 2 values"
    );
}

/// (rows, cols, entries) with entries m * 10^e, e in [-3, 3].
fn float_matrix(square: bool, max: usize) -> impl Strategy<Value = (usize, usize, Vec<f64>)> {
    (1..=max, 1..=max).prop_flat_map(move |(r, c)| {
        let c = if square { r } else { c };
        let e = (-1.0f64..1.0, -3i32..=3).prop_map(|(m, e)| m * 10f64.powi(e));
        (Just(r), Just(c), prop::collection::vec(e, r * c))
    })
}

proptest! {
    #![proptest_config(proptest_config(300))]

    /// mu_approx agrees with the double-double reference to 1e-12 ||M||_F (Jacobi in f64 is
    /// backward stable with error about n eps ||S||_F); sizes up to 10 exercise the
    /// nalgebra path for n > 8.
    #[test]
    fn mu_approx_matches_reference((n, _, m) in float_matrix(true, 10)) {
        let f = m.iter().map(|x| x * x).sum::<f64>().sqrt();
        let mat = Mat::from_vec(n, n, m.clone());
        let refs = [
            (Norm::One, ref_mu_row(&m, n, true)),
            (Norm::Two, ref_mu2(&m, n)),
            (Norm::Inf, ref_mu_row(&m, n, false)),
        ];
        for (p, r) in refs {
            let a = mu_approx(&mat, p);
            prop_assert!((a - r.to_f64()).abs() <= 1e-12 * f, "{p:?}: {a:e} vs {:e}", r.to_f64());
        }
    }

    /// norm_approx agrees with the reference: via the Gram matrix the error in sigma_max^2 is
    /// about n eps ||M||_F^2 and sigma_max >= ||M||_F / sqrt(n), so 1e-12 ||M||_F suffices.
    #[test]
    fn norm_approx_matches_reference((r, c, m) in float_matrix(false, 10)) {
        let f = m.iter().map(|x| x * x).sum::<f64>().sqrt();
        let mat = Mat::from_vec(r, c, m.clone());
        let refs = [
            (Norm::One, ref_norm_row(&m, r, c, true)),
            (Norm::Two, ref_norm2(&m, r, c)),
            (Norm::Inf, ref_norm_row(&m, r, c, false)),
        ];
        for (p, rf) in refs {
            let a = norm_approx(&mat, p);
            prop_assert!((a - rf.to_f64()).abs() <= 1e-12 * f, "{p:?}: {a:e} vs {:e}", rf.to_f64());
        }
    }
}
