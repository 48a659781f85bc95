//! Bounds and approximations against closed forms derived by hand (derivations in comments),
//! edge cases (1 x 1, zero, huge, tiny) and error messages.

use crate::util::measure::{ref_mu2, ref_norm2};
use scalecert::interval::Interval;
use scalecert::measure::{
    mu_approx, mu_lower, mu_upper, norm_approx, norm_lower, norm_upper, vec_norm_lower,
    vec_norm_upper, IMat, Mat, MeasureError,
};
use scalecert::spec::Norm;

/// Checks lower <= exact <= upper with both within `rel` * max(|exact|, 1) of exact.
fn assert_encloses(lo: f64, up: f64, exact: f64, rel: f64, what: &str) {
    let tol = rel * exact.abs().max(1.0);
    assert!(
        lo <= exact && exact <= up,
        "{what}: [{lo:e}, {up:e}] misses {exact:e}"
    );
    assert!(
        up - exact <= tol && exact - lo <= tol,
        "{what}: [{lo:e}, {up:e}] loose around {exact:e}"
    );
}

fn check_mu(rows: &[&[f64]], p: Norm, exact: f64, rel: f64) {
    let m = IMat::from_f64_rows(rows);
    assert_encloses(
        mu_lower(&m, p),
        mu_upper(&m, p).unwrap(),
        exact,
        rel,
        &format!("mu_{p:?}"),
    );
}

fn check_norm(rows: &[&[f64]], p: Norm, exact: f64, rel: f64) {
    let m = IMat::from_f64_rows(rows);
    assert_encloses(
        norm_lower(&m, p),
        norm_upper(&m, p).unwrap(),
        exact,
        rel,
        &format!("norm_{p:?}"),
    );
}

#[test]
fn symmetric_2x2_eigenvalues() {
    // lambda_max [[a, b], [b, c]] = (a + c)/2 + sqrt(((a - c)/2)^2 + b^2).
    // [[2, 1], [1, 2]]: 2 + 1 = 3.  [[1, 2], [2, -2]]: -0.5 + sqrt(2.25 + 4) = 2.
    check_mu(&[&[2.0, 1.0], &[1.0, 2.0]], Norm::Two, 3.0, 1e-13);
    check_mu(&[&[1.0, 2.0], &[2.0, -2.0]], Norm::Two, 2.0, 1e-13);
    // Symmetric, so ||.||_2 = max |lambda| = max(|3|, |1|) = 3 and max(|2|, |-3|) = 3.
    check_norm(&[&[2.0, 1.0], &[1.0, 2.0]], Norm::Two, 3.0, 1e-13);
    check_norm(&[&[1.0, 2.0], &[2.0, -2.0]], Norm::Two, 3.0, 1e-13);
}

#[test]
fn mu2_of_general_2x2() {
    // mu_2 [[a, b], [c, d]] = lambda_max [[a, (b + c)/2], [(b + c)/2, d]].
    // [[-3, 4], [0, -3]]: symmetric part [[-3, 2], [2, -3]], eigenvalues -3 +- 2: mu_2 = -1,
    // although both eigenvalues of the matrix itself are -3.
    check_mu(&[&[-3.0, 4.0], &[0.0, -3.0]], Norm::Two, -1.0, 1e-13);
    // [[0, 1], [-1, 0]] (a rotation generator): symmetric part 0, mu_2 = 0; ||.||_2 = 1.
    check_mu(&[&[0.0, 1.0], &[-1.0, 0.0]], Norm::Two, 0.0, 1e-13);
    check_norm(&[&[0.0, 1.0], &[-1.0, 0.0]], Norm::Two, 1.0, 1e-13);
    // [[1, 1e8], [0, 1]]: symmetric part [[1, 5e7], [5e7, 1]], mu_2 = 1 + 5e7 exactly.
    check_mu(&[&[1.0, 1e8], &[0.0, 1.0]], Norm::Two, 1.0 + 5e7, 1e-13);
}

