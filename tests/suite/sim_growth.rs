//! The growth check of a simulation (`scalecert::sim::growth`): the seed decays as its residual's
//! envelope predicts; polynomial and residual disturbances that the layers do not reject leave
//! deviations that grow, or level off, at the rates the linearised closed loop predicts; a
//! deviation above the bound's initial value is found where the recorded trajectory crosses it;
//! and `simulate` reports all of it in its JSON, its text and its exit code.

use scalecert::sim::{simulate, GrowthVerdict, SimOptions, Simulation};

use crate::util::certified;
use crate::util::cli::scalecert;
use crate::util::examples::seed_simulations;

/// (M^-1)_00 for M = a I + k L on a path of `n` agents, L the Laplacian of the path (agent i
/// hears i - 1 and i + 1): M is tridiagonal, solved by forward elimination and back
/// substitution (Thomas).
fn path_inverse_00(n: usize, a: f64, k: f64) -> f64 {
    let degree = |i: usize| if i == 0 || i + 1 == n { 1.0 } else { 2.0 };
    let diag: Vec<f64> = (0..n).map(|i| a + k * degree(i)).collect();
    let off = -k;
    // Forward: c'_i = off / (d_i - off c'_{i-1}), r'_i = (r_i - off r'_{i-1}) / (...), r = e_0.
    let mut c = vec![0.0; n];
    let mut r = vec![0.0; n];
    for i in 0..n {
        let (cp, rp) = if i == 0 {
            (0.0, 0.0)
        } else {
            (c[i - 1], r[i - 1])
        };
        let m = diag[i] - off * cp;
        c[i] = off / m;
        r[i] = (if i == 0 { 1.0 } else { 0.0 } - off * rp) / m;
    }
    let mut y = r[n - 1];
    for i in (0..n - 1).rev() {
        y = r[i] - c[i] * y;
    }
    y
}

#[test]
fn the_path_inverse_solves_its_system() {
    // Two agents: M = [[a + k, -k], [-k, a + k]], (M^-1)_00 = (a + k) / ((a + k)^2 - k^2).
    let (a, k) = (0.64, 0.03);
    let want = (a + k) / ((a + k) * (a + k) - k * k);
    assert!((path_inverse_00(2, a, k) - want).abs() < 1e-15);
    // No coupling: 1 / a.
    assert!((path_inverse_00(20, 1.6, 0.0) - 1.0 / 1.6).abs() < 1e-15);
}

/// D(t) = max_i |x_i - x_i*|_2 of a recorded trajectory at each of its times.
fn max_over_agents(sim: &Simulation) -> Vec<(f64, f64)> {
    let tr = sim.trajectory.as_ref().expect("recorded");
    tr.times
        .iter()
        .enumerate()
        .map(|(r, &t)| {
            let row = &tr.deviations[r * sim.agents..(r + 1) * sim.agents];
            (t, row.iter().fold(0.0_f64, |m, &v| m.max(v)))
        })
        .collect()
}

