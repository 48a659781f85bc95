//! Soundness of the certificate against the independent reference (full Kronecker blocks,
//! vertex enumeration over every component's slope, dense eigen/SVD in f64):
//! the library's upper bounds are never below the exact sups, its lower bounds (used to prune
//! the transform search) never above the exact infs, and "certified" implies a positive true
//! margin. The reference's own error is a few ulps of the block norms (backward-stable
//! eigen/SVD on matrices of norm <= ~1e3), so "safe side" is checked with a slack of
//! 1e-12 * scale and tightness with `TIGHT` * scale.

use crate::util::reference::{Model, P};
use crate::util::{check_cases, proptest_config};
use proptest::prelude::*;
use scalecert::certify::{evaluate, Mode, Problem};
use scalecert::interval::Interval;
use scalecert::jacobian::Gains;
use scalecert::network::AgentClass;
use scalecert::spec::Norm;

/// How far above the exact sup an upper bound may be, relative to the scale: the interval
/// evaluation of a block (q + 1 <= 3 rows, entries <= ~30) loses a few ulps per operation,
/// and the verified mu_2 / ||.||_2 adds its eigenvalue shift (~1e-13 of the norm); 1e-11
/// leaves a factor of ten over that (it was 1e-9).
const TIGHT: f64 = 1e-11;

fn norm_of(p: P) -> Norm {
    match p {
        P::One => Norm::One,
        P::Two => Norm::Two,
        P::Inf => Norm::Inf,
    }
}

#[derive(Debug, Clone)]
struct Case {
    q: usize,
    n: usize,
    leader: Vec<f64>,
    instant: Vec<f64>,
    delayed: Vec<f64>,
    s_lo: f64,
    s_hi: f64,
    alpha: Vec<f64>,
    p: u8,
    classes: Vec<(bool, usize)>,
}

fn case() -> impl Strategy<Value = Case> {
    (1usize..=2, 1usize..=2, 0u8..3).prop_flat_map(|(q, n, p)| {
        let g = move || prop::collection::vec(-2.0f64..2.0, q + 1);
        (
            g(),
            g(),
            g(),
            -0.5f64..0.5,
            0.0f64..1.0,
            prop::collection::vec(-3.0f64..3.0, q),
            prop::collection::vec((any::<bool>(), 0usize..=3), 1..=3),
        )
            .prop_map(
                move |(leader, instant, delayed, s_lo, w, alpha, classes)| Case {
                    q,
                    n,
                    leader,
                    instant,
                    delayed,
                    s_lo,
                    s_hi: s_lo + w,
                    alpha,
                    p,
                    classes,
                },
            )
    })
}

/// Cases near the seed's protocol (q = 2, gains within 5%, delayed gains scaled by up to 1,
/// slopes [0, s] with s <= 0.1, the seed's circle classes, the 2-norm (the seed does not
/// certify in the others), transforms within 0.2 of one that
/// certifies the seed): most have a positive true margin, which the random [`case`]s almost
/// never do (measured: none of 96), so the laws stated for certifying transforms get cases.
fn near_seed_case() -> impl Strategy<Value = Case> {
    let seed_leader = [1.4342, 1.536, 0.4937];
    let seed_delayed = [0.321, 0.436, 0.213];
    (
        1usize..=2,
        Just(1u8),
        prop::collection::vec(0.95f64..1.05, 3),
        0.0f64..1.0,
        0.05f64..0.1,
        prop::collection::vec(-0.2f64..0.2, 2),
    )
        .prop_map(move |(n, p, f, scale, s_hi, da)| Case {
            q: 2,
            n,
            leader: seed_leader.iter().zip(&f).map(|(a, f)| a * f).collect(),
            instant: vec![0.0; 3],
            delayed: seed_delayed.iter().map(|c| c * scale).collect(),
            s_lo: 0.0,
            s_hi,
            alpha: vec![-0.6 + da[0], -1.5 + da[1]],
            p,
            classes: vec![(true, 2), (true, 3)],
        })
}

fn setup(c: &Case) -> (Model, Problem) {
    let p = [P::One, P::Two, P::Inf][c.p as usize];
    let model = Model {
        leader: c.leader.clone(),
        instant: c.instant.clone(),
        delayed: c.delayed.clone(),
        n: c.n,
        s_lo: c.s_lo,
        s_hi: c.s_hi,
        p,
    };
    let problem = Problem {
        gains: Gains::new(c.leader.clone(), c.instant.clone(), c.delayed.clone()),
        norm: norm_of(p),
        slopes: Interval::new(c.s_lo, c.s_hi),
        dimension: c.n,
        classes: c
            .classes
            .iter()
            .map(|&(hears_leader, in_degree)| AgentClass {
                hears_leader,
                in_degree,
            })
            .collect(),
        tau_max: 0.3,
        general: None,
    };
    let _ = c.q;
    (model, problem)
}