#[test]
fn rank_one_norms() {
    // u = (1, 2, 2), |u|_2 = 3, |u|_1 = 5, |u|_inf = 2; v = (3, 4), |v|_2 = 5, |v|_1 = 7,
    // |v|_inf = 4. ||u v^T||_p = |u|_p |v|_{p*}: p = 2: 15, p = 1: 5 * 4 = 20, p = inf: 2 * 7 = 14.
    let u = [1.0, 2.0, 2.0];
    let v = [3.0, 4.0];
    let rows: Vec<Vec<f64>> = u
        .iter()
        .map(|a| v.iter().map(|b| a * b).collect())
        .collect();
    let rows: Vec<&[f64]> = rows.iter().map(|r| r.as_slice()).collect();
    check_norm(&rows, Norm::Two, 15.0, 1e-13);
    check_norm(&rows, Norm::One, 20.0, 0.0);
    check_norm(&rows, Norm::Inf, 14.0, 0.0);
    let iu: Vec<Interval> = u.iter().map(|&x| Interval::point(x)).collect();
    let iv: Vec<Interval> = v.iter().map(|&x| Interval::point(x)).collect();
    for (p, nu, nv) in [
        (Norm::Two, 3.0, 5.0),
        (Norm::One, 5.0, 4.0),
        (Norm::Inf, 2.0, 7.0),
    ] {
        assert_encloses(
            vec_norm_lower(&iu, p),
            vec_norm_upper(&iu, p),
            nu,
            1e-15,
            "|u|",
        );
        assert_encloses(
            vec_norm_lower(&iv, p.dual()),
            vec_norm_upper(&iv, p.dual()),
            nv,
            1e-15,
            "|v|",
        );
    }
}

#[test]
fn interval_vector_norms() {
    // x = ([-1, 2], [3, 4], [-0.5, 0.5]): sup |x|_1 = 2 + 4 + 0.5 = 6.5, inf |x|_1 = 0 + 3 + 0 = 3;
    // sup |x|_2 = sqrt(4 + 16 + 0.25) = 4.5, inf |x|_2 = 3; sup |x|_inf = 4, inf = 3.
    let x = [
        Interval::new(-1.0, 2.0),
        Interval::new(3.0, 4.0),
        Interval::new(-0.5, 0.5),
    ];
    assert_eq!(vec_norm_upper(&x, Norm::One), 6.5);
    assert_eq!(vec_norm_lower(&x, Norm::One), 3.0);
    let (up, lo) = (vec_norm_upper(&x, Norm::Two), vec_norm_lower(&x, Norm::Two));
    assert!(
        (4.5..=4.5 * (1.0 + 1e-15)).contains(&up),
        "sup |x|_2 = {up:e}"
    );
    assert!(
        (3.0 * (1.0 - 1e-15)..=3.0).contains(&lo),
        "inf |x|_2 = {lo:e}"
    );
    assert_eq!(vec_norm_upper(&x, Norm::Inf), 4.0);
    assert_eq!(vec_norm_lower(&x, Norm::Inf), 3.0);
    // Huge and tiny: |(3, 4) * 2^1000|_2 = 5 * 2^1000 (squares would overflow unscaled) and
    // |(3, 4) * 2^-1060|_2 = 5 * 2^-1060 (squares would underflow).
    for s in [1000, -1060] {
        let f = 2f64.powi(s);
        let y = [Interval::point(3.0 * f), Interval::point(4.0 * f)];
        let up = vec_norm_upper(&y, Norm::Two);
        let lo = vec_norm_lower(&y, Norm::Two);
        assert!(lo <= 5.0 * f && 5.0 * f <= up, "2^{s}: [{lo:e}, {up:e}]");
        assert!(up <= 5.0 * f * (1.0 + 1e-14) + 1e-320 && lo >= 5.0 * f * (1.0 - 1e-14) - 1e-320);
    }
}

