//! [`solve`] against closed forms, exact rationals and an independent fixed-point iteration.

use super::{hopfield, hopfield_fixed_point, Linear, Scalar};
use crate::equilibrium::{solve, Equilibrium, Settings, SparseRows, Undefined};
use crate::interval::Interval;
use num_rational::BigRational;

fn rat(x: f64) -> BigRational {
    BigRational::from_float(x).expect("finite double")
}

fn assert_verified(e: &Equilibrium) {
    assert!(e.verified, "not verified: {:?}", e.failure);
    assert_eq!(e.failure, None);
    assert!(
        e.error < e.radius,
        "error {} not below radius {}",
        e.error,
        e.radius
    );
}

/// |x - reference| <= error + slack componentwise: the proved zero is the reference one.
fn assert_encloses(e: &Equilibrium, reference: &[f64], slack: f64) {
    for (i, (&x, &r)) in e.x.iter().zip(reference).enumerate() {
        assert!(
            (x - r).abs() <= e.error + slack,
            "component {i}: x = {x}, reference {r}, error {}",
            e.error
        );
    }
}

fn ok(i: Interval) -> Result<Interval, Undefined> {
    Ok(i)
}

fn dottie() -> Scalar {
    Scalar {
        f: |x| x - x.cos(),
        df: |x| 1.0 + x.sin(),
        f_encl: |x| ok(x - x.cos()),
        df_encl: |x| ok(Interval::ONE + x.sin()),
    }
}

#[test]
fn dottie_number_is_enclosed() {
    // The Dottie number, the fixed point of cos, to 16 digits (OEIS A003957: 0.739085133215160641...).
    let dottie_value = 0.739_085_133_215_160_6;
    let e = solve(&dottie(), &[1.0], &Settings::default());
    assert_verified(&e);
    // The printed reference is within half an ulp (5.6e-17) of the exact number.
    assert_encloses(&e, &[dottie_value], 5.6e-17);
    // Newton converges quadratically to a few ulps; the enclosure reflects the rounding of
    // x - cos x at x (about 2 ulps of 0.74, over 1 + sin x = 1.67).
    assert!(e.error <= 1e-15, "error {}", e.error);
    assert!(e.residual <= 2.0 * f64::EPSILON, "residual {}", e.residual);
    assert!(e.newton_steps <= 8, "{} Newton steps", e.newton_steps);
}

fn sparse(m: usize, rows: &[&[(usize, f64)]]) -> SparseRows<f64> {
    let mut a = SparseRows::new(m);
    for row in rows {
        a.push_row(row.iter().copied());
    }
    a
}

#[test]
fn linear_system_solution_is_enclosed_exactly() {
    // [4 1; 1 3] x = [1; 2] has x = (1/11, 7/11), not doubles: compared in exact rationals.
    let sys = Linear {
        a: sparse(2, &[&[(0, 4.0), (1, 1.0)], &[(0, 1.0), (1, 3.0)]]),
        b: vec![1.0, 2.0],
    };
    let e = solve(&sys, &[0.0, 0.0], &Settings::default());
    assert_verified(&e);
    let exact = [
        BigRational::new(1.into(), 11.into()),
        BigRational::new(7.into(), 11.into()),
    ];
    for (x, q) in e.x.iter().zip(&exact) {
        let err = rat(e.error);
        assert!(
            rat(*x) - &err <= *q && *q <= rat(*x) + &err,
            "{x} +- {}",
            e.error
        );
    }
    // Tight: the rounding of one solve, a few ulps of 0.64.
    assert!(e.error <= 8.0 * f64::EPSILON, "error {}", e.error);
}

#[test]
fn large_tridiagonal_system_uses_the_sparse_lu_and_is_tight() {
    // m = 200 > DENSE_LU_MAX: Newton and Y both go through faer's sparse LU.
    // A = tridiag(-1, 4, -1), b = A 1 (integers), so x = 1 exactly.
    let m = 200;
    let mut a = SparseRows::new(m);
    let mut b = Vec::new();
    for i in 0..m {
        let row: Vec<(usize, f64)> = [(i.wrapping_sub(1), -1.0), (i, 4.0), (i + 1, -1.0)]
            .into_iter()
            .filter(|&(j, _)| j < m)
            .collect();
        b.push(row.iter().map(|&(_, v)| v).sum());
        a.push_row(row);
    }
    let e = solve(&Linear { a, b }, &vec![0.0; m], &Settings::default());
    assert_verified(&e);
    assert_encloses(&e, &vec![1.0; m], 0.0);
    assert!(e.error <= 1e-14, "error {}", e.error);
}

#[test]
fn two_neuron_hopfield_matches_the_fixed_point_iteration() {
    let h = hopfield(2);
    let e = solve(&h, &[0.0, 0.0], &Settings::default());
    assert_verified(&e);
    // x_0 = u / c exactly, x_1 = (w tanh(x_0) + u) / c: the iteration's rounding is 1e-17.
    assert_encloses(&e, &hopfield_fixed_point(&h), 1e-16);
    assert!((e.x[0] - 0.025).abs() <= e.error);
    assert!(e.error <= 1e-15, "error {}", e.error);
}