/// The seed after its transient is driven by the residual 0.05 sin(t) e^{-0.3 t} (the
/// polynomial part is rejected by the two layers, and the closed loop's own modes are faster):
/// in the linear regime (tanh(0.1 x) at arguments below 1e-4) every agent's deviation is
/// e^{-0.3 t} times a sinusoid of period 2 pi, so D(t) = e^{-0.3 t} f(t) with f of period pi.
/// The sup over [a, a + W) (W much longer than pi) then lies in its first period, and
/// shifting the window by H/3 = k pi + r scales it by between e^{-0.3 (k + 1) pi} and
/// e^{-0.3 k pi}: the ratio s_L / s_M lies in [e^{-0.3 (H/3 + pi)}, e^{-0.3 (H/3 - pi)}].
#[test]
fn the_seed_decays_over_its_last_third_as_its_residual_envelope_predicts() {
    let (sim, reference) = seed_simulations();
    let h = sim.horizon;
    let (lo, hi) = (
        (-0.3 * (h / 3.0 + std::f64::consts::PI)).exp(),
        (-0.3 * (h / 3.0 - std::f64::consts::PI)).exp(),
    );
    for (run, what) in [(sim, "rtol 1e-8"), (reference, "rtol 1e-12")] {
        let g = &run.growth;
        assert_eq!(g.verdict, GrowthVerdict::Decays, "{what}: {g:?}");
        assert!(!g.flagged() && !run.growth_fails(), "{what}");
        assert_eq!((g.middle.from, g.middle.to), (h / 3.0, 2.0 * h / 3.0));
        assert_eq!((g.last.from, g.last.to), (2.0 * h / 3.0, h));
        let b = run.eq5.as_ref().expect("the bound applies");
        assert_eq!(g.initial_bound, Some(b.terms.at(0.0)), "{what}");
        assert_eq!(g.first_exceedance, None, "{what}");
        let (a_m, a_l) = (g.middle.allowance.unwrap(), g.last.allowance.unwrap());
        // The ratio, with the allowances on the side that makes each comparison weakest.
        let (ratio_lo, ratio_hi) = (
            (g.last.sup - a_l) / (g.middle.sup + a_m),
            (g.last.sup + a_l) / (g.middle.sup - a_m),
        );
        assert!(
            ratio_hi >= lo && ratio_lo <= hi,
            "{what}: s_L / s_M in [{ratio_lo:e}, {ratio_hi:e}], predicted [{lo:e}, {hi:e}]"
        );
    }
    // The reference resolves its last third to 1%: its ratio itself is in the bracket.
    let g = &reference.growth;
    assert!(g.last.allowance.unwrap() < 0.01 * g.last.sup, "{g:?}");
    let ratio = g.last.sup / g.middle.sup;
    assert!(
        ratio >= lo && ratio <= hi,
        "{ratio:e} not in [{lo:e}, {hi:e}]"
    );
}

/// The same run recorded on a uniform 0.05 s grid, a sampling independent of the
/// integrator's: the grid sees the same decay, resolved beyond the allowances, and the
/// recorder's sups agree with the grid's to 25%. Both take D at points at most 0.1 s apart
/// (the recorder: a quarter of a step, the seed's steps average 0.34 s), and at the start of
/// the middle third, where its sup lies, D falls by about half in 0.5 s.
#[test]
fn the_seeds_growth_windows_agree_with_its_recorded_trajectory() {
    let (spec, net, cert) = certified("examples/seed.toml", &[]);
    let mut opts = SimOptions::from_spec(&spec);
    opts.record_every = Some(0.05);
    let sim = simulate(&spec, &net, &cert, &opts, None).expect("simulation runs");
    let g = &sim.growth;
    let in_window = |w: &scalecert::sim::growth::Window, t: f64, closed: bool| {
        t >= w.from && (t < w.to || (closed && t <= w.to))
    };
    let grid = max_over_agents(&sim);
    let sup = |w, closed| {
        grid.iter()
            .filter(|(t, _)| in_window(w, *t, closed))
            .fold(0.0_f64, |m, (_, d)| m.max(*d))
    };
    let (grid_m, grid_l) = (sup(&g.middle, false), sup(&g.last, true));
    let (a_m, a_l) = (g.middle.allowance.unwrap(), g.last.allowance.unwrap());
    assert!(
        grid_l + a_l < grid_m - a_m,
        "grid: {grid_l:e} + {a_l:e} vs {grid_m:e} - {a_m:e}"
    );
    for (rec, grid, what) in [
        (g.middle.sup, grid_m, "middle"),
        (g.last.sup, grid_l, "last"),
    ] {
        assert!(
            (rec / grid - 1.0).abs() < 0.25,
            "{what}: recorder {rec:e} vs grid {grid:e}"
        );
    }
}

