//! What `certify` claims beyond C1-C3: whether the layers reject the spec's polynomial
//! disturbances, what the transform search proved, and that the numbers certified are the
//! ones the spec wrote (decimals enclosed, not rounded to the nearest double).

use crate::util::scalecert;
use scalecert::certify::{certify, problem, CertifyOptions};
use scalecert::jacobian::GainVector;
use scalecert::network::Network;
use scalecert::spec::{self, Norm};

/// The seed example with `edit` applied to its text.
fn seed_with(edit: impl Fn(String) -> String) -> tempfile::NamedTempFile {
    let src = std::fs::read_to_string("examples/seed.toml").expect("seed example");
    let f = tempfile::Builder::new()
        .suffix(".toml")
        .tempfile()
        .expect("temp file");
    std::fs::write(f.path(), edit(src)).expect("write spec");
    f
}

fn certify_json(path: &std::path::Path, extra: &[&str]) -> (i32, serde_json::Value) {
    let out = scalecert()
        .arg("certify")
        .arg(path)
        .arg("--json")
        .args(extra)
        .output()
        .expect("run");
    let v = serde_json::from_slice(&out.stdout).expect("one JSON object");
    (out.status.code().expect("exit code"), v)
}

const QUADRATIC: &str = "polynomial = [[0.07, 0.06], [0.02, -0.04], [0.001, 0.0]]";

fn quadratic_seed() -> tempfile::NamedTempFile {
    seed_with(|s| s.replace("polynomial = [[0.07, 0.06], [0.02, -0.04]]", QUADRATIC))
}

#[test]
fn a_quadratic_disturbance_with_two_layers_is_said_not_to_be_rejected() {
    let spec = quadratic_seed();
    let (code, v) = certify_json(spec.path(), &[]);
    // C1-C3 do not involve the disturbance: they still hold, and certify says both.
    assert_eq!(code, 0);
    assert_eq!(v["certified"], true);
    assert_eq!(v["rejects_polynomial"], false);
    assert_eq!(v["polynomial_degree"], 2);
    let out = scalecert()
        .arg("certify")
        .arg(spec.path())
        .output()
        .expect("run");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("CERTIFIED"), "{text}");
    assert!(
        text.contains("NOT REJECTED: the polynomial part of the disturbance on agent 0 has degree 2 >= q = 2, so it is NOT rejected"),
        "{text}"
    );
}

#[test]
fn the_seed_ramp_is_rejected_and_a_spec_without_polynomial_has_no_degree() {
    let (code, v) = certify_json(std::path::Path::new("examples/seed.toml"), &[]);
    assert_eq!(code, 0);
    assert_eq!(v["rejects_polynomial"], true);
    assert_eq!(v["polynomial_degree"], 1);
    let (_, v) = certify_json(std::path::Path::new("examples/grid.toml"), &[]);
    assert_eq!(v["rejects_polynomial"], true);
    assert!(
        v["polynomial_degree"].is_null(),
        "{}",
        v["polynomial_degree"]
    );
    // q = 1 rejects constants only: the seed's ramp is then not rejected.
    let spec = seed_with(|s| {
        s.replace("layers = 2 ", "layers = 1 ")
            .replace("[1.4342, 1.536, 0.4937]", "[1.4342, 1.536]")
            .replace("[0.321, 0.436, 0.213]", "[0.321, 0.436]")
    });
    let (_, v) = certify_json(spec.path(), &[]);
    assert_eq!(v["layers"], 1);
    assert_eq!(v["rejects_polynomial"], false);
    assert_eq!(v["polynomial_degree"], 1);
}

#[test]
fn check_fails_the_bound_of_a_spec_whose_polynomial_part_is_not_rejected() {
    let spec = quadratic_seed();
    let out = scalecert()
        .arg("check")
        .arg(spec.path())
        .args([
            "--set",
            "topology.circles=2",
            "--set",
            "simulation.horizon=5",
        ])
        .output()
        .expect("run");
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{text}");
    assert!(text.contains("degree 2"), "{text}");
    assert!(text.contains("reject"), "{text}");
}

/// (spec text, its certificate options) parsed and certified in the library.
fn certified(src: &str) -> scalecert::certify::Certificate {
    let spec = spec::parse(src, "test.toml", &[]).expect("valid spec");
    let net = Network::build(&spec.topology).expect("network");
    certify(&spec, &net, &CertifyOptions::from_spec(&spec)).expect("certificate")
}

const RING: &str = r#"
[topology]
kind = "ring"
agents = 8
[protocol]
layers = 1
delay = 0.2
leader_gains = [1.6, 0.64]
delayed_gains = [DELAYED, 0.025]
coupling = "x"
[certificate]
transform = [-0.8]
"#;

