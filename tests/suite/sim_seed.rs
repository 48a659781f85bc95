//! The seed run (Section 5 of the paper) through the simulator: accuracy against a
//! high-accuracy reference, the bound (5), ramp rejection, the sweep across N, the unicycle
//! against the hand-position model, and the theory's predictions about layers and C3.

use scalecert::sim::{sweep, SimOptions, Simulation};

use crate::util::certified;
use crate::util::examples::{seed_simulations, simulate_at, SEED_RTOL};

/// Compares the per-circle maxima of `sim` with those of the tighter `reference` (rtol 1e-12,
/// whose error is about 1e-4 of the tested run's). Every circle: within the two runs'
/// allowances, each an upper bound of its run's error. A circle whose maximum is above
/// 1000 atol (atol = rtol 1e-3): also to 1e-5 relative. There the step control's
/// rtol |y| + atol is the relative part to 0.1%, so the error is rtol times the contraction's
/// gain kappa ~ 5 (times the few dozen steps whose errors are not yet damped): ~1e-6 at
/// most, 1e-8 measured. Below 1000 atol the absolute tolerance governs and nothing relative
/// is promised. Returns how many circles were checked (to 1e-5 and within the allowances,
/// within the allowances only).
fn per_circle_maxima_agree(sim: &Simulation, reference: &Simulation) -> (usize, usize) {
    let a = sim.max_deviation_per_circle.as_ref().expect("circles");
    let b = reference
        .max_deviation_per_circle
        .as_ref()
        .expect("circles");
    assert_eq!(a.len(), b.len());
    let allowance = sim.max_allowance.expect("certified: an allowance");
    let ref_allowance = reference.max_allowance.expect("certified: an allowance");
    let atol = 1e-3 * SEED_RTOL;
    let (mut resolved, mut within) = (0, 0);
    for c in 0..a.len() {
        assert!(
            (a[c] - b[c]).abs() <= allowance + ref_allowance,
            "circle {}: {} vs reference {}, allowances {allowance:e} + {ref_allowance:e}",
            c + 1,
            a[c],
            b[c]
        );
        if b[c] > 1e3 * atol {
            let rel = (a[c] - b[c]).abs() / b[c];
            assert!(
                rel < 1e-5,
                "circle {}: {} vs reference {} (rel {rel:e})",
                c + 1,
                a[c],
                b[c]
            );
            resolved += 1;
        } else {
            within += 1;
        }
    }
    (resolved, within)
}

/// Formations of 1, 2, 3, 5 and 7 circles (not only the seed's 10) against the same model at a
/// 10^4 times tighter tolerance, over a 30 s horizon (the disturbance's peak and most of its
/// decay): every circle's maximum agrees, as argued in [`per_circle_maxima_agree`].
#[test]
fn formations_of_other_sizes_match_a_tighter_reference() {
    let mut total = 0;
    for circles in [1, 2, 3, 5, 7] {
        let k = format!("topology.circles={circles}");
        let (spec, net, cert) = certified("examples/seed.toml", &[&k, "simulation.horizon=30"]);
        assert!(cert.certified(), "{circles} circles");
        let sim = simulate_at(&spec, &net, &cert, SEED_RTOL);
        let reference = simulate_at(&spec, &net, &cert, 1e-12);
        let (resolved, within) = per_circle_maxima_agree(&sim, &reference);
        assert_eq!(resolved + within, circles, "every circle compared");
        assert!(
            resolved >= 1,
            "{circles} circles: the disturbed circle is resolved"
        );
        total += circles;
    }
    assert_eq!(total, 18, "circles compared over the five formations");
}

#[test]
fn seed_run_matches_a_tighter_reference_and_keeps_the_bound() {
    let (sim, reference) = seed_simulations();
    let a = sim.max_deviation_per_circle.as_ref().unwrap();
    assert_eq!(a.len(), 10);
    // Circles 1-5 (maxima 0.056 m down to 1.2e-7 m) are above 1000 atol = 1e-8 m.
    let checked = per_circle_maxima_agree(sim, reference);
    assert_eq!(
        checked,
        (5, 5),
        "circles checked (to 1e-5, within the allowances)"
    );
    // The disturbed robot's peak is near 0.06 m (the seed's Fig. 4, read off the published
    // plot to about 10%), the ramp is rejected.
    let peak = sim.max_deviation.iter().fold(0.0_f64, |m, &x| m.max(x));
    assert!(peak > 0.05 && peak < 0.066, "peak {peak}");
    assert!(
        sim.final_deviation < 1e-6,
        "final deviation {}",
        sim.final_deviation
    );
    let bound = sim.eq5.as_ref().expect("bound applies");
    assert!(bound.holds, "bound violated: {:?}", bound.worst);
    assert!(bound.tightness > 0.0 && bound.tightness <= 1.0);
    // Fig. 3's shape: the maxima decrease away from the disturbed circle.
    for c in 1..10 {
        assert!(
            a[c] <= a[c - 1] * (1.0 + 1e-3),
            "circle {} above circle {}",
            c + 1,
            c
        );
    }
}