/// `simulate SPEC --json ARGS`: (exit code, JSON, the same run's text).
fn simulate_both(spec: &str, args: &[&str]) -> (i32, serde_json::Value, String) {
    let json = scalecert()
        .args(["simulate", spec, "--json"])
        .args(args)
        .output()
        .unwrap();
    let text = scalecert()
        .args(["simulate", spec])
        .args(args)
        .output()
        .unwrap();
    assert_eq!(json.status.code(), text.status.code(), "{args:?}");
    let v = serde_json::from_slice(&json.stdout)
        .unwrap_or_else(|e| panic!("{args:?}: {e}\n{}", String::from_utf8_lossy(&json.stderr)));
    (
        json.status.code().unwrap(),
        v,
        String::from_utf8(text.stdout).unwrap(),
    )
}

/// The number printed after `label` in `text` (up to the next space or comma).
fn printed_after(text: &str, label: &str) -> f64 {
    let at = text
        .find(label)
        .unwrap_or_else(|| panic!("`{label}` not in:\n{text}"));
    let rest = &text[at + label.len()..];
    let end = rest.find([' ', ',', ';', '\n']).unwrap_or(rest.len());
    rest[..end]
        .parse()
        .unwrap_or_else(|e| panic!("`{}` after `{label}`: {e}", &rest[..end]))
}

/// Checks a slope (s_L - s_M) / (H/3) of a deviation that grows linearly, at `rate` from the
/// closed form, in a run of horizon 60 s: s_L is D(60) (the last sample is at the horizon),
/// s_M the last sample before 40 s, at most a quarter of a step early, so the estimate is
/// rate (20 + delta) / 20 with 0 <= delta <= 1 s (steps under 4 s): from `tol` below rate (the
/// closed form's own error) to 5% above.
#[track_caller]
fn assert_linear_growth(s_m: f64, s_l: f64, rate: f64, tol: f64) {
    let slope = (s_l - s_m) / 20.0;
    assert!(
        slope >= rate * (1.0 - tol) && slope <= rate * (1.0 + tol) * (21.0 / 20.0),
        "slope {slope:e} vs closed form {rate:e}"
    );
}

/// The growth object's sup and allowance of a window.
fn window(g: &serde_json::Value, which: &str) -> (f64, f64) {
    (
        g[which]["sup"].as_f64().unwrap(),
        g[which]["allowance"].as_f64().unwrap(),
    )
}

/// One layer (q = 1) rejects constants; a quadratic dbar_2 t^2 on agent 0 leaves a deviation
/// growing linearly. With e = E t + F, the layer's zeta_1 = r_1 + dbar(t) has
/// zeta_1' = -M_1 e + dbar_1 + 2 dbar_2 t (tanh(0.1 x) linearised: M_1 = a_1 I + 0.1 c_1 L),
/// bounded only if M_1 E = 2 dbar_2 at agent 0: |E_0| = 2 (M_1^-1)_00 |dbar_2|. F is parallel
/// to E (dbar_0 is rejected, dbar_1 = 0, the residual is along x), so D(t) = |E_0| t + |F_0|
/// once the transient (rate 0.8, e^{-16} by t = 20 s) has gone, and s_L - s_M = |E_0| H/3 up
/// to the sampling ([`assert_linear_growth`]), the residual's tail (0.05 e^{-6} at t = 20 s,
/// 1e-3 of the growth) and tanh's curvature ((0.1 * 0.2)^2 / 3 ~ 1e-4): 0.3%.
#[test]
fn a_quadratic_disturbance_on_one_layer_grows_linearly_and_fails_simulate() {
    let quadratic = "disturbance.0.polynomial=[[0.05, -0.02], [0.0, 0.0], [0.001, 0.0]]";
    let (code, v, text) = simulate_both("examples/path-one-layer.toml", &["--set", quadratic]);
    let g = &v["growth"];
    assert_eq!(g["verdict"], "grows", "{g}");
    assert_eq!(g["flagged"], true);
    assert_eq!(g["fails"], true);
    assert_eq!(code, 1);
    let (s_m, a_m) = window(g, "middle");
    let (s_l, a_l) = window(g, "last");
    let predicted = 2.0 * path_inverse_00(20, 0.64, 0.1 * 0.3) * 0.001;
    assert_linear_growth(s_m, s_l, predicted, 3e-3);
    // The last third ends at D(60) = 60 |E_0| + |F_0|, the middle third near D(40).
    assert!(s_l > 1.4 * s_m && s_l - a_l > s_m + a_m, "{g}");
    // The text states the verdict with this run's numbers (3 significant digits).
    let line = text
        .lines()
        .find(|l| l.starts_with("GROWTH: the deviation grows over the last third"))
        .unwrap_or_else(|| panic!("no growth line in:\n{text}"));
    assert!(
        line.contains("beyond the relative tolerance 1e-3"),
        "{line}"
    );
    let shown_l = printed_after(line, "sup over [40, 60] s = ");
    let shown_m = printed_after(line, "sup over [20, 40) s = ");
    assert!((shown_l / s_l - 1.0).abs() < 5e-3, "{line} vs {s_l}");
    assert!((shown_m / s_m - 1.0).abs() < 5e-3, "{line} vs {s_m}");
    assert!(shown_l > shown_m, "{line}");
}

