//! Every bound `certify` prints in its text output is rounded to its safe side: lower bounds
//! (sigma_bar, margin, lambda_hat) print a decimal <= the certificate's double, upper bounds
//! (sigma_under, kappa, gamma, the C2_i / C3_i table, the slope range's upper end) a decimal
//! at least it. The double is read from `certify --json` (serde_json's float_roundtrip: the JSON
//! number parses to exactly the double); both sides are compared as exact rationals.

use crate::util::scalecert;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::One;
use serde_json::Value;
use std::cmp::Ordering;

/// The exact value of a printed decimal (`-1.25e-7`, `0.4428618159`); `None` for `-`, `inf`.
fn decimal(text: &str) -> Option<BigRational> {
    let (neg, body) = match text.strip_prefix('-') {
        Some(b) => (true, b),
        None => (false, text),
    };
    let (mant, e) = match body.split_once('e') {
        Some((m, e)) => (m, e.parse::<i32>().ok()?),
        None => (body, 0),
    };
    let decimals = mant.split_once('.').map_or(0, |(_, f)| f.len()) as i32;
    let digits: String = mant.chars().filter(|c| *c != '.').collect();
    if digits.is_empty() || !digits.chars().all(|c| c.is_ascii_digit()) {
        return None;
    }
    let n: BigInt = digits.parse().ok()?;
    let k = e - decimals;
    let p = BigRational::from_integer(BigInt::from(10).pow(k.unsigned_abs()));
    let scale = if k >= 0 { p } else { BigRational::one() / p };
    let v = BigRational::from_integer(n) * scale;
    Some(if neg { -v } else { v })
}