#[test]
fn every_printed_deviation_of_the_seed_is_right_to_one_percent_or_marked_below_resolution() {
    // Today's main prints final_deviation 1.52e-10 m for a true 6.61e-12 m: the tail is below
    // what the tolerances resolve, and nothing said so.
    let (sim, reference) = seed_simulations();
    let a_final = sim.final_allowance.expect("certified: an allowance");
    let a_max = sim.max_allowance.expect("certified: an allowance");
    let ref_final = reference.final_allowance.unwrap();
    let ref_max = reference.max_allowance.unwrap();
    // The allowance is an honest error bar: the tighter run lies within the two runs'
    // allowances, at the horizon and for every agent's sup.
    let (d, d_ref) = (sim.final_deviation, reference.final_deviation);
    assert!(
        (d - d_ref).abs() <= a_final + ref_final,
        "final {d:e} vs reference {d_ref:e}: allowance {a_final:e} + {ref_final:e}"
    );
    for (i, (x, x_ref)) in sim
        .max_deviation
        .iter()
        .zip(&reference.max_deviation)
        .enumerate()
    {
        assert!(
            (x - x_ref).abs() <= a_max + ref_max,
            "agent {i}: {x:e} vs reference {x_ref:e}, allowance {a_max:e} + {ref_max:e}"
        );
        // A value the output prints as a number (allowance <= 1% of it) is right to 1%.
        if a_max <= 0.01 * x {
            assert!(
                (x - x_ref).abs() <= 0.01 * x_ref,
                "agent {i}: {x:e} vs {x_ref:e}"
            );
        }
    }
    // The reference agrees with the independent value quoted in the issue, 6.61e-12 m, within
    // its own allowance (measured: 6.60e-12 +- 1.5e-12; the allowance is pessimistic, so the
    // rtol 1e-12 run does not resolve it to 1% by its own account).
    assert!(
        (d_ref - 6.61e-12).abs() <= 0.005e-12 + ref_final,
        "{d_ref:e}"
    );
    // The rtol 1e-8 run prints its final deviation either right to 1% or as "< r" with
    // r >= the true value.
    let text = sim.render();
    if a_final <= 0.01 * d {
        assert!((d - d_ref).abs() <= 0.01 * d_ref, "{d:e} vs {d_ref:e}");
    } else {
        let printed = text
            .split("at the horizon < ")
            .nth(1)
            .unwrap_or_else(|| panic!("not marked below resolution:\n{text}"));
        let r: f64 = printed.split_whitespace().next().unwrap().parse().unwrap();
        assert!(r >= d_ref, "< {r} does not cover {d_ref:e}\n{text}");
        assert!(text.contains("below the integrator's resolution"), "{text}");
    }
    let json = sim.to_json();
    assert_eq!(
        json["final_deviation_resolution"],
        serde_json::json!(a_final)
    );
    assert_eq!(
        json["final_deviation_resolved"],
        serde_json::json!(a_final <= 0.01 * d)
    );
}

#[test]
fn seed_sweep_over_ten_circles_is_not_amplified() {
    let (spec, _, cert) = certified("examples/seed.toml", &[]);
    let ks: Vec<usize> = (1..=10).collect();
    let s = sweep(&spec, &cert, &ks, &SimOptions::from_spec(&spec), &|| {}).expect("sweep runs");
    assert_eq!(s.per_circle_max.len(), 10);
    assert!(!s.amplified, "{:?}", s.per_circle_max);
    assert!(s.bound_holds);
}

