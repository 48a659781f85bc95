//! `delayed_scale`, the headroom of the delayed coupling: against an independent computation
//! of s* = max_T sigma_bar(T) / sigma_under_1(T) for the seed, its scaling law, the certifier
//! on both sides of it, a fixed transform, no delayed coupling, and the text and JSON of
//! `certify`.

use nalgebra::{Matrix3, Vector3};
use predicates::prelude::*;
use scalecert::certify::headroom::{headroom, Headroom, Scope, Status};
use scalecert::certify::{certify, CertifyOptions};
use scalecert::network::Network;
use scalecert::spec::{self, TransformChoice};

use crate::util::{load, scalecert};

/// The certificate of `spec` and the headroom `certify` reports with it.
fn measure(spec: &spec::Spec) -> (bool, Headroom) {
    let net = Network::build(&spec.topology).expect("builds");
    let opts = CertifyOptions::from_spec(spec);
    let cert = certify(spec, &net, &opts).expect("certificate");
    let h = headroom(spec, &net, &opts, &cert).expect("headroom");
    (cert.certified(), h)
}

fn with_delayed(spec: &spec::Spec, s: f64) -> spec::Spec {
    let mut out = spec.clone();
    for c in out.protocol.delayed_gains.iter_mut() {
        *c *= s;
    }
    out
}

/// s*(T) for the seed, independently of the library: every robot hears the leader and b = 0,
/// so C2 is mu_2(T A T^-1) = lambda_max(sym(T A T^-1)) with A = J - a e_0^T (no off-diagonal
/// terms), and C3 = 2 d_max sup psi' |T c|_2 |r|_2 (rank one, r the first row of T^-1),
/// d_max = 3, sup psi' = 0.1. nalgebra's symmetric eigensolver.
fn seed_ratio(a1: f64, a2: f64) -> f64 {
    let (a, c) = ([1.4342, 1.536, 0.4937], [0.321, 0.436, 0.213]);
    let t = Matrix3::new(1.0, a1, 0.0, 0.0, 1.0, a2, 0.0, 0.0, 1.0);
    let ti = t.try_inverse().expect("unit triangular");
    let m = Matrix3::new(-a[0], 1.0, 0.0, -a[1], 0.0, 1.0, -a[2], 0.0, 0.0);
    let p = t * m * ti;
    let sb = -((p + p.transpose()) * 0.5).symmetric_eigenvalues().max();
    let tc = t * Vector3::new(c[0], c[1], c[2]);
    let r = Vector3::new(ti[(0, 0)], ti[(0, 1)], ti[(0, 2)]);
    let su = 2.0 * 3.0 * 0.1 * tc.norm() * r.norm();
    if sb > 0.0 {
        sb / su
    } else {
        f64::NEG_INFINITY
    }
}

/// max over [-10, 10]^2 of `seed_ratio`: a grid of step 0.05, then a compass search (step
/// halving to 1e-12) from the five best grid points. A different algorithm from the
/// library's (Dinkelbach steps on a branch and bound with interval bounds).
fn seed_reference() -> (f64, [f64; 2]) {
    let mut pts: Vec<(f64, [f64; 2])> = Vec::new();
    for i in 0..=400 {
        for j in 0..=400 {
            let x = [-10.0 + 0.05 * f64::from(i), -10.0 + 0.05 * f64::from(j)];
            pts.push((seed_ratio(x[0], x[1]), x));
        }
    }
    pts.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut best = (f64::NEG_INFINITY, [0.0; 2]);
    for &(f0, x0) in pts.iter().take(5) {
        let (mut x, mut fx, mut step) = (x0, f0, 0.05);
        while step > 1e-12 {
            let mut moved = false;
            for k in 0..2 {
                for d in [step, -step] {
                    let mut y = x;
                    y[k] = (y[k] + d).clamp(-10.0, 10.0);
                    let fy = seed_ratio(y[0], y[1]);
                    if fy > fx {
                        (x, fx, moved) = (y, fy, true);
                    }
                }
            }
            if !moved {
                step *= 0.5;
            }
        }
        if fx > best.0 {
            best = (fx, x);
        }
    }
    best
}

