//! Saturating couplings through the real binary: every coupling whose slope sup is 0.1 (the
//! seed's tanh(0.1 x)) certifies globally with the seed's sigma_under, and the printed slope
//! range is the true one (closed forms in the comments).
//!
//! Tolerances: the slope search bisects until a bound is within 1e-12 absolute or 1e-10
//! relative of an incumbent point value (README, "Soundness"), and each bound is on its safe
//! side, so a slope bound is at most `slack(v)` = max(1e-12, 1e-10 |v|) outside the exact
//! value v and never inside it. (They were 1e-9, a hundred to a thousand times looser.)

use crate::util::scalecert;
use serde_json::Value;

const SEED: &str = "examples/seed.toml";

fn certify_json(extra: &[&str]) -> (Option<i32>, Value) {
    let out = scalecert()
        .args(["certify", SEED, "--json"])
        .args(extra)
        .output()
        .unwrap();
    let v: Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "{extra:?}: {e}; stderr: {}",
            String::from_utf8_lossy(&out.stderr)
        )
    });
    (out.status.code(), v)
}

/// How far outside the exact slope bound `v` the enclosure may sit (see the module doc).
fn slack(v: f64) -> f64 {
    1e-12_f64.max(1e-10 * v.abs())
}

fn coupling(psi: &str) -> String {
    format!("protocol.coupling=\"{psi}\"")
}

fn slopes(v: &Value) -> (f64, f64) {
    (
        v["slopes"][0].as_f64().unwrap(),
        v["slopes"][1].as_f64().unwrap(),
    )
}

#[test]
fn saturations_certify_globally_with_the_seeds_sigma_under() {
    let (code, seed) = certify_json(&[]);
    assert_eq!(code, Some(0));
    let su = seed["sigma_under"].as_f64().unwrap();
    // Every slope below lies in (0, 0.1] (or {0, 0.1} for the clamp): closure [0, 0.1].
    for psi in [
        "0.1*x/(1+abs(0.1*x))",
        "0.1*x/sqrt(1+(0.1*x)^2)",
        "0.1*atan(x)",
        "max(-1, min(1, 0.1*x))",
    ] {
        let (code, v) = certify_json(&["--set", &coupling(psi)]);
        assert_eq!(code, Some(0), "{psi}: {v}");
        assert_eq!(v["certified"], true, "{psi}");
        assert_eq!(v["local"], false, "{psi}: certified over all of R");
        assert_eq!(v["coupling_box"], Value::Null, "{psi}");
        let s = v["sigma_under"].as_f64().unwrap();
        // Not tightened: each coupling gets its own transform search (optimal to 1e-6 in
        // gamma, not in the transform), so the two sigma_unders are taken at transforms that
        // differ in their last digits; 1e-9 is what that leaves (measured 6.5e-10), not a
        // property of the slope enclosure (checked to `slack` just below).
        assert!(
            (s - su).abs() <= 1e-9 * su,
            "{psi}: sigma_under {s} vs seed {su}"
        );
        let (lo, hi) = slopes(&v);
        assert!((-slack(0.0)..=0.0).contains(&lo), "{psi}: slope lo {lo}");
        assert!(
            (0.1..=0.1 + slack(0.1)).contains(&hi),
            "{psi}: slope hi {hi}"
        );
    }
}

#[test]
fn rational_saturation_slopes_are_enclosed_tightly_with_and_without_a_box() {
    // d/dx x/(1+|x|) = 1/(1+|x|)^2: (0, 1] over R, [1/36, 1] on [-5, 5].
    let (code, v) = certify_json(&["--set", &coupling("x/(1+abs(x))")]);
    assert!(matches!(code, Some(0 | 1)), "{v}");
    let (lo, hi) = slopes(&v);
    assert!(
        (-slack(0.0)..=0.0).contains(&lo) && (1.0..=1.0 + slack(1.0)).contains(&hi),
        "[{lo}, {hi}]"
    );
    let boxed = ["--set", "certificate.coupling_box=5"];
    let (code, v) = certify_json(&[&["--set", &coupling("x/(1+abs(x))")][..], &boxed].concat());
    assert!(matches!(code, Some(0 | 1)), "{v}");
    let (lo, hi) = slopes(&v);
    let exact = 1.0 / 36.0;
    assert!(lo <= exact && lo >= exact - slack(exact), "lo {lo}");
    assert!((1.0..=1.0 + slack(1.0)).contains(&hi), "hi {hi}");
    // d/dx 0.1 x / sqrt(1+x^2) = 0.1 (1+x^2)^(-3/2): [0.1 / 26^1.5, 0.1] ~ [7.54e-4, 0.1].
    let psi = coupling("0.1*x/sqrt(1+x^2)");
    let (code, v) = certify_json(&[&["--set", &psi][..], &boxed].concat());
    assert_eq!(code, Some(0), "{v}");
    let (lo, hi) = slopes(&v);
    // `exact` is itself rounded (powf and the division: a few ulps, under 1e-18 here).
    let exact = 0.1 / 26f64.powf(1.5);
    assert!(
        lo <= exact + 1e-18 && lo >= exact - slack(exact),
        "lo {lo} vs {exact}"
    );
    assert!((0.1..=0.1 + slack(0.1)).contains(&hi), "hi {hi}");
}

#[test]
fn a_flat_sum_of_five_thousand_terms_is_a_coupling() {
    // 5,000 times 0.00002 x is 0.1 x: slope 0.1, like the seed's sup.
    let psi = vec!["0.00002*x"; 5000].join(" + ");
    let (code, v) = certify_json(&["--set", &coupling(&psi)]);
    assert_eq!(code, Some(0), "{v}");
    let (lo, hi) = slopes(&v);
    assert!(
        (lo - 0.1).abs() < 1e-12 && (hi - 0.1).abs() < 1e-12,
        "[{lo}, {hi}]"
    );
}
