//! The certificate against an independent computation (tests/suite/util/reference.rs): full
//! Kronecker blocks, LU inverse, dense eigen/SVD, vertex enumeration, and a brute-force grid
//! search over the transform parameters. Tolerances: the library's numbers are rigorous
//! bounds of the exact values, off by a few ulps of the block entries (~1e-15 relative) plus
//! the verified eigenvalue's shift (about 1e-14 of the norm); the reference's eigen/SVD are
//! backward stable (~1e-15 of the norm, and the blocks are of order 1-10). Hence 1e-12
//! relative for sigma_bar, sigma_under and kappa at a given transform (a thousand times the
//! expected error, a thousand times below the 1e-9 used before), and for the derived margin,
//! gamma and lambda_hat that error propagated through their formulas (see [`check_constants`]).
//! Norms 1, 2 and inf, and instant gains (which make A_bar_ii depend on the state, so the
//! reference enumerates every vertex of the slope box) are all compared. The optimum: the reference's nested grids end with a step of ~1e-6 near
//! a smooth maximum, so its objective is within ~1e-11 of the true maximum there; we require
//! the library to be at least as good to 1e-6 relative, and where it is better (a ridge the
//! reference's search cannot follow), that its transform is a local maximum of the
//! reference objective under random perturbations.

use crate::util::certified;
use crate::util::reference::{grid_max, lambda_hat, Model, P};
use scalecert::certify::Certificate;
use scalecert::spec::{self, Norm, Objective};

fn run(path: &str, sets: &[&str]) -> (spec::Spec, Certificate) {
    let (spec, _, cert) = certified(path, sets);
    (spec, cert)
}

fn model(spec: &spec::Spec, s_hi: f64) -> Model {
    let pr = &spec.protocol;
    Model {
        leader: pr.leader_gains.clone(),
        instant: pr.instant_gains.clone(),
        delayed: pr.delayed_gains.clone(),
        n: spec.dimension,
        s_lo: 0.0,
        s_hi,
        p: match spec.certificate.norm {
            Norm::One => P::One,
            Norm::Two => P::Two,
            Norm::Inf => P::Inf,
        },
    }
}