#[test]
fn seed_delayed_scale_agrees_with_an_independent_maximisation_of_the_ratio() {
    let (reference, at) = seed_reference();
    assert!(
        (2.0..2.02).contains(&reference),
        "reference {reference} at {at:?}"
    );
    assert!(at.iter().all(|a| a.abs() < 9.0), "optimum inside the box");
    let spec = load("examples/seed.toml", &[]);
    let (certified, h) = measure(&spec);
    assert!(certified);
    assert_eq!(h.status, Status::Tight);
    assert_eq!(
        h.scope,
        Scope::Searched {
            transform_box: 10.0
        }
    );
    let s = h.scale.expect("a scale");
    let upper = h.upper.expect("a proven upper end");
    // The library's bracket [s, upper] is proven to hold s* and to be 1e-6 wide; the
    // reference is a value of the ratio at a point, so below s*, and a converged local
    // search on a smooth maximum, so within rounding (1e-12) of it.
    assert!(upper / s - 1.0 <= 1e-6, "bracket [{s}, {upper}]");
    assert!(
        s <= reference * (1.0 + 1e-12),
        "{s} above the reference {reference}"
    );
    assert!(
        upper >= reference * (1.0 - 1e-12),
        "proven upper end {upper} below the reference {reference}"
    );
    assert!(s >= reference * (1.0 - 1.1e-6), "{s} vs {reference}");
}

#[test]
fn scaling_the_delayed_gains_divides_the_headroom() {
    let seed = load("examples/seed.toml", &[]);
    let (_, base) = measure(&seed);
    let s1 = base.scale.expect("seed scale");
    // scale(k c) = scale(c) / k: both are within 1e-6 relative below their s*, and
    // s*(k c) = s*(c) / k up to the rounding of k c_k.
    for k in [3.0, 0.25, 7.5] {
        let (_, h) = measure(&with_delayed(&seed, k));
        assert_eq!(h.status, Status::Tight, "k = {k}");
        let sk = h.scale.expect("a scale");
        assert!(
            (sk * k / s1 - 1.0).abs() <= 1.01e-6,
            "k = {k}: {sk} * {k} vs {s1}"
        );
    }
}

#[test]
fn the_certifier_certifies_at_delayed_scale_and_not_just_above() {
    let seed = load("examples/seed.toml", &[]);
    let (_, h) = measure(&seed);
    let s = h.scale.expect("seed scale");
    let net = Network::build(&seed.topology).expect("builds");
    let at = with_delayed(&seed, s);
    let opts = CertifyOptions::from_spec(&at);
    let cert = certify(&at, &net, &opts).expect("certificate");
    assert!(cert.certified(), "{:?}", cert.verdict);
    let above = with_delayed(&seed, s * (1.0 + 2e-6));
    let cert = certify(&above, &net, &CertifyOptions::from_spec(&above)).expect("certificate");
    assert!(!cert.certified(), "certified at {} x", s * (1.0 + 2e-6));
    // At the witness transform too.
    let mut fixed = CertifyOptions::from_spec(&at);
    fixed.transform = TransformChoice::Fixed(h.transform.clone());
    assert!(certify(&at, &net, &fixed).expect("certificate").certified());
}

#[test]
fn at_a_fixed_transform_the_headroom_is_the_ratio_there() {
    let spec = load(
        "examples/seed.toml",
        &["certificate.transform=[-0.6, -1.5]"],
    );
    let (_, h) = measure(&spec);
    assert_eq!(h.scope, Scope::Fixed);
    assert_eq!(h.status, Status::Tight);
    assert_eq!(h.transform, vec![-0.6, -1.5]);
    let reference = seed_ratio(-0.6, -1.5);
    let s = h.scale.expect("a scale");
    // Backed off by 1e-8 from the rigorous ratio; eigenvalue rounding is far smaller.
    assert!(
        s <= reference && s >= reference * (1.0 - 2e-8),
        "{s} vs {reference}"
    );
    assert!(h
        .render()
        .contains("at the fixed transform alpha = (-0.6, -1.5)"));
}

#[test]
fn no_delayed_coupling_has_no_headroom_to_measure() {
    let spec = load(
        "examples/seed.toml",
        &["protocol.delayed_gains=[0.0, 0.0, 0.0]"],
    );
    let (_, h) = measure(&spec);
    assert_eq!(h.status, Status::NoDelayedCoupling);
    assert_eq!(h.scale, None);
    assert!(h.tight());
}

#[test]
fn a_spec_failing_c2_everywhere_has_no_certifying_scale() {
    // No robot hears the leader: C2 >= 0 for every transform (A_bar_ii = J is nilpotent).
    let spec = load("examples/seed.toml", &["topology.leader=\"none\""]);
    let (certified, h) = measure(&spec);
    assert!(!certified);
    assert_eq!(h.status, Status::NoneCertifies);
    assert_eq!(h.scale, None);
}