#[test]
fn fifty_neuron_hopfield_matches_the_fixed_point_iteration() {
    let h = hopfield(50);
    let e = solve(&h, &[0.0; 50], &Settings::default());
    assert_verified(&e);
    // The fixed-point iteration stops within 12 eps |x| (|x| < 0.11) of the equilibrium.
    assert_encloses(&e, &hopfield_fixed_point(&h), 1e-15);
    assert!(e.error <= 1e-14, "error {}", e.error);
}

#[test]
fn diagonal_preconditioner_agrees_with_the_dense_one() {
    // The same 50-neuron chain with the large-m preconditioner forced: both proofs hold, so
    // both enclosures contain the one equilibrium and must overlap.
    let h = hopfield(50);
    let dense = solve(&h, &[0.0; 50], &Settings::default());
    let diagonal = Settings {
        dense_limit: 0,
        ..Settings::default()
    };
    let diag = solve(&h, &[0.0; 50], &diagonal);
    assert_verified(&dense);
    assert_verified(&diag);
    for (a, b) in dense.x.iter().zip(&diag.x) {
        assert!((a - b).abs() <= dense.error + diag.error);
    }
}

#[test]
fn wide_box_falls_back_to_the_diagonal_preconditioner() {
    // Over radius 5 the dense J(x~)^-1 bounds ||I - YJ|| only by 2.9 (its fill multiplies the
    // widths of sech^2 over [-5, 5]); the diagonal one gives 2 * 15 / 40 = 0.75. The chain is
    // a global contraction, so its equilibrium is unique in R^50 and the claim is true.
    let h = hopfield(50);
    let wide = Settings {
        radius: Some(5.0),
        ..Settings::default()
    };
    let e = solve(&h, &[0.0; 50], &wide);
    assert_verified(&e);
    assert_eq!(e.radius, 5.0);
    // The error is still the tight one of the inflation.
    assert_encloses(&e, &hopfield_fixed_point(&h), 1e-15);
    assert!(e.error <= 1e-14, "error {}", e.error);
}

#[test]
fn large_hopfield_chain_is_verified_with_the_diagonal_preconditioner() {
    // m = 5000 > DENSE_LIMIT: Y = diag(J(x~))^-1 = -1/40, ||I - Y J|| <= 2 * 15 / 40 = 0.75.
    let h = hopfield(5000);
    let e = solve(&h, &vec![0.0; 5000], &Settings::default());
    assert_verified(&e);
    assert_encloses(&e, &hopfield_fixed_point(&h), 1e-15);
    assert!(e.error <= 1e-14, "error {}", e.error);
}

/// x^2 - 1e-6, roots -1e-3 and 1e-3.
fn square_minus_micro() -> Scalar {
    Scalar {
        f: |x| x * x - 1e-6,
        df: |x| 2.0 * x,
        f_encl: |x| ok(x.sqr() - 1e-6),
        df_encl: |x| ok(2.0 * x),
    }
}

/// x^2, a double root at 0.
fn square() -> Scalar {
    Scalar {
        f: |x| x * x,
        df: |x| 2.0 * x,
        f_encl: |x| ok(x.sqr()),
        df_encl: |x| ok(2.0 * x),
    }
}

#[test]
fn nearby_roots_verify_only_in_a_small_box() {
    // x^2 = 1e-6 has the roots -1e-3 and 1e-3.
    let sys = square_minus_micro();
    let e = solve(&sys, &[0.5], &Settings::default());
    assert_verified(&e);
    assert_encloses(&e, &[1e-3], 1e-19);
    // The uniqueness radius is widened while the test passes, but can never reach the other
    // root at distance 2e-3; ||I - YJ|| = r / x* < 1 allows up to r = 1e-3, so the widening
    // from 1e-6 by factors of 10 stops at 1e-4 (to rounding of the products).
    assert!((9.9e-5..1.01e-4).contains(&e.radius), "{e:?}");
    // Radius 5e-4: the box [5e-4, 1.5e-3] holds one root, and ||I - YJ|| = r / x* = 0.5.
    let small = Settings {
        radius: Some(5e-4),
        ..Settings::default()
    };
    let e = solve(&sys, &[0.5], &small);
    assert_verified(&e);
    assert_eq!(e.radius, 5e-4);
    assert!(e.error <= 1e-18, "error {}", e.error);
}

#[test]
fn nearby_roots_a_box_holding_both_is_refused() {
    // Radius 0.01 around 1e-3 holds both roots: uniqueness is false, the test must fail, and
    // the bound ||I - YJ|| = r / x* = 10 is reported.
    let sys = square_minus_micro();
    let large = Settings {
        radius: Some(0.01),
        ..Settings::default()
    };
    let e = solve(&sys, &[0.5], &large);
    assert!(!e.verified);
    assert_eq!(e.radius, 0.0);
    assert_eq!(e.error, f64::INFINITY);
    let msg = e.failure.expect("a reason");
    let prefix = "the Krawczyk test failed: the Jacobian over radius 0.01 is not invertible \
                  enough (||I - YJ|| <= ";
    let rest = msg.strip_prefix(prefix).unwrap_or_else(|| panic!("{msg}"));
    let norm: f64 = rest
        .strip_suffix(" is not below 1)")
        .unwrap_or_else(|| panic!("{msg}"))
        .parse()
        .expect("a number");
    assert!((10.0..=10.1).contains(&norm), "{msg}");
}