/// The objective, and for a transform that does not certify a value below every certifying
/// one that still rises with the margin (so the reference's grids climb towards feasibility).
fn objective_of(o: Objective, sb: f64, su: f64, kappa: f64, tau: f64) -> f64 {
    if sb <= su {
        return -1e6 + (sb - su);
    }
    match o {
        Objective::Margin => sb - su,
        Objective::Gain => -kappa / (sb - su),
        Objective::Rate => lambda_hat(sb, su, tau),
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// The relative error allowed for sigma_bar, sigma_under and kappa (argued at the top).
const REL: f64 = 1e-12;

/// Compares every constant of `cert` at its transform with the reference `m` over `classes`
/// (by vertex enumeration of the slope box when `enumerate`, else the reference's own
/// shortcut for zero instant gains). Returns the reference (sigma_bar, sigma_under, kappa).
fn check_constants(
    cert: &Certificate,
    m: &Model,
    classes: &[(bool, usize)],
    tau: f64,
    enumerate: bool,
) -> (f64, f64, f64) {
    let (sb, su, kappa) = m.constants_with(&cert.transform, classes, enumerate);
    assert!(
        rel(cert.sigma_bar, sb) < REL,
        "sigma_bar {} vs {sb}",
        cert.sigma_bar
    );
    assert!(
        rel(cert.sigma_under, su) < REL,
        "sigma_under {} vs {su}",
        cert.sigma_under
    );
    assert!(
        rel(cert.kappa, kappa) < REL,
        "kappa {} vs {kappa}",
        cert.kappa
    );
    // Safe side: the rigorous bounds may only be more pessimistic than the exact values
    // (to the reference's own error, 1e-15 relative, covered by 1e-13).
    assert!(
        cert.sigma_bar <= sb + 1e-13 * sb.abs(),
        "sigma_bar {} above {sb}",
        cert.sigma_bar
    );
    assert!(cert.sigma_under >= su - 1e-13 * su.abs());
    assert!(cert.kappa >= kappa - 1e-13 * kappa);
    // margin = sb - su: absolute errors add, REL (|sb| + |su|).
    let margin_tol = REL * (sb.abs() + su.abs());
    assert!(
        (cert.margin - (sb - su)).abs() <= margin_tol,
        "margin {} vs {}",
        cert.margin,
        sb - su
    );
    if sb > su {
        // gamma = kappa / (sb - su): relative errors add, REL + margin_tol / (sb - su).
        let gamma = kappa / (sb - su);
        let g = cert.gamma.expect("a positive margin has a gamma");
        assert!(
            rel(g, gamma) <= REL + margin_tol / (sb - su),
            "gamma {g} vs {gamma}"
        );
        assert!(g >= gamma * (1.0 - 1e-13));
        // lambda solves g(l) = l - sb + su e^{l tau} = 0 with dg/dl = 1 + su tau e^{l tau} >= 1,
        // so |d lambda| <= |d sb| + e^{lambda tau} |d su| (implicit function theorem); the
        // reference's bisection runs to the last bit.
        let lam = lambda_hat(sb, su, tau);
        let l = cert.lambda_hat.expect("a positive margin has a rate");
        let tol = REL * (sb.abs() + (lam * tau).exp() * su.abs()) + 4.0 * f64::EPSILON * lam;
        assert!((l - lam).abs() <= tol, "lambda {l} vs {lam} (tol {tol:e})");
        assert!(
            l <= lam + 4.0 * f64::EPSILON * lam,
            "lambda_hat is a lower bound"
        );
    }
    (sb, su, kappa)
}

/// Check every constant at the library's transform, then the optimality of the transform.
fn check(path: &str, sets: &[&str], classes: &[(bool, usize)], per_dim: usize, levels: usize) {
    let (spec, cert) = run(path, sets);
    assert!(
        cert.certified(),
        "{path} {sets:?} should certify: {:?}",
        cert.verdict
    );
    let m = model(&spec, 0.1);
    let tau = spec.protocol.delay.max();
    check_constants(&cert, &m, classes, tau, false);

    let obj = spec.certificate.objective;
    let q = spec.protocol.layers;
    let f = |a: &[f64]| {
        let (sb, su, k) = m.constants(a, classes);
        objective_of(obj, sb, su, k, tau)
    };
    let (best_a, best) = grid_max(q, 10.0, &f, per_dim, levels);
    let ours = objective_of(obj, cert.sigma_bar, cert.sigma_under, cert.kappa, tau);
    assert!(
        ours >= best - 1e-6 * best.abs(),
        "{path}: library objective {ours} at {:?} is below the brute-force optimum {best} at {best_a:?}",
        cert.transform
    );
    if ours > best + 1e-6 * best.abs() {
        // The library beat the brute force (a narrow ridge where the maximum eigenvalue is not
        // smooth defeats grids and pattern searches). Its constants were checked against the
        // reference above; confirm the point is a local maximum of the reference objective:
        // seeded random perturbations at radii 1e-7..1e-2 never improve on it.
        let here = f(&cert.transform);
        let mut seed = 0x2545_F491_4F6C_DD1Du64;
        for k in 0..3000 {
            let r = 10f64.powf(-7.0 + 5.0 * (k % 100) as f64 / 99.0);
            let a: Vec<f64> = cert
                .transform
                .iter()
                .map(|&x| {
                    seed = seed
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    let u = (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
                    (x + r * u).clamp(-10.0, 10.0)
                })
                .collect();
            let v = f(&a);
            assert!(
                v <= here + 1e-12 * here.abs(),
                "{path}: the reference objective rises from {here} to {v} at {a:?}: the transform is not optimal"
            );
        }
    }
}

const CIRCLES: &[(bool, usize)] = &[(true, 2), (true, 3)];

#[test]
fn seed_gain_objective_matches_brute_force() {
    check("examples/seed.toml", &[], CIRCLES, 61, 6);
}

#[test]
fn seed_margin_objective_matches_brute_force() {
    check(
        "examples/seed.toml",
        &["certificate.objective=\"margin\""],
        CIRCLES,
        61,
        6,
    );
}

#[test]
fn seed_rate_objective_matches_brute_force() {
    check(
        "examples/seed.toml",
        &["certificate.objective=\"rate\""],
        CIRCLES,
        61,
        6,
    );
}

#[test]
fn ring_matches_brute_force() {
    check("examples/ring.toml", &[], &[(true, 2)], 61, 6);
}

#[test]
fn grid_matches_brute_force() {
    check(
        "examples/grid.toml",
        &[],
        &[(true, 2), (true, 3), (true, 4)],
        61,
        6,
    );
}

#[test]
fn path_with_one_layer_matches_brute_force() {
    check(
        "examples/path-one-layer.toml",
        &[],
        &[(true, 1), (true, 2)],
        2001,
        4,
    );
}

/// The one-layer path certifies in the 1- and inf-norms too (the seed does not): there the
/// whole certificate, gamma and lambda_hat included, and the optimality of the transform are
/// compared with the reference in those norms.
#[test]
fn path_with_one_layer_in_norms_one_and_inf_matches_brute_force() {
    for norm in ["1", "\"inf\""] {
        let n = format!("certificate.norm={norm}");
        check(
            "examples/path-one-layer.toml",
            &[&n],
            &[(true, 1), (true, 2)],
            2001,
            4,
        );
    }
}

#[test]
fn path_with_seed_protocol_matches_brute_force() {
    check(
        "tests/fixtures/path-seed.toml",
        &[],
        &[(true, 1), (true, 2)],
        61,
        6,
    );
}

#[test]
fn three_layers_match_brute_force() {
    check("examples/three-layers.toml", &[], CIRCLES, 21, 9);
}

#[test]
fn the_seed_fixed_transform_reproduces_the_reference_constants() {
    let (spec, cert) = run(
        "examples/seed.toml",
        &["certificate.transform=[-0.6, -1.5]"],
    );
    let (sb, su, kappa) = model(&spec, 0.1).constants(&[-0.6, -1.5], CIRCLES);
    assert_eq!(cert.transform, vec![-0.6, -1.5]);
    assert!(
        rel(cert.sigma_bar, sb) < REL
            && rel(cert.sigma_under, su) < REL
            && rel(cert.kappa, kappa) < REL
    );
}

/// The seed at `sets`: every constant against the reference by vertex enumeration (the path
/// that does not assume zero instant gains), whatever the verdict. Returns the certificate.
fn check_by_vertices(sets: &[&str]) -> Certificate {
    let (spec, cert) = run("examples/seed.toml", sets);
    let m = model(&spec, 0.1);
    check_constants(&cert, &m, CIRCLES, spec.protocol.delay.max(), true);
    cert
}

#[test]
fn norm_one_constants_match_the_reference() {
    let cert = check_by_vertices(&["certificate.norm=1"]);
    // Not vacuous: the 1-norm certificate is a different number from the 2-norm one.
    let (_, two) = run("examples/seed.toml", &[]);
    assert!(rel(cert.sigma_bar, two.sigma_bar) > 1e-3 || rel(cert.kappa, two.kappa) > 1e-3);
    // And the same fixed transform for both norms, so the comparison does not rest on the
    // search: mu_1 and ||.||_1 of the same blocks.
    check_by_vertices(&["certificate.norm=1", "certificate.transform=[-0.6, -1.5]"]);
}

#[test]
fn norm_inf_constants_match_the_reference() {
    check_by_vertices(&["certificate.norm=\"inf\""]);
    check_by_vertices(&[
        "certificate.norm=\"inf\"",
        "certificate.transform=[-0.6, -1.5]",
    ]);
}

/// Nonzero instant gains b_k: A_bar_ii = J - S (a l_i + b) e_0^T depends on the slopes, C2 gets
/// the instant coupling norms, and the reference's shortcut does not apply (it asserts b = 0),
/// so only its vertex enumeration is used; in every norm.
#[test]
fn instant_gains_match_the_reference_in_every_norm() {
    let b = "protocol.instant_gains=[0.2, 0.1, 0.05]";
    let mut checked = 0;
    for norm in ["1", "2", "\"inf\""] {
        let n = format!("certificate.norm={norm}");
        let cert = check_by_vertices(&[b, &n]);
        check_by_vertices(&[b, &n, "certificate.transform=[-0.6, -1.5]"]);
        // The instant gains change the certificate (they enter C2): not a vacuous comparison.
        let (_, without) = run("examples/seed.toml", &[&n]);
        assert!(
            rel(cert.sigma_bar, without.sigma_bar) > 1e-6,
            "norm {norm}: instant gains left sigma_bar at {}",
            cert.sigma_bar
        );
        checked += 2;
    }
    assert_eq!(checked, 6, "three norms, auto and fixed transform");
}