#[test]
fn unicycle_and_hand_position_models_agree() {
    let (spec, net, cert) = certified("examples/seed.toml", &["topology.circles=3"]);
    let hand = simulate_at(&spec, &net, &cert, 1e-10);
    let (uspec, unet, ucert) = certified(
        "examples/seed.toml",
        &[
            "topology.circles=3",
            "agent.model=\"unicycle\"",
            "agent.hand_offset=0.1",
        ],
    );
    let uni = simulate_at(&uspec, &unet, &ucert, 1e-10);
    for (i, (a, b)) in hand
        .max_deviation
        .iter()
        .zip(&uni.max_deviation)
        .enumerate()
    {
        assert!((a - b).abs() < 1e-7, "agent {i}: hand {a} vs unicycle {b}");
    }
}

#[test]
fn two_layers_do_not_reject_a_quadratic_disturbance_three_do() {
    // The seed's protocol with dbar_2 = (0.001, 0.002): q = 2 leaves a growing deviation.
    let quad = "disturbance.0.polynomial=[[0.07, 0.06], [0.02, -0.04], [0.001, 0.002]]";
    let (spec, net, cert) = certified("examples/seed.toml", &["topology.circles=2", quad]);
    let sim = simulate_at(&spec, &net, &cert, 1e-8);
    assert!(
        sim.eq5.is_err(),
        "(5) must not apply to a degree-2 disturbance with q = 2"
    );
    assert!(
        sim.final_deviation > 1e-3,
        "q = 2 should not reject t^2: {}",
        sim.final_deviation
    );
    // Three layers (examples/three-layers.toml carries the same quadratic term).
    let (spec, net, cert) = certified("examples/three-layers.toml", &["topology.circles=2"]);
    let sim = simulate_at(&spec, &net, &cert, 1e-8);
    assert!(
        sim.final_deviation < 1e-5,
        "q = 3 rejects t^2: {}",
        sim.final_deviation
    );
    assert!(sim.eq5.as_ref().is_ok_and(|b| b.holds));
}

#[test]
fn delayed_gains_far_past_c3_destabilise_the_formation() {
    // Delayed gains x 40: C3 fails badly; the delayed loop becomes unstable and the deviation
    // does not decay (the saturating tanh coupling keeps it stable up to about x 20).
    let (spec, net, cert) = certified(
        "examples/seed.toml",
        &[
            "topology.circles=3",
            "protocol.delayed_gains=[12.84, 17.44, 8.52]",
            "simulation.horizon=40",
        ],
    );
    assert!(!cert.certified());
    let sim = simulate_at(&spec, &net, &cert, 1e-8);
    let peak = sim.max_deviation.iter().fold(0.0_f64, |m, &x| m.max(x));
    assert!(
        sim.final_deviation > 0.5 * peak,
        "deviation should not decay: final {} peak {peak}",
        sim.final_deviation
    );
    assert!(
        peak > 1.0,
        "the disturbance is amplified far beyond its size: peak {peak}"
    );
    // ... and the sweep flags it: not certified, so the bound cannot hold.
    let ks = [1usize, 2, 3];
    let s = sweep(&spec, &cert, &ks, &SimOptions::from_spec(&spec), &|| {}).expect("sweep runs");
    assert!(!s.bound_holds);
}

#[test]
fn an_initial_offset_decays_below_the_bound_with_its_history_term() {
    // No disturbance (examples/grid.toml has none); agent 5 starts 0.1 m off its place. The
    // bound (5) is then kappa e^{-lambda_hat t} * 0.1: its history term must be |offset|_2.
    let (spec, net, cert) = certified(
        "examples/grid.toml",
        &[
            "topology.rows=4",
            "topology.cols=4",
            "simulation.offsets=[{ agent = 5, value = [0.1, 0.0] }]",
        ],
    );
    let sim = simulate_at(&spec, &net, &cert, 1e-8);
    let b = sim.eq5.as_ref().expect("bound applies");
    assert!(
        b.terms.history >= 0.1 && b.terms.history <= 0.1 * (1.0 + 1e-15),
        "{}",
        b.terms.history
    );
    assert!(b.terms.residual.abs() < 1e-300);
    assert!(b.holds && b.tightness > 0.0 && b.tightness <= 1.0);
    // At t = 0 the deviation is the offset itself.
    assert!(
        sim.max_deviation[5] >= 0.1 - 1e-12,
        "{}",
        sim.max_deviation[5]
    );
    assert!(sim.final_deviation < 1e-6 * 0.1, "{}", sim.final_deviation);
}