fn exact(x: f64) -> BigRational {
    BigRational::from_float(x).expect("finite double")
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Side {
    Lower,
    Upper,
}

/// Checks that `printed` is on `side` of the double `x`; returns whether a comparison happened
/// (infinite or absent values are not compared).
fn check(what: &str, printed: &str, x: Option<f64>, side: Side) -> bool {
    let (Some(x), Some(p)) = (x.filter(|x| x.is_finite()), decimal(printed)) else {
        return false;
    };
    let ord = p.cmp(&exact(x));
    let ok = match side {
        Side::Lower => ord != Ordering::Greater,
        Side::Upper => ord != Ordering::Less,
    };
    assert!(
        ok,
        "{what}: printed {printed} is on the unsafe side of the bound {x:e} ({side:?})"
    );
    true
}

fn run(args: &[&str]) -> (String, Value) {
    let text = scalecert().args(args).output().expect("runs");
    let json = scalecert().args(args).arg("--json").output().expect("runs");
    assert!(
        matches!(text.status.code(), Some(0 | 1)),
        "{args:?}: {}",
        String::from_utf8_lossy(&text.stderr)
    );
    let v: Value = serde_json::from_slice(&json.stdout).expect("one JSON object");
    (String::from_utf8(text.stdout).expect("utf-8"), v)
}

/// Every printed bound of one `certify` run against its JSON; returns how many were compared.
fn check_run(args: &[&str]) -> usize {
    let (text, v) = run(args);
    let mut compared = 0;
    let rows = [
        ("sigma_bar", Side::Lower),
        ("sigma_under", Side::Upper),
        ("margin", Side::Lower),
        ("lambda_hat", Side::Lower),
        ("kappa", Side::Upper),
        ("gamma", Side::Upper),
    ];
    for (key, side) in rows {
        let line = text
            .lines()
            .find(|l| l.split_whitespace().next() == Some(key))
            .unwrap_or_else(|| panic!("{args:?}: no {key} row in\n{text}"));
        let printed = line.split_whitespace().nth(1).expect("a value");
        compared += usize::from(check(
            &format!("{args:?} {key}"),
            printed,
            v[key].as_f64(),
            side,
        ));
    }
    // The slope range `slopes in [lo, hi]`: lo rounded down, hi up.
    let slopes = text
        .split_once("slopes in [")
        .and_then(|(_, r)| r.split_once(']'))
        .map(|(s, _)| s.to_string())
        .expect("a slope range");
    let (lo, hi) = slopes.split_once(", ").expect("two ends");
    compared += usize::from(check("slope lo", lo, v["slopes"][0].as_f64(), Side::Lower));
    compared += usize::from(check("slope hi", hi, v["slopes"][1].as_f64(), Side::Upper));
    // The class table: C2_i and C3_i are upper bounds, one row per class in JSON order.
    let table: Vec<&str> = text
        .lines()
        .filter(|l| {
            let l = l.trim_start();
            // A family's classes, or a general network's rows (named by an agent).
            l.starts_with("in-degree ") || l.starts_with("like agent ")
        })
        .collect();
    let classes = v["classes"].as_array().expect("classes");
    assert_eq!(table.len(), classes.len(), "{args:?}: one row per class");
    for (row, c) in table.iter().zip(classes) {
        let cells: Vec<&str> = row.split_whitespace().collect();
        let (c2, c3) = (cells[cells.len() - 2], cells[cells.len() - 1]);
        compared += usize::from(check("C2_i", c2, c["c2"].as_f64(), Side::Upper));
        compared += usize::from(check("C3_i", c3, c["c3"].as_f64(), Side::Upper));
    }
    compared
}

#[test]
fn every_example_prints_its_bounds_on_the_safe_side() {
    let mut examples: Vec<_> = std::fs::read_dir("examples")
        .expect("examples/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    examples.sort();
    assert!(examples.len() >= 6, "{examples:?}");
    let mut compared = 0;
    for path in &examples {
        compared += check_run(&["certify", path.to_str().expect("utf-8 path")]);
    }
    // Other norms of the seed (different transforms and bounds), and a spec that fails C3.
    for norm in ["1", "inf"] {
        compared += check_run(&["certify", "examples/seed.toml", "--norm", norm]);
    }
    compared += check_run(&[
        "certify",
        "examples/seed.toml",
        "--set",
        "protocol.delayed_gains=[0.963, 1.308, 0.639]",
    ]);
    // Each run prints at least sigma_bar, sigma_under, margin, kappa and the slope range.
    assert!(
        compared >= 5 * (examples.len() + 3),
        "only {compared} comparisons"
    );
}

/// The two cases: a rigorous lower bound 0.44286181599076 printed as 0.442861816 (above
/// it) and an upper bound 4.8311535004990676 printed as 4.8311535 (below it).
#[test]
fn the_seed_prints_sigma_bar_down_and_kappa_up() {
    let (text, v) = run(&["certify", "examples/seed.toml"]);
    let value = |key: &str| {
        text.lines()
            .find(|l| l.split_whitespace().next() == Some(key))
            .and_then(|l| l.split_whitespace().nth(1))
            .map(str::to_string)
            .unwrap_or_else(|| panic!("no {key} row"))
    };
    assert!(check(
        "sigma_bar",
        &value("sigma_bar"),
        v["sigma_bar"].as_f64(),
        Side::Lower
    ));
    assert!(check(
        "kappa",
        &value("kappa"),
        v["kappa"].as_f64(),
        Side::Upper
    ));
    // Ten significant digits: the printed value is within 1e-9 relative of the bound.
    let sb = v["sigma_bar"].as_f64().expect("sigma_bar");
    let printed: f64 = value("sigma_bar").parse().expect("a number");
    assert!((sb - printed) / sb < 1e-9, "{printed} vs {sb}");
}

/// A C3 failure's message quotes sigma_under rounded up and sigma_bar rounded down.
#[test]
fn a_failing_verdict_quotes_its_bounds_on_the_safe_side() {
    let (text, v) = run(&[
        "certify",
        "examples/seed.toml",
        "--set",
        "protocol.delayed_gains=[0.963, 1.308, 0.639]",
    ]);
    let msg = text
        .lines()
        .find(|l| l.starts_with("NOT CERTIFIED: C3 fails"))
        .unwrap_or_else(|| panic!("a C3 failure in\n{text}"));
    let after = |key: &str| {
        msg.split_once(key)
            .map(|(_, r)| r.split_whitespace().next().expect("a value").to_string())
            .unwrap_or_else(|| panic!("{key} in {msg}"))
    };
    assert!(check(
        "C3 value",
        &after(" = "),
        v["sigma_under"].as_f64(),
        Side::Upper
    ));
    assert!(check(
        "sigma_bar",
        &after("sigma_bar = "),
        v["sigma_bar"].as_f64(),
        Side::Lower
    ));
}
