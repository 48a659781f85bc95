//! `design`: against an independent solution of the authors' grid-of-SDPs problem, against the
//! seed's own gains on the margin and gain objectives, for q = 1 and q = 3, and when the
//! request is infeasible.

use nalgebra::{Matrix3, Vector3};
use scalecert::certify::{certify, CertifyOptions};
use scalecert::design::design;
use scalecert::network::Network;
use scalecert::spec::{DesignObjective, TransformChoice};

use crate::util::{load, repo, scalecert};

/// The authors' problem at one transform (alpha_1, alpha_2), solved independently of the
/// library: with b = 0 and every robot hearing the leader it separates.
///
/// * sigma_bar*(alpha) = max over a in [0, 10]^3 of -lambda_max(sym(T M(a) T^-1)),
///   M(a) = [[-a0, 1, 0], [-a1, 0, 1], [-a2, 0, 0]], by a compass search on a with nalgebra's
///   symmetric eigensolver (a different algorithm from the library's cutting planes);
/// * ||T g e_1^T T^-1||_2 = |T g|_2 |r|_2 (rank one, r the first row of T^-1), and the
///   constraint sigma_bar - 2 N_bar d >= 1e-6 with g = 0.1 c leaves |T c|_2 <= R,
///   R = (sigma_bar* - 1e-6) / (2 * 3 * 0.1 * |r|_2);
/// * max 1^T c over |T c|_2 <= R is R |T^-T 1|_2, at c = R T^-1 u, u = T^-T 1 / |T^-T 1|,
///   which the test checks to lie in [0, 10]^3 (so the gain bounds are not active).
fn authors_value(a1: f64, a2: f64) -> Option<f64> {
    let t = Matrix3::new(1.0, a1, 0.0, 0.0, 1.0, a2, 0.0, 0.0, 1.0);
    let ti = t.try_inverse().expect("T is unit triangular");
    let lam = |a: &[f64; 3]| {
        let m = Matrix3::new(-a[0], 1.0, 0.0, -a[1], 0.0, 1.0, -a[2], 0.0, 0.0);
        let p = t * m * ti;
        let s = (p + p.transpose()) * 0.5;
        s.symmetric_eigenvalues().max()
    };
    // Compass search, restarted from several corners; step halves on failure.
    let mut best = ([0.0; 3], f64::INFINITY);
    for start in [[1.0, 1.0, 0.5], [5.0, 5.0, 2.0], [9.0, 9.0, 4.0]] {
        let mut x = start;
        let mut fx = lam(&x);
        let mut step = 1.0;
        while step > 1e-10 {
            let mut moved = false;
            for k in 0..3 {
                for s in [step, -step] {
                    let mut y = x;
                    y[k] = (y[k] + s).clamp(0.0, 10.0);
                    let fy = lam(&y);
                    if fy < fx {
                        x = y;
                        fx = fy;
                        moved = true;
                    }
                }
            }
            if !moved {
                step *= 0.5;
            }
        }
        if fx < best.1 {
            best = (x, fx);
        }
    }
    let sigma_bar = -best.1;
    if sigma_bar <= 1e-6 {
        return None;
    }
    let r = Vector3::new(ti[(0, 0)], ti[(0, 1)], ti[(0, 2)]);
    let radius = (sigma_bar - 1e-6) / (2.0 * 3.0 * 0.1 * r.norm());
    let ones = ti.transpose() * Vector3::new(1.0, 1.0, 1.0);
    let c = ti * ones * (radius / ones.norm());
    assert!(
        c.iter().all(|&ck| (0.0..=10.0).contains(&ck)),
        "reference optimum outside the gain bounds at ({a1}, {a2}): {c:?}"
    );
    Some(radius * ones.norm())
}