#[test]
fn mu_inf_and_mu_1_by_hand() {
    // M = [[-5, 1, -2], [3, -4, 0.5], [1, 2, -1]].
    // Rows: -5 + 1 + 2 = -2; -4 + 3 + 0.5 = -0.5; -1 + 1 + 2 = 2          => mu_inf = 2.
    // Columns: -5 + 3 + 1 = -1; -4 + 1 + 2 = -1; -1 + 2 + 0.5 = 1.5       => mu_1 = 1.5.
    // |rows|: 8, 7.5, 4 => ||M||_inf = 8; |columns|: 9, 7, 3.5 => ||M||_1 = 9.
    // All partial sums are exact in binary, so the bounds are exact.
    let m = IMat::from_f64_rows(&[[-5.0, 1.0, -2.0], [3.0, -4.0, 0.5], [1.0, 2.0, -1.0]]);
    assert_eq!(mu_upper(&m, Norm::Inf).unwrap(), 2.0);
    assert_eq!(mu_lower(&m, Norm::Inf), 2.0);
    assert_eq!(mu_upper(&m, Norm::One).unwrap(), 1.5);
    assert_eq!(mu_lower(&m, Norm::One), 1.5);
    assert_eq!(norm_upper(&m, Norm::Inf).unwrap(), 8.0);
    assert_eq!(norm_lower(&m, Norm::Inf), 8.0);
    assert_eq!(norm_upper(&m, Norm::One).unwrap(), 9.0);
    assert_eq!(norm_lower(&m, Norm::One), 9.0);
    let f = Mat::from_rows(&[[-5.0, 1.0, -2.0], [3.0, -4.0, 0.5], [1.0, 2.0, -1.0]]);
    assert_eq!(mu_approx(&f, Norm::Inf), 2.0);
    assert_eq!(mu_approx(&f, Norm::One), 1.5);
    assert_eq!(norm_approx(&f, Norm::Inf), 8.0);
    assert_eq!(norm_approx(&f, Norm::One), 9.0);
}

#[test]
fn interval_mu_inf_by_hand() {
    // [[[-3, -2], [-1, 0.5]], [[1, 2], [-4, -3]]]: sup rows: -2 + 1 = -1, -3 + 2 = -1 => -1;
    // inf rows: -3 + 0 = -3, -4 + 1 = -3 => -3.
    let m = IMat::from_vec(
        2,
        2,
        vec![
            Interval::new(-3.0, -2.0),
            Interval::new(-1.0, 0.5),
            Interval::new(1.0, 2.0),
            Interval::new(-4.0, -3.0),
        ],
    );
    assert_eq!(mu_upper(&m, Norm::Inf).unwrap(), -1.0);
    assert_eq!(mu_lower(&m, Norm::Inf), -3.0);
}

#[test]
fn companion_like_3x3() {
    // C = [[-a0, 1, 0], [-a1, 0, 1], [-a2, 0, 0]] with (a0, a1, a2) = (6, 11, 6).
    // Rows: -6 + 1 = -5; 11 + 1 = 12; 6 => mu_inf = 12. Columns: -6 + 11 + 6 = 11; 1; 1 => mu_1 = 11.
    // ||C||_inf = max(7, 12, 6) = 12, ||C||_1 = max(23, 1, 1) = 23.
    let c = [[-6.0, 1.0, 0.0], [-11.0, 0.0, 1.0], [-6.0, 0.0, 0.0]];
    let rows: Vec<&[f64]> = c.iter().map(|r| r.as_slice()).collect();
    check_mu(&rows, Norm::Inf, 12.0, 0.0);
    check_mu(&rows, Norm::One, 11.0, 0.0);
    check_norm(&rows, Norm::Inf, 12.0, 0.0);
    check_norm(&rows, Norm::One, 23.0, 0.0);
    // p = 2 against the double-double Jacobi reference.
    let flat: Vec<f64> = c.iter().flatten().copied().collect();
    check_mu(&rows, Norm::Two, ref_mu2(&flat, 3).to_f64(), 1e-13);
    check_norm(&rows, Norm::Two, ref_norm2(&flat, 3, 3).to_f64(), 1e-13);
    // (a0, a1, a2) = (0, 1, 0): C = [[0, 1, 0], [-1, 0, 1], [0, 0, 0]]. Symmetric part
    // [[0, 0, 0], [0, 0, 1/2], [0, 1/2, 0]] has eigenvalues 0, +-1/2 => mu_2 = 1/2.
    // C^T C = [[1, 0, -1], [0, 1, 0], [-1, 0, 1]] has eigenvalues 2, 1, 0 => ||C||_2 = sqrt 2.
    let c0: [&[f64]; 3] = [&[0.0, 1.0, 0.0], &[-1.0, 0.0, 1.0], &[0.0, 0.0, 0.0]];
    check_mu(&c0, Norm::Two, 0.5, 1e-13);
    check_norm(&c0, Norm::Two, 2f64.sqrt(), 1e-13);
    let f = Mat::from_rows(&c0);
    assert!((mu_approx(&f, Norm::Two) - 0.5).abs() < 1e-14);
    assert!((norm_approx(&f, Norm::Two) - 2f64.sqrt()).abs() < 1e-14);
}