proptest! {
    #![proptest_config(proptest_config(96))]

    #[test]
    fn per_class_upper_bounds_are_safe_and_tight(c in case()) {
        let (model, problem) = setup(&c);
        let alpha: Vec<Interval> = c.alpha.iter().map(|&a| Interval::point(a)).collect();
        let up = evaluate(&problem, &alpha, Mode::Upper).expect("verified bounds");
        for (k, &(l, d)) in c.classes.iter().enumerate() {
            let (c2, c3) = model.class(&c.alpha, l, d);
            let scale = 1.0 + c2.abs() + c3.abs();
            prop_assert!(up.c2[k].value >= c2 - 1e-12 * scale, "C2 {} < exact {c2}", up.c2[k].value);
            prop_assert!(up.c2[k].value <= c2 + TIGHT * scale, "C2 {} not tight vs {c2}", up.c2[k].value);
            prop_assert!(up.c3[k].value >= c3 - 1e-12 * scale, "C3 {} < exact {c3}", up.c3[k].value);
            prop_assert!(up.c3[k].value <= c3 + TIGHT * scale, "C3 {} not tight vs {c3}", up.c3[k].value);
        }
    }

    #[test]
    fn box_lower_bounds_never_exceed_any_point_of_the_box(c in case(), w in 0.0f64..0.5, u in prop::collection::vec(0.0f64..1.0, 2)) {
        let (model, problem) = setup(&c);
        let bx: Vec<Interval> = c.alpha.iter().map(|&a| Interval::new(a - w, a + w)).collect();
        let low = evaluate(&problem, &bx, Mode::Lower).expect("lower bounds");
        // A point of the box chosen by `u`.
        let pt: Vec<f64> = c.alpha.iter().zip(&u).map(|(&a, &t)| a - w + 2.0 * w * t).collect();
        for (k, &(l, d)) in c.classes.iter().enumerate() {
            let (c2, c3) = model.class(&pt, l, d);
            let scale = 1.0 + c2.abs() + c3.abs();
            prop_assert!(low.c2[k].value <= c2 + 1e-12 * scale, "C2 lower {} > {c2} at {pt:?}", low.c2[k].value);
            prop_assert!(low.c3[k].value <= c3 + 1e-12 * scale, "C3 lower {} > {c3} at {pt:?}", low.c3[k].value);
        }
    }
}

/// A reported positive margin is a positive true margin, and the reported margin and kappa
/// are on their safe sides. Half the cases are near the seed (most of them certify), so the
/// first law is checked on cases where it says something; the count is asserted.
#[test]
fn certified_implies_a_positive_true_margin() {
    check_cases(
        "certified_implies_a_positive_true_margin",
        96,
        &[
            ("positive margin is true", 30),
            ("safe margin and kappa", 96),
        ],
        prop_oneof![case(), near_seed_case()],
        |tally, c| {
            let (model, problem) = setup(&c);
            let alpha: Vec<Interval> = c.alpha.iter().map(|&a| Interval::point(a)).collect();
            let up = evaluate(&problem, &alpha, Mode::Upper).expect("verified bounds");
            let (sb, su, kappa) = model.constants(&c.alpha, &c.classes);
            if up.margin() > 0.0 {
                prop_assert!(
                    sb - su > 0.0,
                    "reported margin {} but the true margin is {}",
                    up.margin(),
                    sb - su
                );
                tally.checked("positive margin is true");
            } else {
                tally.outside("positive margin is true");
            }
            prop_assert!(up.margin() <= (sb - su) + 1e-12 * (1.0 + sb.abs() + su.abs()));
            prop_assert!(up.kappa >= kappa * (1.0 - 1e-12));
            tally.checked("safe margin and kappa");
            Ok(())
        },
    );
}

/// The centred-form bounds prune the transform search, so they must hold at every point
/// of the box: margin and objective (margin, -gamma, lambda_hat) at sampled points never
/// exceed them. A box where no centred bound exists (`None`: the search falls back to the
/// plain interval bound) checks nothing and is counted; so is a sampled point where the
/// true margin is not positive (no objective there).
#[test]
fn centred_bounds_hold_over_the_box() {
    use scalecert::certify::centred_upper;
    use scalecert::spec::Objective;
    let strategy = (
        prop_oneof![case(), near_seed_case()],
        0.0f64..0.3,
        prop::collection::vec(prop::collection::vec(0.0f64..1.0, 2), 8),
        0u8..3,
    );
    check_cases(
        "centred_bounds_hold_over_the_box",
        96,
        &[("margin bound", 30), ("objective bound", 30)],
        strategy,
        |tally, (c, w, u, obj)| {
            let (model, problem) = setup(&c);
            let objective = [Objective::Margin, Objective::Gain, Objective::Rate][obj as usize];
            let bx: Vec<Interval> = c
                .alpha
                .iter()
                .map(|&a| Interval::new(a - w, a + w))
                .collect();
            let Some((m_up, o_up)) = centred_upper(&problem, &bx, objective) else {
                tally.outside("margin bound");
                tally.outside("objective bound");
                return Ok(());
            };
            tally.checked("margin bound");
            let mut objective_checked = false;
            for t in &u {
                let pt: Vec<f64> = c
                    .alpha
                    .iter()
                    .zip(t)
                    .map(|(&a, &s)| a - w + 2.0 * w * s)
                    .collect();
                let (sb, su, kappa) = model.constants(&pt, &c.classes);
                let m = sb - su;
                let tol = 1e-10 * (1.0 + sb.abs() + su.abs());
                prop_assert!(
                    m <= m_up + tol,
                    "margin {m} above centred bound {m_up} at {pt:?}"
                );
                if m > tol {
                    let o = match objective {
                        Objective::Margin => m,
                        Objective::Gain => -kappa / m,
                        Objective::Rate => {
                            crate::util::reference::lambda_hat(sb, su, problem.tau_max)
                        }
                    };
                    prop_assert!(
                        o <= o_up + 1e-9 * (1.0 + o.abs()),
                        "{objective:?} {o} above centred bound {o_up} at {pt:?}"
                    );
                    objective_checked = true;
                }
            }
            tally.record("objective bound", objective_checked);
            Ok(())
        },
    );
}