#[test]
fn coupling_reaches_the_authors_grid_of_sdps_and_certifies() {
    let spec = load("examples/authors-design.toml", &[]);
    let net = Network::build(&spec.topology).expect("builds");
    let d = design(&spec, &net, Some(DesignObjective::Coupling)).expect("feasible");
    assert!(d.certificate.certified(), "the design certifies");
    assert!(
        d.certificate.margin >= 1e-6,
        "margin {}",
        d.certificate.margin
    );
    // The authors' grid (step 0.1) near the optimum, and a coarse pass over all of [-3, 3]^2.
    let mut grid_best = f64::NEG_INFINITY;
    let (mut fine_feasible, mut coarse_compared) = (0, 0);
    let fine: Vec<f64> = (0..6).map(|k| -0.9 + 0.1 * f64::from(k)).collect();
    let fine2: Vec<f64> = (0..6).map(|k| -1.8 + 0.1 * f64::from(k)).collect();
    for &a1 in &fine {
        for &a2 in &fine2 {
            if let Some(v) = authors_value(a1, a2) {
                grid_best = grid_best.max(v);
                fine_feasible += 1;
            }
        }
    }
    for i in 0..13 {
        for j in 0..13 {
            let (a1, a2) = (-3.0 + 0.5 * f64::from(i), -3.0 + 0.5 * f64::from(j));
            if let Some(v) = authors_value(a1, a2) {
                assert!(
                    v <= grid_best * (1.0 + 1e-9),
                    "the coarse pass found a better region at ({a1}, {a2}): {v} > {grid_best}"
                );
                coarse_compared += 1;
            }
        }
    }
    // Transforms where the authors' problem is infeasible give no value; the comparison
    // rests on those that do.
    // Near the optimum every grid transform is feasible; on the coarse pass over [-3, 3]^2
    // about a dozen are (measured 12 of 169).
    assert_eq!(fine_feasible, 36, "the fine grid around the optimum");
    assert!(
        coarse_compared >= 10,
        "{coarse_compared} coarse transforms compared"
    );
    crate::util::report_count(
        "coupling_reaches_the_authors_grid_of_sdps_and_certifies",
        format!("{fine_feasible} of 36 fine, {coarse_compared} of 169 coarse"),
        "feasible grid transforms compared",
    );
    assert!(grid_best.is_finite());
    assert!(
        d.value >= grid_best * (1.0 - 1e-4),
        "design {} below the authors' grid value {grid_best}",
        d.value
    );
    // The value is the sum of the delayed gains the certificate used.
    let c: f64 = d.spec.protocol.delayed_gains.iter().sum();
    assert!((c - d.value).abs() <= 1e-12 * c);
}

#[test]
fn margin_and_gain_designs_beat_the_seed_gains() {
    let spec = load("examples/seed.toml", &[]);
    let net = Network::build(&spec.topology).expect("builds");
    let seed = certify(&spec, &net, &CertifyOptions::from_spec(&spec)).expect("certifies");
    // The seed's certificate with its transform optimised for the margin (a fair baseline).
    let mut by_margin = CertifyOptions::from_spec(&spec);
    by_margin.objective = scalecert::spec::Objective::Margin;
    let seed_margin = certify(&spec, &net, &by_margin).expect("certifies");
    let m = design(&spec, &net, Some(DesignObjective::Margin)).expect("feasible");
    assert!(m.certificate.certified());
    assert!(
        m.certificate.margin > seed_margin.margin,
        "margin {} vs the seed's {}",
        m.certificate.margin,
        seed_margin.margin
    );
    let g = design(&spec, &net, Some(DesignObjective::Gain)).expect("feasible");
    assert!(g.certificate.certified());
    let (gd, gs) = (
        g.certificate.gamma.expect("gamma"),
        seed.gamma.expect("gamma"),
    );
    assert!(gd < gs, "gamma {gd} vs the seed's {gs}");
    // Re-certifying the written spec from scratch gives the same verdict.
    let mut fixed = g.spec.clone();
    fixed.certificate.transform = TransformChoice::Fixed(g.transform.clone());
    let again = certify(&fixed, &net, &CertifyOptions::from_spec(&fixed)).expect("certifies");
    assert!(again.certified());
}

#[test]
fn q1_and_q3_designs_certify() {
    for (path, objective) in [
        ("examples/path-one-layer.toml", DesignObjective::Margin),
        ("examples/three-layers.toml", DesignObjective::Coupling),
    ] {
        let spec = load(path, &[]);
        let net = Network::build(&spec.topology).expect("builds");
        let d = design(&spec, &net, Some(objective)).expect("feasible");
        assert!(d.certificate.certified(), "{path}");
        assert!(
            d.certificate.margin >= 1e-6,
            "{path}: margin {}",
            d.certificate.margin
        );
        assert_eq!(d.transform.len(), spec.protocol.layers);
    }
}

#[test]
fn infeasible_bounds_say_so_and_exit_1() {
    // Leader gains at most 0.01 cannot make C2 hold against delayed gains of at least 5.
    let tmp = tempfile::tempdir().expect("temp dir");
    let src =
        std::fs::read_to_string(repo().join("examples/authors-design.toml")).expect("example");
    let src = src
        .replace("bounds = [0.0, 10.0]", "bounds = [5.0, 10.0]")
        .replace("free = [\"leader\", \"delayed\"]", "free = [\"delayed\"]");
    let spec = tmp.path().join("infeasible.toml");
    std::fs::write(&spec, src).expect("write");
    scalecert()
        .args(["design", &spec.display().to_string()])
        .assert()
        .code(1)
        .stderr(predicates::str::contains("INFEASIBLE: no gains in [5, 10]"));
}

#[test]
fn written_spec_certifies_as_is() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("designed.toml");
    let json = scalecert()
        .args([
            "design",
            &repo()
                .join("examples/authors-design.toml")
                .display()
                .to_string(),
            "--objective",
            "margin",
            "--json",
            "--write",
        ])
        .arg(&out)
        .assert()
        .code(0)
        .get_output()
        .stdout
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&json).expect("one JSON object");
    for key in ["gains", "transform", "objective", "value", "certificate"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["certificate"]["certified"], true);
    scalecert()
        .args(["certify", &out.display().to_string(), "--json"])
        .assert()
        .code(0);
}