#[test]
fn one_by_one_and_zero() {
    // mu_p([a]) = a and ||[a]||_p = |a| for every p.
    for a in [-7.25_f64, 0.0, 3.0, 1e-310, -1e300] {
        let m = IMat::from_f64_rows(&[[a]]);
        for p in [Norm::One, Norm::Two, Norm::Inf] {
            assert_eq!(mu_upper(&m, p).unwrap(), a, "mu_{p:?}([{a}])");
            assert!(mu_lower(&m, p) <= a && mu_lower(&m, p) >= a - 1e-15 * a.abs());
            let up = norm_upper(&m, p).unwrap();
            assert!(
                up >= a.abs() && up <= a.abs() * (1.0 + 1e-13) + 1e-320,
                "norm_{p:?}([{a}]) = {up:e}"
            );
            assert!(norm_lower(&m, p) <= a.abs());
        }
    }
    let z = IMat::zeros(4, 4);
    for p in [Norm::One, Norm::Two, Norm::Inf] {
        assert_eq!(mu_upper(&z, p).unwrap(), 0.0);
        assert_eq!(norm_upper(&z, p).unwrap(), 0.0);
        assert_eq!(mu_lower(&z, p), 0.0);
        assert_eq!(norm_lower(&z, p), 0.0);
    }
    // mu_p(I_n) = 1 and ||I_n||_p = 1.
    let id = IMat::identity(5);
    for p in [Norm::One, Norm::Two, Norm::Inf] {
        assert_encloses(
            mu_lower(&id, p),
            mu_upper(&id, p).unwrap(),
            1.0,
            1e-13,
            "mu(I)",
        );
        assert_encloses(
            norm_lower(&id, p),
            norm_upper(&id, p).unwrap(),
            1.0,
            1e-13,
            "norm(I)",
        );
    }
}

#[test]
fn huge_and_tiny_scales() {
    // mu_2 and ||.||_2 are positively homogeneous: f(2^s M) = 2^s f(M). With
    // M = [[-3, 4], [0, -3]] (mu_2 = -1, see above) and
    // ||M||_2 = sqrt(lambda_max(M^T M)), M^T M = [[9, -12], [-12, 25]]: 17 + sqrt(64 + 144) = 17 + sqrt 208.
    let norm = (17.0 + 208f64.sqrt()).sqrt();
    for s in [1000, 300, -300, -1040] {
        let f = 2f64.powi(s);
        let m = IMat::from_f64_rows(&[[-3.0 * f, 4.0 * f], [0.0, -3.0 * f]]);
        let (lo, up) = (mu_lower(&m, Norm::Two), mu_upper(&m, Norm::Two).unwrap());
        assert!(lo <= -f && -f <= up, "2^{s}: mu_2 in [{lo:e}, {up:e}]");
        assert!(
            up - (-f) <= 1e-12 * f + 1e-320,
            "2^{s}: mu_2 upper {up:e} loose"
        );
        let (lo, up) = (
            norm_lower(&m, Norm::Two),
            norm_upper(&m, Norm::Two).unwrap(),
        );
        assert!(
            lo <= norm * f * (1.0 + 1e-15) && norm * f * (1.0 - 1e-15) <= up,
            "2^{s}: norm in [{lo:e}, {up:e}]"
        );
        assert!(
            up <= norm * f * (1.0 + 1e-12) + 1e-320,
            "2^{s}: norm upper {up:e} loose"
        );
    }
}

