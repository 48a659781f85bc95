//! Soundness of the certificate against the independent reference (full Kronecker blocks,
//! vertex enumeration over every component's slope, dense eigen/SVD in f64):
//! the library's upper bounds are never below the exact sups, its lower bounds (used to prune
//! the transform search) never above the exact infs, and "certified" implies a positive true
//! margin. The reference's own error is a few ulps of the block norms (backward-stable
//! eigen/SVD on matrices of norm <= ~1e3), so "safe side" is checked with a slack of
//! 1e-12 * scale and tightness with 1e-9 * scale.

use crate::util::proptest_config;
use crate::util::reference::{Model, P};
use proptest::prelude::*;
use scalecert::bound::Gains;
use scalecert::certify::{evaluate, Mode, Problem};
use scalecert::interval::Interval;
use scalecert::network::AgentClass;
use scalecert::spec::Norm;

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
            prop_assert!(up.c2[k].value <= c2 + 1e-9 * scale, "C2 {} not tight vs {c2}", up.c2[k].value);
            prop_assert!(up.c3[k].value >= c3 - 1e-12 * scale, "C3 {} < exact {c3}", up.c3[k].value);
            prop_assert!(up.c3[k].value <= c3 + 1e-9 * scale, "C3 {} not tight vs {c3}", up.c3[k].value);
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

    #[test]
    fn certified_implies_a_positive_true_margin(c in case()) {
        let (model, problem) = setup(&c);
        let alpha: Vec<Interval> = c.alpha.iter().map(|&a| Interval::point(a)).collect();
        let up = evaluate(&problem, &alpha, Mode::Upper).expect("verified bounds");
        let (sb, su, kappa) = model.constants(&c.alpha, &c.classes);
        if up.margin() > 0.0 {
            prop_assert!(sb - su > 0.0, "reported margin {} but the true margin is {}", up.margin(), sb - su);
        }
        prop_assert!(up.margin() <= (sb - su) + 1e-12 * (1.0 + sb.abs() + su.abs()));
        prop_assert!(up.kappa >= kappa * (1.0 - 1e-12));
    }
}

proptest! {
    #![proptest_config(proptest_config(96))]

    /// The centred-form bounds prune the transform search, so they must hold at every point
    /// of the box: margin and objective (margin, -gamma, lambda_hat) at sampled points never
    /// exceed them.
    #[test]
    fn centred_bounds_hold_over_the_box(
        c in case(),
        w in 0.0f64..0.3,
        u in prop::collection::vec(prop::collection::vec(0.0f64..1.0, 2), 8),
        obj in 0u8..3,
    ) {
        use scalecert::certify::centred_upper;
        use scalecert::spec::Objective;
        let (model, problem) = setup(&c);
        let objective = [Objective::Margin, Objective::Gain, Objective::Rate][obj as usize];
        let bx: Vec<Interval> = c.alpha.iter().map(|&a| Interval::new(a - w, a + w)).collect();
        if let Some((m_up, o_up)) = centred_upper(&problem, &bx, objective) {
            for t in &u {
                let pt: Vec<f64> = c.alpha.iter().zip(t).map(|(&a, &s)| a - w + 2.0 * w * s).collect();
                let (sb, su, kappa) = model.constants(&pt, &c.classes);
                let m = sb - su;
                let tol = 1e-10 * (1.0 + sb.abs() + su.abs());
                prop_assert!(m <= m_up + tol, "margin {m} above centred bound {m_up} at {pt:?}");
                if m > tol {
                    let o = match objective {
                        Objective::Margin => m,
                        Objective::Gain => -kappa / m,
                        Objective::Rate => crate::util::reference::lambda_hat(sb, su, problem.tau_max),
                    };
                    prop_assert!(o <= o_up + 1e-9 * (1.0 + o.abs()), "{objective:?} {o} above centred bound {o_up} at {pt:?}");
                }
            }
        }
    }
}