#[test]
fn a_decimal_gain_is_certified_as_written_not_as_its_double() {
    // 0.03 lies above fl(0.03) (by 1.1e-18): the certified system has c_0 = 3/100.
    let written = RING.replace("DELAYED", "0.03");
    let s = spec::parse(&written, "ring.toml", &[]).expect("valid spec");
    let net = Network::build(&s.topology).expect("network");
    let (p, _) = problem(&s, &net, Norm::Two).expect("problem");
    let c0 = p.gains.exact(GainVector::Delayed, 0);
    assert!(
        c0.contains(0.03) && c0.hi() > 0.03,
        "{c0:?} must hold 3/100 > fl(0.03)"
    );
    // 0.025 lies below its double: the enclosure reaches down, not up.
    let c1 = p.gains.exact(GainVector::Delayed, 1);
    assert!(c1.lo() < 0.025 && c1.hi() == 0.025, "{c1:?}");
    // 1.6 x 0.64: leader gains are enclosed too.
    assert!(!p.gains.exact(GainVector::Leader, 0).is_point());
    // The double fl(0.03), written out exactly, is a different (smaller) system.
    let exact_double = RING.replace(
        "DELAYED",
        "0.0299999999999999988897769753748434595763683319091796875",
    );
    let (a, b) = (certified(&written), certified(&exact_double));
    assert!(a.certified() && b.certified());
    assert!(
        a.sigma_under >= b.sigma_under,
        "sigma_under {} for 3/100 below {} for fl(0.03)",
        a.sigma_under,
        b.sigma_under
    );
    // A --set override is read as written too.
    let o: spec::Override = "protocol.delayed_gains=[0.03, 0.025]"
        .parse()
        .expect("override");
    let s2 = spec::parse(&exact_double, "ring.toml", &[o]).expect("valid spec");
    let (p2, _) = problem(&s2, &net, Norm::Two).expect("problem");
    assert_eq!(p2.gains.exact(GainVector::Delayed, 0), c0);
}

#[test]
fn the_delay_and_the_coupling_box_are_taken_at_their_upper_ends() {
    let s = spec::parse(
        &(RING
            .replace("DELAYED", "0.3")
            .replace("delay = 0.2", "delay = 0.3")
            + "coupling_box = 0.3\n"),
        "ring.toml",
        &[],
    )
    .expect("valid spec");
    assert_eq!(s.tau_max_upper(), 0.3_f64.next_up());
    assert_eq!(s.coupling_box_upper(), Some(0.3_f64.next_up()));
    let s = spec::parse(&RING.replace("DELAYED", "0.5"), "ring.toml", &[]).expect("valid");
    // 0.2 lies below fl(0.2) (by 1.1e-17): its upper end is that double; no box means none.
    assert_eq!(s.tau_max_upper(), 0.2);
    assert_eq!(s.coupling_box_upper(), None);
}

#[test]
fn with_no_transform_to_search_nothing_is_claimed_optimal() {
    // q = 0 (no layers): T = I; an uncertified spec must not read "proven optimal".
    let src = r#"
[topology]
kind = "ring"
agents = 6
[protocol]
layers = 0
delay = 0.2
leader_gains = [0.1]
delayed_gains = [2.0]
coupling = "x"
"#;
    let f = tempfile::Builder::new()
        .suffix(".toml")
        .tempfile()
        .expect("temp");
    std::fs::write(f.path(), src).expect("write");
    let out = scalecert()
        .arg("certify")
        .arg(f.path())
        .output()
        .expect("run");
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{text}");
    assert!(text.contains("NOT CERTIFIED"), "{text}");
    assert!(!text.contains("proven optimal"), "{text}");
    assert!(text.contains("q = 0: T_i = I"), "{text}");
}

#[test]
fn the_rate_optimality_gap_covers_every_transform_of_a_fine_grid() {
    // The gap is rigorous at both ends: lambda_hat (a lower bound at the chosen transform)
    // plus the gap must reach the rate of every transform, here sampled on a fine grid with
    // the floating-point evaluator (an independent estimate of the optimum).
    let spec = seed_with(|s| s.replace("objective = \"gain\" ", "objective = \"rate\" "));
    let (code, v) = certify_json(spec.path(), &[]);
    assert_eq!(code, 0);
    let lambda = v["lambda_hat"].as_f64().expect("lambda_hat");
    let gap = v["search"]["optimality_gap"].as_f64().expect("a gap");
    assert!(
        gap >= 0.0 && gap <= 1e-5 * lambda,
        "gap {gap} for lambda {lambda}"
    );
    let src = std::fs::read_to_string(spec.path()).expect("spec");
    let s = spec::parse(&src, "seed.toml", &[]).expect("valid");
    let net = Network::build(&s.topology).expect("network");
    let (p, _) = problem(&s, &net, Norm::Two).expect("problem");
    let t = v["transform"].as_array().expect("transform");
    let (a1, a2) = (t[0].as_f64().unwrap(), t[1].as_f64().unwrap());
    let mut best = 0.0_f64;
    let mut sampled = 0;
    for i in -20..=20 {
        for j in -20..=20 {
            let alpha = [a1 + 0.01 * i as f64, a2 + 0.01 * j as f64];
            let iv: Vec<_> = alpha
                .iter()
                .map(|&x| scalecert::interval::Interval::point(x))
                .collect();
            if let Ok(ev) = scalecert::certify::evaluate(&p, &iv, scalecert::certify::Mode::Approx)
            {
                if let Some(l) =
                    scalecert::certify::lambda_approx(ev.sigma_bar(), ev.sigma_under(), p.tau_max)
                {
                    best = best.max(l);
                    sampled += 1;
                }
            }
        }
    }
    // A rate exists at most transforms within 0.2 of the optimum: most of the 41 x 41
    // grid compared (a grid where almost nothing certifies would say little).
    assert!(
        sampled >= 41 * 41 / 2,
        "{sampled} of {} transforms had a rate",
        41 * 41
    );
    assert!(best > 0.0);
    assert!(
        lambda + gap >= best * (1.0 - 1e-12),
        "lambda_hat {lambda} + gap {gap} below a sampled rate {best}"
    );
}
