//! Saturating couplings through the real binary: every coupling whose slope sup is 0.1 (the
//! seed's tanh(0.1 x)) certifies globally with the seed's sigma_under, and the printed slope
//! range is the true one (closed forms in the comments).

use assert_cmd::Command;
use serde_json::Value;

const SEED: &str = "examples/seed.toml";

fn certify_json(extra: &[&str]) -> (Option<i32>, Value) {
    let out = Command::cargo_bin("scalecert")
        .unwrap()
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
        assert!(
            (s - su).abs() <= 1e-9 * su,
            "{psi}: sigma_under {s} vs seed {su}"
        );
        let (lo, hi) = slopes(&v);
        assert!((-1e-9..=0.0).contains(&lo), "{psi}: slope lo {lo}");
        assert!((0.1..=0.1 + 1e-9).contains(&hi), "{psi}: slope hi {hi}");
    }
}

#[test]
fn rational_saturation_slopes_are_enclosed_tightly_with_and_without_a_box() {
    // d/dx x/(1+|x|) = 1/(1+|x|)^2: (0, 1] over R, [1/36, 1] on [-5, 5].
    let (code, v) = certify_json(&["--set", &coupling("x/(1+abs(x))")]);
    assert!(matches!(code, Some(0 | 1)), "{v}");
    let (lo, hi) = slopes(&v);
    assert!(
        (-1e-9..=0.0).contains(&lo) && (1.0..=1.0 + 1e-9).contains(&hi),
        "[{lo}, {hi}]"
    );
    let boxed = ["--set", "certificate.coupling_box=5"];
    let (code, v) = certify_json(&[&["--set", &coupling("x/(1+abs(x))")][..], &boxed].concat());
    assert!(matches!(code, Some(0 | 1)), "{v}");
    let (lo, hi) = slopes(&v);
    let exact = 1.0 / 36.0;
    assert!(lo <= exact && lo >= exact - 1e-9, "lo {lo}");
    assert!((1.0..=1.0 + 1e-9).contains(&hi), "hi {hi}");
    // d/dx 0.1 x / sqrt(1+x^2) = 0.1 (1+x^2)^(-3/2): [0.1 / 26^1.5, 0.1] ~ [7.54e-4, 0.1].
    let psi = coupling("0.1*x/sqrt(1+x^2)");
    let (code, v) = certify_json(&[&["--set", &psi][..], &boxed].concat());
    assert_eq!(code, Some(0), "{v}");
    let (lo, hi) = slopes(&v);
    let exact = 0.1 / 26f64.powf(1.5);
    assert!(
        lo <= exact + 1e-16 && lo >= exact - 1e-9,
        "lo {lo} vs {exact}"
    );
    assert!((0.1..=0.1 + 1e-9).contains(&hi), "hi {hi}");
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