/// A path of 20 with no layer (q = 0), the one-layer example's gains: certified, and a
/// residual w(t) on agent 0 along x is not rejected. In the linear regime and for a w that
/// varies slowly against the closed loop (rate 1.6), e_0(t) = (M_0^-1)_00 w(t) to first order,
/// M_0 = a_0 I + 0.1 c_0 L.
const NO_LAYER_PATH: &str = r#"
name = "Path of 20, no layer"
dimension = 2

[topology]
kind = "path"
agents = 20
spacing = 1.0

[protocol]
layers = 0
delay = 0.25
leader_gains = [1.6]
delayed_gains = [0.3]
coupling = "tanh(0.1*x)"

[[disturbance]]
agent = 0
polynomial = []
residual = ["0.0", "0.0"]

[simulation]
horizon = 60.0
leader_velocity = [0.5, 0.0]
"#;

/// (M_0^-1)_00 of [`NO_LAYER_PATH`].
fn no_layer_gain() -> f64 {
    path_inverse_00(20, 1.6, 0.1 * 0.3)
}

fn no_layer_spec() -> (tempfile::TempDir, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("path-no-layer.toml");
    std::fs::write(&path, NO_LAYER_PATH).unwrap();
    let path = path.to_str().unwrap().to_string();
    (dir, path)
}

