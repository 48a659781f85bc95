//! Rigorous bounds against independent double-double references (tests/suite/util/measure.rs):
//! point matrices (sound and tight) and sampled members of interval matrices (enclosed).

use crate::util::measure::{diff, ge, ref_mu2, ref_mu_row, ref_norm2, ref_norm_row, Dd};
use crate::util::proptest_config;
use proptest::prelude::*;
use scalecert::interval::Interval;
use scalecert::measure::{mu_lower, mu_upper, norm_lower, norm_upper, IMat};
use scalecert::spec::Norm;

const NORMS: [Norm; 3] = [Norm::One, Norm::Two, Norm::Inf];

/// An entry m * 10^e, e in [-6, 6], zero one time in eight.
fn entry() -> impl Strategy<Value = f64> {
    (-1.0f64..1.0, -6i32..=6, 0u8..8)
        .prop_map(|(m, e, z)| if z == 0 { 0.0 } else { m * 10f64.powi(e) })
}

/// (rows, cols, entries, s): the matrix is 2^s times the entries, s in [-200, 200], so
/// results can be compared with the unscaled reference exactly (powers of 2 scale exactly in
/// this range).
fn matrix(square: bool) -> impl Strategy<Value = (usize, usize, Vec<f64>, i32)> {
    (1usize..=8, 1usize..=8).prop_flat_map(move |(r, c)| {
        let c = if square { r } else { c };
        (
            Just(r),
            Just(c),
            prop::collection::vec(entry(), r * c),
            -200i32..=200,
        )
    })
}

fn pow2(s: i32) -> f64 {
    2f64.powi(s)
}

