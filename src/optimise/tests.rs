use super::*;

fn settings(contraction: Contraction, half_width: Option<f64>) -> NelderMead {
    NelderMead {
        step: 0.5,
        half_width,
        x_tolerance: XTolerance::Relative(1e-11),
        f_tolerance: None,
        contraction,
    }
}

/// Both contraction rules find the maximum of a concave quadratic, (1, -2), to the simplex
/// tolerance (1e-11 relative in x; a quadratic's value error is then ~1e-22).
#[test]
fn quadratic_maximum_is_found_by_both_rules() {
    let f = |x: &[f64]| -(x[0] - 1.0).powi(2) - 3.0 * (x[1] + 2.0).powi(2);
    for c in [Contraction::Inside, Contraction::OutsideOrInside] {
        let out = maximise(
            &settings(c, None),
            &f,
            &[4.0, 3.0],
            Budget::Iterations(2000),
        );
        assert_eq!(out.termination, Termination::Converged, "{c:?}");
        assert!(
            (out.x[0] - 1.0).abs() < 1e-9 && (out.x[1] + 2.0).abs() < 1e-9,
            "{c:?}: {:?}",
            out.x
        );
    }
}

/// Rosenbrock's banana (maximised as its negative): optimum (1, 1), a classic test of the
/// contraction and shrink steps.
#[test]
fn rosenbrock_optimum() {
    let f = |x: &[f64]| -(100.0 * (x[1] - x[0] * x[0]).powi(2) + (1.0 - x[0]).powi(2));
    let out = maximise(
        &settings(Contraction::OutsideOrInside, None),
        &f,
        &[-1.2, 1.0],
        Budget::Iterations(5000),
    );
    assert!(
        (out.x[0] - 1.0).abs() < 1e-6 && (out.x[1] - 1.0).abs() < 1e-6,
        "{:?}",
        out.x
    );
}

/// A maximum outside the box ends on the box's face: every point is clamped.
#[test]
fn clamped_to_the_box() {
    let f = |x: &[f64]| x[0] - (x[1] - 0.25).powi(2);
    let out = maximise(
        &settings(Contraction::OutsideOrInside, Some(1.0)),
        &f,
        &[0.9, 0.0],
        Budget::Iterations(2000),
    );
    assert_eq!(out.x[0], 1.0);
    assert!((out.x[1] - 0.25).abs() < 1e-9, "{:?}", out.x);
}

/// The budget is counted as documented and its end is reported, not taken for convergence.
#[test]
fn budget_ends_are_reported() {
    let f = |x: &[f64]| -(x[0] * x[0] + x[1] * x[1]);
    let s = settings(Contraction::Inside, None);
    let out = maximise(&s, &f, &[3.0, 3.0], Budget::Iterations(3));
    assert_eq!(out.termination, Termination::BudgetExhausted);
    let out = maximise(&s, &f, &[3.0, 3.0], Budget::Evaluations(10));
    assert_eq!(out.termination, Termination::BudgetExhausted);
    // 3 start evaluations, then steps of 1 to q + 2 = 4 evaluations until 10 are reached.
    assert!((10..14).contains(&out.evaluations), "{}", out.evaluations);
}

/// A flat objective stops by the value spread when asked to, at once.
#[test]
fn value_spread_stops_a_plateau() {
    let f = |_: &[f64]| 2.0;
    let mut s = settings(Contraction::Inside, None);
    s.x_tolerance = XTolerance::Absolute(1e-6);
    s.f_tolerance = Some(1e-12);
    let out = maximise(&s, &f, &[0.0, 0.0], Budget::Iterations(100));
    assert_eq!(
        (out.termination, out.evaluations),
        (Termination::Converged, 3)
    );
}

#[test]
fn grid_enumerates_first_axis_fastest() {
    let g = Grid {
        points_per_axis: 5,
        dimension: 2,
        half_width: 2.0,
    };
    assert_eq!(g.len(), 25);
    assert_eq!(g.spacing(), 1.0);
    assert_eq!(g.point(0), vec![-2.0, -2.0]);
    assert_eq!(g.point(1), vec![-1.0, -2.0]);
    assert_eq!(g.point(5), vec![-2.0, -1.0]);
    assert_eq!(g.point(24), vec![2.0, 2.0]);
    let empty = Grid {
        points_per_axis: 1,
        dimension: 0,
        half_width: 10.0,
    };
    assert_eq!((empty.len(), empty.point(0)), (1, vec![]));
}

/// The grid's values come in enumeration order whatever the threads, and the ranking is best
/// first with ties in index order (the tie-break every search relies on).
#[test]
fn grid_values_rank_best_first_with_ties_by_index() {
    let g = Grid {
        points_per_axis: 3,
        dimension: 2,
        half_width: 1.0,
    };
    // -(x^2): 0 on the middle column (indices 1, 4, 7), -1 elsewhere.
    let v = g.evaluate(|a| -(a[0] * a[0]));
    assert_eq!(v, vec![-1.0, 0.0, -1.0, -1.0, 0.0, -1.0, -1.0, 0.0, -1.0]);
    assert_eq!(best_first(&v), vec![1, 4, 7, 0, 2, 3, 5, 6, 8]);
}