/// A residual ramp w = 0.001 t: the bound (5) holds (its gamma W takes W = sup |w| = 0.06 over
/// the horizon); the deviation grows at (M_0^-1)_00 0.001 m/s (the lag of the first-order
/// response shifts both windows alike; tanh at arguments below 0.04 is linear to 1e-5). The
/// run is flagged, not failed: the certified bound that holds contains it.
#[test]
fn a_deviation_that_grows_under_a_bound_that_holds_is_flagged_not_failed() {
    let (_dir, spec) = no_layer_spec();
    let (code, v, text) = simulate_both(
        &spec,
        &["--set", r#"disturbance.0.residual=["0.001*t", "0.0"]"#],
    );
    assert_eq!(v["bound"]["holds"], true, "{}", v["bound"]);
    let g = &v["growth"];
    assert_eq!(g["verdict"], "grows", "{g}");
    assert_eq!(
        (g["flagged"].clone(), g["fails"].clone()),
        (true.into(), false.into())
    );
    assert_eq!(code, 0, "the bound holds: growth is flagged, not a failure");
    let (s_m, _) = window(g, "middle");
    let (s_l, _) = window(g, "last");
    assert_linear_growth(s_m, s_l, no_layer_gain() * 0.001, 3e-3);
    assert!(
        text.contains("GROWTH: the deviation grows") && text.contains("(flagged, not a failure"),
        "{text}"
    );
}

/// The seed over 5 s: the residual's transient still rises in the last third, under a bound
/// (5) that holds, so the run is flagged and passes (over its 80 s it decays,
/// [`the_seed_decays_over_its_last_third_as_its_residual_envelope_predicts`]).
#[test]
fn the_seed_over_a_short_horizon_still_grows_under_its_bound_and_passes() {
    let (code, v, text) = simulate_both("examples/seed.toml", &["--horizon", "5"]);
    assert_eq!(v["bound"]["holds"], true);
    assert_eq!(v["growth"]["verdict"], "grows", "{}", v["growth"]);
    assert_eq!(v["growth"]["fails"], false);
    assert_eq!(code, 0);
    assert!(text.contains("a transient still rising"), "{text}");
}

/// A residual that levels off, w = 0.05 (1 - e^{-0.2 t}): D = (M_0^-1)_00 w to first order,
/// so s_L = (M_0^-1)_00 0.05 (1 - e^{-12}) and s_L / s_M - 1 = e^{-8} - e^{-12} = 3.3e-4, an
/// increase above the allowances and below REL_TOL = 1e-3: no decay. The lag of the response
/// (about 1 / 1.6 s) takes w back by e^{0.2 / 1.6} in e^{-8}: within a factor 2. The bound holds
/// (a persistent residual), so the flag does not fail the run.
#[test]
fn a_deviation_that_levels_off_under_a_bound_that_holds_is_flagged_but_not_a_failure() {
    let (_dir, spec) = no_layer_spec();
    let residual = r#"disturbance.0.residual=["0.05*(1 - exp(-0.2*t))", "0.0"]"#;
    let (code, v, text) = simulate_both(&spec, &["--set", residual]);
    assert_eq!(v["bound"]["holds"], true, "{}", v["bound"]);
    let g = &v["growth"];
    assert_eq!(g["verdict"], "no-decay", "{g}");
    assert_eq!(g["flagged"], true);
    assert_eq!(g["fails"], false);
    assert_eq!(code, 0);
    let (s_m, _) = window(g, "middle");
    let (s_l, _) = window(g, "last");
    let level = no_layer_gain() * 0.05 * (1.0 - (-12.0_f64).exp());
    assert!((s_l / level - 1.0).abs() < 1e-3, "{s_l} vs {level}");
    let rise = s_l / s_m - 1.0;
    let predicted = (-8.0_f64).exp() - (-12.0_f64).exp();
    assert!(
        rise > 0.5 * predicted && rise < 2.0 * predicted,
        "rise {rise:e} vs {predicted:e}"
    );
    assert!(
        text.contains("GROWTH: the deviation does not decay over the last third")
            && text.contains("the bound (5) holds")
            && text.contains("not a failure"),
        "{text}"
    );
}

/// A constant offset dbar_0 = (0.05, -0.02) with a slow ramp dbar_1 = (1e-6, 0) and no layer:
/// e_0 = (M_0^-1)_00 (dbar_0 + dbar_1 (t - lag)) to first order, so s_L - s_M is
/// (M_0^-1)_00 (|dbar_0 + 60 dbar_1| - |dbar_0 + 40 dbar_1|), 3.4e-4 of s_M: no decay. The
/// bound does not apply (degree 1 >= q = 0), so the flag fails the run.
#[test]
fn an_offset_that_does_not_decay_without_a_bound_fails_simulate() {
    let (_dir, spec) = no_layer_spec();
    let polynomial = "disturbance.0.polynomial=[[0.05, -0.02], [1e-6, 0.0]]";
    let (code, v, text) = simulate_both(&spec, &["--set", polynomial]);
    assert_eq!(v["bound"]["applicable"], false);
    let g = &v["growth"];
    assert_eq!(g["verdict"], "no-decay", "{g}");
    assert_eq!(
        (g["flagged"].clone(), g["fails"].clone()),
        (true.into(), true.into())
    );
    assert_eq!(code, 1);
    let (s_m, _) = window(g, "middle");
    let (s_l, _) = window(g, "last");
    // |dbar_0 + dbar_1 t| is linear in t to 1e-7 over [40, 60] (dbar_1 t << dbar_0).
    let at = |t: f64| no_layer_gain() * (0.05 + 1e-6 * t).hypot(-0.02);
    assert_linear_growth(s_m, s_l, (at(60.0) - at(40.0)) / 20.0, 1e-2);
    assert!(text.contains("so this is a failure"), "{text}");
}

/// The seed with kappa and gamma 100 times too small (as in `sim_allowance`): b(0) is then
/// about 0.018 against a peak deviation of 0.056, so a deviation exceeds b(0), first where
/// the recorded trajectory (max_norm, the same p-norm) first crosses b(0) plus the
/// allowance, to within a step of the seed (under 0.5 s).
#[test]
fn a_deviation_above_the_initial_bound_is_found_where_the_trajectory_crosses_it() {
    let (spec, net, mut cert) = certified("examples/seed.toml", &["simulation.horizon=20"]);
    cert.gamma = cert.gamma.map(|g| g / 100.0);
    cert.kappa /= 100.0;
    let mut opts = SimOptions::from_spec(&spec);
    opts.record_every = Some(0.01);
    let sim = simulate(&spec, &net, &cert, &opts, None).expect("simulation runs");
    let g = &sim.growth;
    assert_eq!(g.verdict, GrowthVerdict::AboveBound, "{g:?}");
    assert!(g.flagged() && sim.growth_fails());
    let b0 = g.initial_bound.expect("the bound applies");
    assert_eq!(b0, sim.eq5.as_ref().unwrap().terms.at(0.0));
    let e = g.first_exceedance.as_ref().expect("an exceedance");
    assert!(e.deviation - e.allowance > b0, "{e:?} vs {b0}");
    let tr = sim.trajectory.as_ref().unwrap();
    let crossing = tr
        .times
        .iter()
        .zip(tr.max_norm.iter().zip(&tr.allowance))
        .find(|(_, (d, a))| **d - **a > b0)
        .map(|(t, _)| *t)
        .expect("the trajectory crosses b(0)");
    assert!(
        (e.t - crossing).abs() < 0.5,
        "first exceedance at {} s, the trajectory crosses at {crossing} s",
        e.t
    );
    let v = sim.to_json();
    let j = &v["growth"];
    assert_eq!(j["verdict"], "above-bound");
    assert_eq!(j["initial_bound"], b0);
    let keys: Vec<&str> = j["first_exceedance"]
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    assert_eq!(keys, ["t", "deviation", "allowance"]);
    assert_eq!(j["first_exceedance"]["t"], e.t);
    assert!(sim
        .render()
        .contains("GROWTH: the deviation exceeds the certified bound's initial value"));
}

/// The `growth` object of `simulate --json`: its keys, their types, and numbers that follow
/// from the rest of the output (b(0) = kappa history + gamma residual_sup, rounded up; the
/// windows the thirds of the horizon), with one growth line in the text.
#[test]
fn simulate_json_carries_the_growth_object() {
    let (code, v, text) =
        simulate_both("examples/seed.toml", &["--circles", "2", "--horizon", "30"]);
    assert_eq!(code, 0);
    let g = &v["growth"];
    let keys: Vec<&str> = g.as_object().unwrap().keys().map(String::as_str).collect();
    assert_eq!(
        keys,
        [
            "verdict",
            "flagged",
            "fails",
            "middle",
            "last",
            "initial_bound",
            "first_exceedance",
            "tolerance"
        ]
    );
    for (w, from, to) in [("middle", 10.0, 20.0), ("last", 20.0, 30.0)] {
        let keys: Vec<&str> = g[w]
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        assert_eq!(keys, ["from", "to", "sup", "allowance"], "{w}");
        assert_eq!(g[w]["from"], from, "{w}");
        assert_eq!(g[w]["to"], to, "{w}");
        assert!(g[w]["sup"].as_f64().unwrap() > 0.0, "{w}");
        assert!(g[w]["allowance"].as_f64().unwrap() > 0.0, "{w}");
    }
    assert_eq!(g["verdict"], "decays");
    assert_eq!(g["flagged"], false);
    assert_eq!(g["fails"], false);
    assert!(g["first_exceedance"].is_null());
    assert_eq!(g["tolerance"]["relative"], 1e-3);
    assert_eq!(g["tolerance"]["absolute"], 1e-9);
    let b = &v["bound"];
    let f = |k: &str| b[k].as_f64().unwrap();
    let b0 = f("kappa") * f("history") + f("gamma") * f("residual_sup");
    let initial = g["initial_bound"].as_f64().unwrap();
    assert!(
        initial >= b0 && initial <= b0 * (1.0 + 1e-12),
        "{initial} vs {b0}"
    );
    // The largest deviation of the run stays below b(0), as the bound's holding implies.
    let peak = v["max_deviation"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .fold(0.0, f64::max);
    assert!(peak < initial);
    let lines: Vec<&str> = text.lines().filter(|l| l.contains("growth")).collect();
    assert_eq!(lines.len(), 1, "{text}");
    assert!(
        lines[0].starts_with("no growth: the deviation decays over the last third"),
        "{}",
        lines[0]
    );
    let (s_l, s_m) = (
        g["last"]["sup"].as_f64().unwrap(),
        g["middle"]["sup"].as_f64().unwrap(),
    );
    let shown_l = printed_after(lines[0], "sup over [20, 30] s = ");
    let shown_m = printed_after(lines[0], "sup over [10, 20) s = ");
    assert!((shown_l / s_l - 1.0).abs() < 5e-3 && (shown_m / s_m - 1.0).abs() < 5e-3);
}

/// `check` and `sweep` judge growth as `simulate` does. Where the bound (5) does not apply (a
/// quadratic on one layer, [`a_quadratic_disturbance_on_one_layer_grows_linearly_and_fails_simulate`])
/// every instance fails its `growth` check, type `growth`, with the numbers; `sweep` exits 1
/// naming the sizes. Under a bound that holds (the residual ramp) the check passes, flagged,
/// and says so.
#[test]
fn check_and_sweep_fail_a_growing_run_and_flag_a_bounded_one() {
    let quadratic = "disturbance.0.polynomial=[[0.05, -0.02], [0.0, 0.0], [0.001, 0.0]]";
    let path = "examples/path-one-layer.toml";
    let (out, _) = crate::util::cli::run(
        &[
            "check", path, "--agents", "3..=4", "--set", quadratic, "--json",
        ],
        1,
    );
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for inst in v["instances"].as_array().unwrap() {
        let growth = &inst["checks"][4];
        assert_eq!(growth["check"], "growth");
        assert_eq!(growth["status"], "failed", "{growth}");
        assert_eq!(growth["type"], "growth");
        let message = growth["message"].as_str().unwrap();
        assert!(
            message.starts_with("GROWTH: the deviation grows over the last third")
                && message.contains("sup over [40, 60] s")
                && message.contains("so this is a failure"),
            "{message}"
        );
        assert_eq!(inst["run"]["growth"]["verdict"], "grows");
    }
    let (text, _) =
        crate::util::cli::run(&["sweep", path, "--agents", "3..=4", "--set", quadratic], 1);
    assert!(
        text.contains("GROWTH flagged in 2 of 2 simulations (agents 3, 4), failing 2"),
        "{text}"
    );
    let (_dir, spec) = no_layer_spec();
    let ramp = r#"disturbance.0.residual=["0.001*t", "0.0"]"#;
    let (out, _) = crate::util::cli::run(
        &["check", &spec, "--agents", "20", "--set", ramp, "--json"],
        0,
    );
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let growth = &v["instances"][0]["checks"][4];
    assert_eq!(growth["status"], "passed", "{growth}");
    assert_eq!(growth["flagged"], true, "{growth}");
    let message = growth["message"].as_str().unwrap();
    assert!(
        message.starts_with("GROWTH: the deviation grows")
            && message.contains("flagged, not a failure"),
        "{message}"
    );
    let (text, _) = crate::util::cli::run(&["check", &spec, "--agents", "20", "--set", ramp], 0);
    assert!(
        text.contains("FLAGGED 20 agents: growth: GROWTH: the deviation grows"),
        "{text}"
    );
    let (text, _) = crate::util::cli::run(&["sweep", &spec, "--agents", "20", "--set", ramp], 0);
    assert!(
        text.contains("GROWTH flagged in 1 of 1 simulations (agents 20), failing none"),
        "{text}"
    );
}
