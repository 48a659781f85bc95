//! Agent dynamics: states x1..xn, parameters, environments, and their ranges.

use super::{config, strategy};
use crate::expr::{
    parse, parse_in, Expr, ParamValue, ParseError, RangeError, Scope, Tolerance, Var,
};
use crate::interval::Interval;
use proptest::prelude::*;

const R: Interval = Interval::ENTIRE;

/// The parameter names of the tests.
const NAMES: [&str; 2] = ["mu", "c"];

/// The scope of dynamics in `states` states with t and the parameters [`NAMES`].
fn scope(states: usize) -> Scope<'static> {
    Scope {
        vars: &[Var::T],
        states,
        params: &NAMES,
    }
}

/// Parses dynamics in two states; panics on error (test sources are valid).
fn dyn2(src: &str) -> Expr {
    parse_in(src, &scope(2)).unwrap_or_else(|e| panic!("parse `{src}`: {e}"))
}

fn err(src: &str, scope: &Scope<'_>) -> ParseError {
    match parse_in(src, scope) {
        Ok(e) => panic!("`{src}` parsed as {e}"),
        Err(e) => e,
    }
}

/// mu = `mu`, an exact double.
fn bind_mu(e: &Expr, mu: f64) -> Expr {
    e.bind_params(&[ParamValue::exact(mu)])
}

/// The environment (x, t, x1, x2) with x and t at 0.
fn env2(x1: f64, x2: f64) -> [f64; 4] {
    [0.0, 0.0, x1, x2]
}

#[test]
fn slots_place_x_t_and_the_states() {
    assert_eq!(Var::X.slot(), Some(0));
    assert_eq!(Var::T.slot(), Some(1));
    assert_eq!(Var::State(0).slot(), Some(2));
    assert_eq!(Var::State(255).slot(), Some(257));
    assert_eq!(Var::Param(0).slot(), None);
    assert_eq!(Var::State(0).to_string(), "x1");
    assert_eq!(Var::State(9).to_string(), "x10");
}

#[test]
fn dynamics_parse_and_evaluate_by_slot() {
    let e = dyn2("x2");
    assert_eq!(e.eval_env(&env2(3.0, -5.0)), -5.0);
    // mu (1 - x1^2) x2 - x1 at mu = 1.5, x1 = 0.5, x2 = 2: 1.5 * 0.75 * 2 - 0.5 = 1.75, every
    // operation exact.
    let f2 = bind_mu(&dyn2("mu*(1 - x1^2)*x2 - x1"), 1.5);
    assert_eq!(f2.eval_env(&env2(0.5, 2.0)), 1.75);
    assert_eq!(f2.compile().eval_env(&env2(0.5, 2.0)), 1.75);
    // -c x1 + t, with t at slot 1.
    let e = dyn2("-c*x1 + t").bind_params(&[ParamValue::exact(0.0), ParamValue::exact(2.0)]);
    assert_eq!(e.eval_env(&[9.0, 1.0, 3.0, 0.0]), -5.0);
    assert_eq!(e.to_string(), "-2*x1 + t");
}

#[test]
fn params_lists_the_parameters_used() {
    let e = dyn2("c*x1 + c^2");
    assert_eq!(e.params().into_iter().collect::<Vec<_>>(), vec![1]);
    let e = dyn2("mu*x2 - c");
    assert_eq!(e.params().into_iter().collect::<Vec<_>>(), vec![0, 1]);
    assert!(dyn2("x1*t").params().is_empty());
    assert!(e.depends_on(Var::Param(1)) && !e.depends_on(Var::State(0)));
}