fn frobenius(m: &[f64]) -> f64 {
    m.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn reference_mu(m: &[f64], n: usize, p: Norm) -> Dd {
    match p {
        Norm::Inf => ref_mu_row(m, n, false),
        Norm::One => ref_mu_row(m, n, true),
        Norm::Two => ref_mu2(m, n),
    }
}

fn reference_norm(m: &[f64], r: usize, c: usize, p: Norm) -> Dd {
    match p {
        Norm::Inf => ref_norm_row(m, r, c, false),
        Norm::One => ref_norm_row(m, r, c, true),
        Norm::Two => ref_norm2(m, r, c),
    }
}

/// Tightness tolerance for point matrices. p = 1, inf: at most n + 1 upward roundings of
/// partial sums bounded by the row's absolute sum, each <= 2 eps of it: 1e-14 * F suffices
/// for n <= 8. p = 2: the verified shift is 2^-44 |theta| + 2 (n+1) eps ||S||_F (about
/// 6e-14 ||S||_F) when the first shift verifies, so 1e-12 ||S||_F leaves room for a few
/// retries; ||S||_F <= ||M||_F.
fn tolerance(p: Norm, scale: f64) -> f64 {
    match p {
        Norm::Two => 1e-12 * scale,
        _ => 1e-14 * scale,
    }
}

proptest! {
    #![proptest_config(proptest_config(400))]

    /// mu_upper is >= the exact mu_p and exceeds it by at most the argued tolerance;
    /// mu_lower is <= it and as tight.
    #[test]
    fn mu_bounds_of_point_matrices_are_sound_and_tight((n, _, m, s) in matrix(true)) {
        let scaled: Vec<f64> = m.iter().map(|x| x * pow2(s)).collect();
        let im = IMat::from_vec(n, n, scaled.iter().map(|&x| Interval::point(x)).collect());
        let f = frobenius(&m) + f64::MIN_POSITIVE;
        for p in NORMS {
            let exact = reference_mu(&m, n, p);
            let up = mu_upper(&im, p).unwrap() * pow2(-s);
            let lo = mu_lower(&im, p) * pow2(-s);
            prop_assert!(ge(up, exact, 1e-28 * f), "{p:?}: upper {up:e} < exact {:e}", exact.to_f64());
            prop_assert!(ge(-lo, -exact, 1e-28 * f), "{p:?}: lower {lo:e} > exact {:e}", exact.to_f64());
            prop_assert!(diff(up, exact) <= tolerance(p, f), "{p:?}: upper {up:e} loose vs {:e}", exact.to_f64());
            prop_assert!(-diff(lo, exact) <= tolerance(p, f), "{p:?}: lower {lo:e} loose vs {:e}", exact.to_f64());
        }
    }

    /// Same for the induced norms, on rectangular matrices too.
    #[test]
    fn norm_bounds_of_point_matrices_are_sound_and_tight((r, c, m, s) in matrix(false)) {
        let scaled: Vec<f64> = m.iter().map(|x| x * pow2(s)).collect();
        let im = IMat::from_vec(r, c, scaled.iter().map(|&x| Interval::point(x)).collect());
        let f = frobenius(&m) + f64::MIN_POSITIVE;
        for p in NORMS {
            let exact = reference_norm(&m, r, c, p);
            let up = norm_upper(&im, p).unwrap() * pow2(-s);
            let lo = norm_lower(&im, p) * pow2(-s);
            prop_assert!(ge(up, exact, 1e-28 * f), "{p:?}: upper {up:e} < exact {:e}", exact.to_f64());
            prop_assert!(ge(-lo, -exact, 1e-28 * f), "{p:?}: lower {lo:e} > exact {:e}", exact.to_f64());
            prop_assert!(diff(up, exact) <= tolerance(p, f), "{p:?}: upper {up:e} loose vs {:e}", exact.to_f64());
            prop_assert!(-diff(lo, exact) <= tolerance(p, f), "{p:?}: lower {lo:e} loose vs {:e}", exact.to_f64());
        }
    }
}

/// A random interval matrix: midpoints from `entry`, radius = w * |mid| + a with w, a drawn
/// from a mix of zero, narrow and wide choices. `picks` (values in [0, 1)) choose members.
/// (rows, cols, (midpoint, radius) per entry, member picks).
type IntervalCase = (usize, usize, Vec<(f64, f64)>, Vec<Vec<f64>>);

fn interval_matrix(square: bool) -> impl Strategy<Value = IntervalCase> {
    let width = prop_oneof![Just(0.0), 1e-12f64..1e-9, 1e-4f64..1e-2, 0.1f64..1.0];
    (1usize..=6, 1usize..=6).prop_flat_map(move |(r, c)| {
        let c = if square { r } else { c };
        (
            Just(r),
            Just(c),
            prop::collection::vec((entry(), width.clone(), width.clone()), r * c).prop_map(|v| {
                v.into_iter()
                    .map(|(m, w, a)| (m, w * m.abs() + a))
                    .collect()
            }),
            prop::collection::vec(prop::collection::vec(0.0f64..1.0, r * c), 24),
        )
    })
}

fn build(r: usize, c: usize, e: &[(f64, f64)]) -> IMat {
    IMat::from_vec(
        r,
        c,
        e.iter()
            .map(|&(m, w)| Interval::new(m - w, m + w))
            .collect(),
    )
}

/// Members: the first 12 picks are corners (each entry at lo or hi), the rest interior points.
/// Members are formed in f64 as lo + t (hi - lo) and clamped into [lo, hi], so they are
/// members of the interval matrix exactly.
fn members(im: &IMat, picks: &[Vec<f64>]) -> Vec<Vec<f64>> {
    picks
        .iter()
        .enumerate()
        .map(|(k, pick)| {
            im.as_slice()
                .iter()
                .zip(pick)
                .map(|(x, &t)| {
                    if k < 12 {
                        if t < 0.5 {
                            x.lo()
                        } else {
                            x.hi()
                        }
                    } else {
                        (x.lo() + t * (x.hi() - x.lo())).clamp(x.lo(), x.hi())
                    }
                })
                .collect()
        })
        .collect()
}

proptest! {
    #![proptest_config(proptest_config(200))]

    /// mu_lower([M]) <= mu_p(M) <= mu_upper([M]) for sampled members M.
    #[test]
    fn mu_bounds_enclose_sampled_members((n, _, e, picks) in interval_matrix(true)) {
        let im = build(n, n, &e);
        for p in NORMS {
            let up = mu_upper(&im, p).unwrap();
            let lo = mu_lower(&im, p);
            prop_assert!(lo <= up);
            for m in members(&im, &picks) {
                let v = reference_mu(&m, n, p);
                let f = frobenius(&m) + f64::MIN_POSITIVE;
                prop_assert!(ge(up, v, 1e-28 * f), "{p:?}: upper {up:e} < member {:e}", v.to_f64());
                prop_assert!(ge(-lo, -v, 1e-28 * f), "{p:?}: lower {lo:e} > member {:e}", v.to_f64());
            }
        }
    }

    /// ||.||_p bounds enclose sampled members.
    #[test]
    fn norm_bounds_enclose_sampled_members((r, c, e, picks) in interval_matrix(false)) {
        let im = build(r, c, &e);
        for p in NORMS {
            let up = norm_upper(&im, p).unwrap();
            let lo = norm_lower(&im, p);
            prop_assert!(lo <= up);
            for m in members(&im, &picks) {
                let v = reference_norm(&m, r, c, p);
                let f = frobenius(&m) + f64::MIN_POSITIVE;
                prop_assert!(ge(up, v, 1e-28 * f), "{p:?}: upper {up:e} < member {:e}", v.to_f64());
                prop_assert!(ge(-lo, -v, 1e-28 * f), "{p:?}: lower {lo:e} > member {:e}", v.to_f64());
            }
        }
    }

    /// For p = 1, inf the interval formulas are attained: the corner with m_ii = hi and
    /// m_ij = the endpoint of largest magnitude has mu_inf equal to the upper bound up to
    /// rounding, and the corner minimising every row attains the lower bound.
    #[test]
    fn mu_inf_bounds_are_attained_at_corners((n, _, e, _) in interval_matrix(true)) {
        let im = build(n, n, &e);
        let worst: Vec<f64> = (0..n * n).map(|t| {
            let x = im.as_slice()[t];
            if t / n == t % n || x.hi().abs() >= x.lo().abs() { x.hi() } else { x.lo() }
        }).collect();
        let best: Vec<f64> = (0..n * n).map(|t| {
            let x = im.as_slice()[t];
            if t / n == t % n { x.lo() } else { x.lo().max(0.0).min(x.hi()) }
        }).collect();
        let f = frobenius(&worst) + f64::MIN_POSITIVE;
        let up = mu_upper(&im, Norm::Inf).unwrap();
        let lo = mu_lower(&im, Norm::Inf);
        prop_assert!(diff(up, ref_mu_row(&worst, n, false)).abs() <= 1e-14 * f);
        prop_assert!(diff(lo, ref_mu_row(&best, n, false)).abs() <= 1e-14 * f);
    }

    /// For a narrow interval matrix (relative radius <= 1e-9) the p = 2 upper bound stays
    /// within a few radii of the midpoint's value: Weyl gives sup <= lambda_max(S_mid) +
    /// ||S_rad||_2 <= lambda_max(S_mid) + ||S_rad||_F, and the bound returned is never above that
    /// fallback plus the verification shift.
    #[test]
    fn mu2_upper_of_narrow_matrices_is_close_to_midpoint((n, _, m, _) in matrix(true)) {
        let im = IMat::from_vec(n, n, m.iter().map(|&x| Interval::new(x - 1e-9 * x.abs(), x + 1e-9 * x.abs())).collect());
        let f = frobenius(&m) + f64::MIN_POSITIVE;
        let up = mu_upper(&im, Norm::Two).unwrap();
        let mid = ref_mu2(&m, n);
        prop_assert!(ge(up, mid, 0.0));
        prop_assert!(diff(up, mid) <= 1.1e-9 * f + 1e-12 * f);
    }
}