/// The number after `prefix` in `text`, checked against the headroom s_ref of the
/// independent reference (util::reference::seed_scale_limit, a brute-force maximisation of
/// sigma_bar / sigma_under, accurate to ~1e-11): the printed value is a lower bound proven
/// within 1e-6 relative, printed at 7 significant digits rounded down, so it lies in
/// [s_ref (1 - 1e-6) (1 - 1e-6), s_ref (1 + 1e-10)].
fn printed_scale_matches(text: &str, prefix: &str, s_ref: f64) {
    let printed: f64 = text
        .split(prefix)
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .unwrap_or_else(|| panic!("no `{prefix}` in:\n{text}"))
        .parse()
        .expect("a number");
    assert!(
        printed <= s_ref * (1.0 + 1e-10) && printed >= s_ref * (1.0 - 2e-6),
        "{prefix}{printed} vs the reference {s_ref}"
    );
}

#[test]
fn certify_prints_the_seed_headroom_and_its_json_key() {
    let out = scalecert()
        .args(["certify", "examples/seed.toml"])
        .assert()
        .code(0)
        .stdout(predicate::str::contains(
            "(rigorous lower bound, proven within 1e-6 relative) and still certify at some transform in [-10, 10]^q",
        ))
        .get_output()
        .stdout
        .clone();
    let s_ref = crate::util::reference::seed_scale_limit();
    printed_scale_matches(
        &String::from_utf8(out).expect("utf-8"),
        "delayed coupling headroom: the delayed gains can be scaled by up to ",
        s_ref,
    );
    let out = scalecert()
        .args(["certify", "examples/seed.toml", "--json"])
        .assert()
        .code(0)
        .get_output()
        .stdout
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out).expect("one JSON object");
    let s = v["delayed_scale"].as_f64().expect("delayed_scale");
    assert!(
        s <= s_ref * (1.0 + 1e-10) && s >= s_ref * (1.0 - 1e-6),
        "{s} vs {s_ref}"
    );
    assert_eq!(v["delayed_scale_tight"], true);
}

#[test]
fn tripled_delayed_gains_print_the_headroom_and_the_commands_that_help() {
    let out = scalecert()
        .args([
            "certify",
            "examples/seed.toml",
            "--set",
            "protocol.delayed_gains=[0.963, 1.308, 0.639]",
        ])
        .assert()
        .code(1)
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8(out).expect("utf-8");
    assert!(text.contains("NOT CERTIFIED: C3"), "{text}");
    // The delayed gains are the seed's tripled exactly (0.963 = 3 x 0.321, ...), and they
    // enter C3 linearly: the headroom is the seed's divided by 3.
    let s_ref = crate::util::reference::seed_scale_limit() / 3.0;
    printed_scale_matches(
        &text,
        "delayed coupling headroom: the delayed gains can be scaled by up to ",
        s_ref,
    );
    printed_scale_matches(
        &text,
        "what would help: the delayed gains are too large for C3: scaled by ",
        s_ref,
    );
    assert!(text.contains("certifies (checked)"), "{text}");
    // The suggested certify command replaces the user's delayed gains, not adds to them.
    let line = text
        .lines()
        .find(|l| l.contains("certifies (checked)"))
        .expect("the scaled-gains hint");
    assert_eq!(line.matches("protocol.delayed_gains=").count(), 1, "{line}");
    assert!(
        text.contains("what would help: to design the largest delayed gains that certify: scalecert design examples/seed.toml --objective coupling --set 'protocol.delayed_gains=[0.963, 1.308, 0.639]'"),
        "{text}"
    );
}

#[test]
fn the_suggested_gains_certify_when_pasted() {
    let out = scalecert()
        .args([
            "certify",
            "examples/seed.toml",
            "--json",
            "--set",
            "protocol.delayed_gains=[0.963, 1.308, 0.639]",
        ])
        .assert()
        .code(1)
        .get_output()
        .stdout
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out).expect("one JSON object");
    let hint = v["hints"][0].as_str().expect("a hint").to_string();
    // The last --set of the suggested command holds the scaled gains.
    let (_, tail) = hint.rsplit_once("--set '").expect("a --set in the hint");
    let set = tail.split('\'').next().expect("quoted");
    assert!(set.starts_with("protocol.delayed_gains=["), "{set}");
    scalecert()
        .args(["certify", "examples/seed.toml", "--set", set])
        .assert()
        .code(0);
}