#[test]
fn double_root_is_not_verified() {
    // x^2 = 0: the fixed-point start and then Newton from 1 halve x each step (linear
    // convergence: in one dimension both are x - x^2 / 2x) and the Jacobian 2x is singular
    // at the root; no box around x~ = 2^-250 (200 sweeps, 50 Newton steps) can verify.
    let sys = square();
    let e = solve(&sys, &[1.0], &Settings::default());
    assert!(!e.verified);
    let msg = e.failure.expect("a reason");
    assert!(
        msg.starts_with(
            "Newton did not converge in 50 steps (last step 5.53e-76, residual 3.05e-151)"
        ),
        "{msg}"
    );
    assert!(msg.contains("; the Krawczyk test failed: "), "{msg}");
    assert_eq!(e.newton_steps, 50);
    assert_eq!(e.fixed_point_sweeps, 200);
    assert_eq!(e.x, vec![2f64.powi(-250)]);
}

#[test]
fn singular_jacobian_at_the_root_is_reported() {
    // Start exactly at the double root: F = 0, no Newton step, and J(x~) = 0 has no inverse.
    let sys = square();
    let e = solve(&sys, &[0.0], &Settings::default());
    assert!(!e.verified);
    assert_eq!(e.newton_steps, 0);
    assert_eq!(
        e.failure.as_deref(),
        Some("the Jacobian at x is singular (a zero pivot in its LU factorisation)")
    );
}

/// sqrt over a box, undefined unless the whole box is in its domain: `Interval::sqrt` encloses
/// the restriction to x >= 0, which is not an enclosure of F over the box that Krawczyk's
/// theorem needs.
fn sqrt_on_domain(x: Interval) -> Result<Interval, Undefined> {
    match x.sqrt() {
        Some(s) if x.lo() >= 0.0 => Ok(s),
        _ => Err(Undefined {
            message: "sqrt of a negative number".into(),
        }),
    }
}

#[test]
fn nan_at_the_start_is_reported() {
    let sys = Scalar {
        f: |x| x.sqrt() - 0.5,
        df: |x| 0.5 / x.sqrt(),
        f_encl: |x| sqrt_on_domain(x).map(|s| s - 0.5),
        df_encl: |x| sqrt_on_domain(x).map(|s| 0.5 / s),
    };
    let e = solve(&sys, &[-1.0], &Settings::default());
    assert!(!e.verified);
    assert_eq!(
        e.failure.as_deref(),
        Some("F is not finite at the start point (F_0 = NaN)")
    );
    // From a good start the root 1/4 verifies; a box reaching below 0 is undefined.
    let e = solve(&sys, &[1.0], &Settings::default());
    assert_verified(&e);
    assert_encloses(&e, &[0.25], 0.0);
    let wide = Settings {
        radius: Some(1.0),
        ..Settings::default()
    };
    let e = solve(&sys, &[1.0], &wide);
    assert_eq!(
        e.failure.as_deref(),
        Some(
            "the Krawczyk test failed: F's Jacobian is undefined on the box of radius 1: \
             sqrt of a negative number"
        )
    );
}

#[test]
fn no_real_root_is_not_verified() {
    // x^2 + 1 > 0: Newton cannot converge; the reason comes from Newton, never a panic.
    let sys = Scalar {
        f: |x| x * x + 1.0,
        df: |x| 2.0 * x,
        f_encl: |x| ok(x.sqr() + 1.0),
        df_encl: |x| ok(2.0 * x),
    };
    let e = solve(&sys, &[0.3], &Settings::default());
    assert!(!e.verified);
    let msg = e.failure.expect("a reason");
    assert!(msg.starts_with("Newton"), "{msg}");
    assert!(msg.contains("the Krawczyk test failed"), "{msg}");
}

#[test]
fn an_invalid_requested_radius_is_reported() {
    let bad = Settings {
        radius: Some(-1.0),
        ..Settings::default()
    };
    let e = solve(&dottie(), &[1.0], &bad);
    assert_eq!(
        e.failure.as_deref(),
        Some("the requested radius -1 is not a positive finite number")
    );
}

#[test]
fn results_are_deterministic() {
    let h = hopfield(50);
    let a = solve(&h, &[0.0; 50], &Settings::default());
    let b = solve(&h, &[0.0; 50], &Settings::default());
    let bits = |e: &Equilibrium| {
        let mut v: Vec<u64> = e.x.iter().map(|x| x.to_bits()).collect();
        v.extend([e.radius.to_bits(), e.error.to_bits(), e.residual.to_bits()]);
        v
    };
    assert_eq!(bits(&a), bits(&b));
}