#[test]
fn unbound_parameters_and_missing_slots_are_nan_or_errors() {
    let e = dyn2("mu*x1");
    assert!(e.eval_env(&env2(1.0, 1.0)).is_nan());
    assert!(e.compile().eval_env(&env2(1.0, 1.0)).is_nan());
    let err = e
        .eval_interval_env(&[Interval::ONE; 4])
        .expect_err("unbound");
    assert_eq!(err.message, "parameter <param 0> is not bound to a number");
    assert_eq!(e.to_string(), "<param 0>*x1");
    assert!(parse_in(&e.to_string(), &scope(2)).is_err());
    // x2 at slot 3 of a three-entry environment.
    let e = dyn2("x2 + 1");
    assert!(e.eval_env(&[0.0, 0.0, 1.0]).is_nan());
    assert!(e.compile().eval_env(&[]).is_nan());
    let err = e.eval_interval_env(&[Interval::ONE; 3]).expect_err("short");
    assert_eq!(
        err.message,
        "variable x2 has no value (the box has 3 sides)"
    );
    // The range search reports both before subdividing.
    match dyn2("mu*x1").tight_range_env(
        &[Interval::ZERO, Interval::ZERO, R, R],
        Tolerance::default(),
    ) {
        Err(RangeError::Undefined { at, message }) => {
            assert_eq!(message, "parameter <param 0> is not bound to a number");
            assert_eq!(at, vec![0.0; 4]);
        }
        other => panic!("{other:?}"),
    }
    match e.prove_defined_env(&[Interval::ZERO; 3], 100) {
        Err(RangeError::Undefined { message, .. }) => {
            assert_eq!(message, "variable x2 has no value (the box has 3 sides)");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn decimal_parameters_keep_their_side_and_print_back() {
    let just_below = |v: f64| Interval::new(v.next_down(), v);
    let just_above = |v: f64| Interval::new(v, v.next_up());
    let bind = |src: &str, p: ParamValue| dyn2(src).bind_params(&[p]);
    // 1/10 lies below the double 0.1, 3/10 above the double 0.3.
    let cases = [
        (0.1, just_below(0.1), "0.1*x1"),
        (0.3, just_above(0.3), "0.3*x1"),
        (-0.3, -just_above(0.3), "-0.3*x1"),
        // The double 1.7 is 1.69999999999999995559...: 17/10 lies above it. Below it, the
        // shortest decimal that still rounds to it has 17 digits.
        (1.7, just_above(1.7), "1.7*x1"),
        (1.7, just_below(1.7), "1.6999999999999999*x1"),
    ];
    for (value, enclosure, want) in cases {
        let e = bind("mu*x1", ParamValue { value, enclosure });
        assert_eq!(e.to_string(), want);
        assert_eq!(parse_in(want, &scope(2)), Ok(e.clone()), "{want}");
        let at_one = e.eval_interval_env(&[Interval::ZERO, Interval::ZERO, Interval::ONE]);
        assert_eq!(at_one, Ok(enclosure), "{want}");
        assert_eq!(e.eval_env(&[0.0, 0.0, 1.0]), value);
    }
    // A double with both neighbours as candidates: each side gets its own decimal, strictly
    // beside the double, and the printed form parses back to the same enclosure.
    let third = 1.0 / 3.0;
    for enclosure in [just_below(third), just_above(third)] {
        let e = bind(
            "mu",
            ParamValue {
                value: third,
                enclosure,
            },
        );
        let back = parse(&e.to_string(), &[]).expect("a decimal");
        assert_eq!(back, e);
        assert_eq!(back.eval_interval(R, R), Ok(enclosure), "{e}");
    }
    // Exact values are numbers; a value beyond one ulp prints as an interval, which does not
    // parse (no decimal denotes it), and is still enclosed.
    assert_eq!(bind("mu", ParamValue::exact(0.5)).to_string(), "0.5");
    let big = 2f64.powi(60);
    let wide = Interval::new(big.next_down(), big.next_up());
    let e = bind(
        "mu",
        ParamValue {
            value: big,
            enclosure: wide,
        },
    );
    assert!(parse(&e.to_string(), &[]).is_err(), "{e}");
    assert_eq!(e.eval_interval(R, R), Ok(wide));
}

#[test]
fn derivatives_along_states_are_the_van_der_pol_partials() {
    // f2 = mu (1 - x1^2) x2 - x1: d/dx1 = -2 mu x1 x2 - 1, d/dx2 = mu (1 - x1^2). At dyadic
    // points every operation of both sides is exact, so the values agree exactly.
    let f2 = dyn2("mu*(1 - x1^2)*x2 - x1");
    let mu = 1.5;
    let (d1, d2) = (
        bind_mu(&f2.derivative(Var::State(0)), mu),
        bind_mu(&f2.derivative(Var::State(1)), mu),
    );
    for (x1, x2) in [(0.5, -1.25), (-2.0, 3.0), (0.75, 0.125), (0.0, 7.0)] {
        assert_eq!(
            d1.eval_env(&env2(x1, x2)),
            -2.0 * mu * x1 * x2 - 1.0,
            "d/dx1 at ({x1}, {x2})"
        );
        assert_eq!(
            d2.eval_env(&env2(x1, x2)),
            mu * (1.0 - x1 * x1),
            "d/dx2 at ({x1}, {x2})"
        );
    }
    // d/dmu = (1 - x1^2) x2, and f2 has no x3 or x.
    let dmu = f2.derivative(Var::Param(0));
    assert_eq!(dmu.eval_env(&env2(0.5, 2.0)), 1.5);
    assert_eq!(f2.derivative(Var::X).as_number(), Some(0.0));
    assert_eq!(f2.derivative(Var::State(2)).as_number(), Some(0.0));
}

/// Dynamics covering the rules in three states, with ranges inside their domains.
const SMOOTH: [&str; 6] = [
    "x2",
    "mu*(1 - x1^2)*x2 - x1",
    "-c*x1 + sin(x2*x3)",
    "exp(0.3*x1)*log(1 + x3^2) - x2/(2 + cos(t))",
    "tanh(mu*x1 - x2)*atan(x3)",
    "sqrt(1 + x1^2*x2^2) + x3^3",
];

proptest! {
    #![proptest_config(config(200))]

    /// Central differences along each state, as the x and t test argues: h = 1e-4 and
    /// |states| <= 1.4 keep |f'''| below ~200, so the error is below 1e-6; tolerance 1e-5
    /// relative to 1 + |f'|.
    #[test]
    fn state_derivatives_match_central_differences(
        k in 0usize..SMOOTH.len(), x in prop::collection::vec(-1.4..1.4f64, 3), t in -1.4..1.4f64,
        mu in 0.5..2.0f64, c in -2.0..2.0f64
    ) {
        let e = parse_in(SMOOTH[k], &scope(3)).expect("valid")
            .bind_params(&[ParamValue::exact(mu), ParamValue::exact(c)]);
        let env = [0.0, t, x[0], x[1], x[2]];
        let h = 1e-4;
        for s in 0..3u8 {
            let i = usize::from(s) + 2;
            let (mut up, mut down) = (env, env);
            up[i] += h;
            down[i] -= h;
            let fd = (e.eval_env(&up) - e.eval_env(&down)) / (2.0 * h);
            let d = e.derivative(Var::State(s)).eval_env(&env);
            prop_assert!((d - fd).abs() <= 1e-5 * (1.0 + d.abs()), "d/dx{} {} at {env:?}: {d} vs {fd}", s + 1, SMOOTH[k]);
        }
    }

    /// Printed with its parameter names, a random dynamics expression parses back to the
    /// same tree.
    #[test]
    fn dynamics_print_and_parse_back(e in strategy::dynamics(3, 2)) {
        let text = e.display_in(&NAMES).to_string();
        let back = parse_in(&text, &scope(3)).map_err(|err| TestCaseError::fail(format!("{text}: {err}")))?;
        prop_assert_eq!(&back, &e, "{}", text);
    }

    /// Bound to decimals on either side of their doubles, it still prints and parses back.
    #[test]
    fn bound_dynamics_print_and_parse_back(e in strategy::dynamics(3, 2), v in -10.0..10.0f64, above in prop::bool::ANY) {
        let enclosure = if above { Interval::new(v, v.next_up()) } else { Interval::new(v.next_down(), v) };
        let b = e.bind_params(&[ParamValue { value: v, enclosure }, ParamValue::exact(0.25)]);
        let text = b.to_string();
        let back = parse_in(&text, &scope(3)).map_err(|err| TestCaseError::fail(format!("{text}: {err}")))?;
        prop_assert_eq!(&back, &b, "{}", text);
    }

    /// The compiled program and the tree walk agree bit for bit in any environment.
    #[test]
    fn compiled_env_matches_eval_env_bit_for_bit(e in strategy::dynamics(3, 2), env in prop::collection::vec(-10.0..10.0f64, 5), mu in -3.0..3.0f64) {
        let b = e.bind_params(&[ParamValue::exact(mu), ParamValue::exact(0.5)]);
        for e in [b.derivative(Var::State(0)), b.derivative(Var::State(2)), b, e] {
            let (a, c) = (e.eval_env(&env), e.compile().eval_env(&env));
            prop_assert!(a.to_bits() == c.to_bits() || (a.is_nan() && c.is_nan()), "{e}: {a} vs {c}");
        }
    }

    /// The f64 value at a point of a random box lies in the interval value over the box.
    #[test]
    fn env_enclosures_hold_point_values(
        e in strategy::dynamics(3, 2), centre in prop::collection::vec(-4.0..4.0f64, 4),
        width in prop::collection::vec(0.0..2.0f64, 4), at in prop::collection::vec(0.0..1.0f64, 4),
        mu in -3.0..3.0f64, above in prop::bool::ANY
    ) {
        let enclosure = if above { Interval::new(mu, mu.next_up()) } else { Interval::new(mu.next_down(), mu) };
        let b = e.bind_params(&[ParamValue { value: mu, enclosure }, ParamValue::exact(-1.5)]);
        let sides: Vec<Interval> = centre.iter().zip(&width).map(|(c, w)| Interval::new(c - w, c + w)).collect();
        let point: Vec<f64> = sides.iter().zip(&at).map(|(s, a)| (s.lo() + a * (s.hi() - s.lo())).clamp(s.lo(), s.hi())).collect();
        // (x, t, x1, x2, x3): x unused at 0.
        let boxed = [&[Interval::ZERO][..], &sides].concat();
        let env = [&[0.0][..], &point].concat();
        for e in [b.derivative(Var::State(1)), b] {
            let v = e.eval_env(&env);
            if let (Ok(enc), true) = (e.eval_interval_env(&boxed), v.is_finite()) {
                prop_assert!(enc.contains(v), "{e} at {env:?} = {v:e} outside {enc}");
            }
        }
    }
}

/// The Van der Pol box x1 in [-2, 2], x2 in [-3, 3] (x and t unused at 0).
fn vdp_box() -> [Interval; 4] {
    [
        Interval::ZERO,
        Interval::ZERO,
        Interval::symmetric(2.0),
        Interval::symmetric(3.0),
    ]
}

/// `enc` holds [lo, hi] and exceeds it by at most 1e-9 (the default tolerance is 1e-12
/// absolute or 1e-10 relative); lo and hi are exact doubles here.
fn assert_tight(enc: Interval, lo: f64, hi: f64, what: &str) {
    assert!(
        enc.lo() <= lo && enc.lo() >= lo - 1e-9,
        "{what}: {enc} vs [{lo}, {hi}]"
    );
    assert!(
        enc.hi() >= hi && enc.hi() <= hi + 1e-9,
        "{what}: {enc} vs [{lo}, {hi}]"
    );
}

#[test]
fn van_der_pol_jacobian_entries_over_a_box() {
    let f2 = dyn2("mu*(1 - x1^2)*x2 - x1");
    // d f2/d x1 = -3 x1 x2 - 1 at mu = 1.5; x1 x2 takes [-6, 6] on the box (at the corners),
    // so the range is [-19, 17].
    let d1 = bind_mu(&f2.derivative(Var::State(0)), 1.5);
    let r = d1
        .tight_range_env(&vdp_box(), Tolerance::default())
        .expect("defined");
    assert_tight(r.enclosure, -19.0, 17.0, "d f2/d x1");
    assert_eq!(r.tight, (true, true));
    // d f2/d x2 = 1.5 (1 - x1^2): [1.5 (1 - 4), 1.5] = [-4.5, 1.5], the top at x1 = 0.
    let d2 = bind_mu(&f2.derivative(Var::State(1)), 1.5);
    let r = d2
        .tight_range_env(&vdp_box(), Tolerance::default())
        .expect("defined");
    assert_tight(r.enclosure, -4.5, 1.5, "d f2/d x2");
    // f2 itself: 1.5 (1 - x1^2) x2 - x1 on the box. At |x1| = 2 it is -4.5 x2 - x1, whose
    // extremes over x2 = -+3 are 13.5 - x1 and -13.5 - x1: the range is [-15.5, 15.5]
    // (x1 = 2, x2 = 3 and x1 = -2, x2 = -3); inside, |1.5 (1 - x1^2) x2| <= 4.5 * 3 with
    // equality only at |x1| = 2, so the corners are the extremes.
    let r = bind_mu(&f2, 1.5)
        .tight_range_env(&vdp_box(), Tolerance::default())
        .expect("defined");
    assert_tight(r.enclosure, -15.5, 15.5, "f2");
}

#[test]
fn a_decimal_parameter_is_enclosed_as_the_decimal() {
    // d f2/d x1 at mu = 1/10 (not a double): -0.2 x1 x2 - 1 over the box is [-2.2, 0.2] in
    // real numbers. The enclosure must hold that real interval: its lower end is a double
    // <= -2.2, so <= -2.2f64 (= -2.20000000000000017..., the largest double below -2.2), and
    // its upper end >= 0.2f64 (= 0.20000000000000001..., the smallest double above 0.2).
    let f2 = dyn2("mu*(1 - x1^2)*x2 - x1");
    let tenth = ParamValue {
        value: 0.1,
        enclosure: Interval::new(0.1f64.next_down(), 0.1),
    };
    let d1 = f2.derivative(Var::State(0)).bind_params(&[tenth]);
    let r = d1
        .tight_range_env(&vdp_box(), Tolerance::default())
        .expect("defined");
    let (lo, hi) = (r.enclosure.lo(), r.enclosure.hi());
    assert!((-2.2 - 1e-9..=-2.2).contains(&lo), "{}", r.enclosure);
    assert!((0.2..=0.2 + 1e-9).contains(&hi), "{}", r.enclosure);
}

#[test]
fn an_entry_unbounded_over_the_plane_is_infinite() {
    // d(x1 x2)/d x1 = x2 over R^2: no bound either way.
    let d = dyn2("x1*x2").derivative(Var::State(0));
    let r = d
        .tight_range_env(
            &[Interval::ZERO, Interval::ZERO, R, R],
            Tolerance::default(),
        )
        .expect("defined");
    assert_eq!(
        (r.enclosure.lo(), r.enclosure.hi()),
        (f64::NEG_INFINITY, f64::INFINITY)
    );
    // A saturating state over R keeps its tails tight: d/dx1 x1/(1 + |x1|) = 1/(1 + |x1|)^2
    // encloses to [0, 1], the tail evaluation running on the state's slot.
    let d = dyn2("x1/(1 + abs(x1)) + x2").derivative(Var::State(0));
    let r = d
        .tight_range_env(
            &[Interval::ZERO, Interval::ZERO, R, R],
            Tolerance::default(),
        )
        .expect("defined");
    assert_tight(r.enclosure, 0.0, 1.0, "saturation slope over R");
}

#[test]
fn naming_errors_in_dynamics() {
    let two = scope(2);
    let e = err("x1 + y", &two);
    assert_eq!((e.offset, e.len), (5, 1));
    assert_eq!(
        e.message,
        "unknown name `y`; expected t, x1, x2, the parameters mu, c, the constant pi or a function call"
    );
    let e = err("x0*2", &two);
    assert_eq!((e.offset, e.len), (0, 2));
    assert_eq!(
        e.message,
        "`x0` is not a state of this model: the dynamics use x1, x2"
    );
    let e = err("x1 - x3", &two);
    assert_eq!((e.offset, e.len), (5, 2));
    assert_eq!(
        e.message,
        "`x3` is not a state of this model: the dynamics use x1, x2"
    );
    let e = err("x02", &scope(5));
    assert_eq!(
        e.message,
        "`x02` is not a state of this model: the dynamics use x1..x5"
    );
    let e = err("-x + x2", &two);
    assert_eq!((e.offset, e.len), (1, 1));
    assert_eq!(
        e.message,
        "variable `x` is not allowed here; allowed variables are t, x1, x2 (the first state is x1)"
    );
    let e = err("mu(x1)", &two);
    assert_eq!(
        e.message,
        "`mu` is not a function; write `mu*(...)` to multiply"
    );
    let e = err("x2(1)", &two);
    assert_eq!(
        e.message,
        "`x2` is not a function; write `x2*(...)` to multiply"
    );
    let no_t = Scope {
        vars: &[],
        states: 1,
        params: &[],
    };
    let e = err("x1*t", &no_t);
    assert_eq!(
        e.message,
        "variable `t` is not allowed here; allowed variables are x1"
    );
    let e = err("k*x1", &no_t);
    assert_eq!(
        e.message,
        "unknown name `k`; expected x1, the constant pi or a function call"
    );
    // Without states, x1 is an unknown name as before.
    let e = err(
        "x1",
        &Scope {
            vars: &[Var::X],
            states: 0,
            params: &[],
        },
    );
    assert_eq!(
        e.message,
        "unknown name `x1`; expected x, the constant pi or a function call"
    );
}