#[test]
fn wide_interval_matrix_uses_a_sound_bound() {
    // [[-1 +- 10, 0 +- 10], [0 +- 10, -1 +- 10]]: the member [[9, 10], [10, 9]] has mu_2 = 19
    // (eigenvalues 9 +- 10); Gershgorin on the sup gives 9 + 10 = 19, so sup mu_2 = 19 exactly.
    let e = Interval::new(-10.0, 10.0);
    let d = Interval::new(-11.0, 9.0);
    let m = IMat::from_vec(2, 2, vec![d, e, e, d]);
    let up = mu_upper(&m, Norm::Two).unwrap();
    assert!((19.0..=19.0 * (1.0 + 1e-12)).contains(&up), "{up}");
}

#[test]
fn non_finite_entry_is_an_error() {
    let m = IMat::from_vec(
        2,
        2,
        vec![
            Interval::ONE,
            Interval::new(1.0, f64::INFINITY),
            Interval::ZERO,
            Interval::ONE,
        ],
    );
    let msg = "matrix entry (0, 1) is not finite: [1e0, inf]";
    for p in [Norm::One, Norm::Two, Norm::Inf] {
        let err = mu_upper(&m, p).unwrap_err();
        assert!(matches!(
            err,
            MeasureError::NonFinite { row: 0, col: 1, .. }
        ));
        assert_eq!(err.to_string(), msg);
        assert_eq!(norm_upper(&m, p).unwrap_err().to_string(), msg);
        // Lower bounds stay valid (possibly trivial) and never NaN.
        assert!(!mu_lower(&m, p).is_nan());
        assert!(!norm_lower(&m, p).is_nan());
    }
}

#[test]
#[should_panic(expected = "mu_upper needs a non-empty square matrix, got 2x3")]
fn mu_of_rectangular_matrix_panics() {
    let _ = mu_upper(&IMat::zeros(2, 3), Norm::Inf);
}

#[test]
fn matrix_algebra() {
    // [A] [B] with A = [[1, 2], [3, 4]], B = [[0, 1], [1, 0]] is [[2, 1], [4, 3]];
    // (A + A^T)/2 = [[1, 2.5], [2.5, 4]]; A - A = 0; 2 A = [[2, 4], [6, 8]].
    let a = IMat::from_f64_rows(&[[1.0, 2.0], [3.0, 4.0]]);
    let b = IMat::from_f64_rows(&[[0.0, 1.0], [1.0, 0.0]]);
    assert_eq!(&a * &b, IMat::from_f64_rows(&[[2.0, 1.0], [4.0, 3.0]]));
    assert_eq!(
        a.symmetric_part(),
        IMat::from_f64_rows(&[[1.0, 2.5], [2.5, 4.0]])
    );
    assert_eq!(&a - &a, IMat::zeros(2, 2));
    assert_eq!(&a + &a, a.scale(Interval::point(2.0)));
    assert_eq!(a.transpose().get(0, 1), Interval::point(3.0));
    assert_eq!(&IMat::identity(2) * &a, a);
    // [1, 3] * [-1, 2] = [-3, 6]: the product of interval matrices encloses every product.
    let x = IMat::from_vec(1, 1, vec![Interval::new(1.0, 3.0)]);
    let y = IMat::from_vec(1, 1, vec![Interval::new(-1.0, 2.0)]);
    assert_eq!((&x * &y).get(0, 0), Interval::new(-3.0, 6.0));
    assert_eq!(x.mid().get(0, 0), 2.0);
    assert_eq!(x.rad().get(0, 0), 1.0);
}
