//! The certificate against an independent computation (tests/suite/util/reference.rs): full
//! Kronecker blocks, LU inverse, dense eigen/SVD, vertex enumeration, and a brute-force grid
//! search over the transform parameters. Tolerances: the library's numbers are rigorous
//! bounds of the exact values, off by a few ulps of the block entries (~1e-15 relative);
//! the reference's eigen/SVD are backward stable (~1e-15). Hence 1e-9 for the constants at a
//! given transform. The optimum: the reference's nested grids end with a step of ~1e-6 near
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
    let (sb, su, kappa) = m.constants(&cert.transform, classes);
    assert!(
        rel(cert.sigma_bar, sb) < 1e-9,
        "sigma_bar {} vs {sb}",
        cert.sigma_bar
    );
    assert!(
        rel(cert.sigma_under, su) < 1e-9,
        "sigma_under {} vs {su}",
        cert.sigma_under
    );
    assert!(
        rel(cert.kappa, kappa) < 1e-9,
        "kappa {} vs {kappa}",
        cert.kappa
    );
    // Safe side: the rigorous bounds may only be more pessimistic than the exact values.
    assert!(cert.sigma_bar <= sb * (1.0 + 1e-12) && cert.sigma_under >= su * (1.0 - 1e-12));
    assert!(rel(cert.margin, sb - su) < 1e-9);
    let gamma = kappa / (sb - su);
    assert!(
        rel(cert.gamma.unwrap(), gamma) < 1e-9,
        "gamma {:?} vs {gamma}",
        cert.gamma
    );
    assert!(cert.gamma.unwrap() >= gamma * (1.0 - 1e-12));
    let lam = lambda_hat(sb, su, tau);
    assert!(
        rel(cert.lambda_hat.unwrap(), lam) < 1e-9,
        "lambda {:?} vs {lam}",
        cert.lambda_hat
    );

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
        rel(cert.sigma_bar, sb) < 1e-12
            && rel(cert.sigma_under, su) < 1e-12
            && rel(cert.kappa, kappa) < 1e-12
    );
}
