//! Valid specs parse to the values written in them, defaults fill the rest, and overrides
//! replace single fields.

use crate::util::proptest_config;
use proptest::prelude::*;
use scalecert::interval::Interval;
use scalecert::spec::{
    parse, AgentModel, Delay, DesignObjective, GainKind, LeaderLinks, Norm, Objective, Origin,
    Override, TopologyKind, TransformChoice,
};

const SEED: &str = include_str!("../../examples/seed.toml");
const MINIMAL: &str = include_str!("../fixtures/spec/minimal.toml");

fn ov(s: &str) -> Override {
    s.parse().expect("test override is KEY=VALUE")
}

/// An interval evaluation of `e` at the point x = `x`, t = `t` contains `want` (computed
/// with f64 functions, so within a few ulps of the true value; 1e-15 covers that).
#[track_caller]
fn encloses(e: &scalecert::expr::Expr, x: f64, t: f64, want: f64) {
    let got = e
        .eval_interval(Interval::point(x), Interval::point(t))
        .expect("evaluates");
    assert!(
        got.lo() - 1e-15 <= want && want <= got.hi() + 1e-15,
        "{e} at x={x}, t={t}: {got} does not hold {want}"
    );
}

#[test]
fn seed_example_parses_to_the_seed_formation() {
    let spec = parse(SEED, "examples/seed.toml", &[]).expect("seed.toml is valid");
    assert_eq!(spec.name, "Seed formation, 10 circles");
    assert_eq!(spec.dimension, 2);
    assert_eq!(spec.topology.kind, TopologyKind::Circles { circles: 10 });
    // 10 circles of 4k robots, k = 1..10: 4 * 55 = 220 = 2K(K+1).
    let TopologyKind::Circles { circles } = spec.topology.kind else {
        unreachable!()
    };
    assert_eq!((1..=circles).map(|k| 4 * k).sum::<usize>(), 220);
    assert_eq!(spec.topology.spacing, 0.4);
    assert_eq!(spec.topology.leader, LeaderLinks::All);
    assert_eq!(spec.agent, AgentModel::HandPosition);

    let p = &spec.protocol;
    assert_eq!(p.layers, 2);
    assert!(matches!(p.delay, Delay::Constant(d) if d == 0.33));
    assert_eq!(p.delay.max(), 0.33);
    assert_eq!(p.leader_gains, vec![1.4342, 1.536, 0.4937]);
    assert_eq!(p.delayed_gains, vec![0.321, 0.436, 0.213]);
    assert_eq!(p.instant_gains, vec![0.0, 0.0, 0.0]);
    encloses(&p.coupling, 1.0, 0.0, (0.1f64).tanh());
    encloses(&p.coupling, -3.0, 0.0, (-0.3f64).tanh());

    assert_eq!(spec.disturbances.len(), 1);
    let d = &spec.disturbances[0];
    assert_eq!(d.agent, 0);
    assert_eq!(d.polynomial, vec![vec![0.07, 0.06], vec![0.02, -0.04]]);
    assert_eq!(d.residual.len(), 2);
    let t = 1.5f64;
    encloses(&d.residual[0], 0.0, t, 0.05 * t.sin() * (-0.3 * t).exp());
    encloses(&d.residual[1], 0.0, t, 0.06 * t.sin() * (-0.3 * t).exp());

    assert_eq!(spec.certificate.norm, Norm::Two);
    assert_eq!(spec.certificate.transform, TransformChoice::Auto);
    assert_eq!(spec.certificate.objective, Objective::Gain);
    assert_eq!(spec.certificate.coupling_box, None);
    assert_eq!(spec.simulation.horizon, 80.0);
    assert_eq!(spec.simulation.leader_velocity, vec![0.04, 0.0]);
    assert_eq!(spec.simulation.rtol, 1e-8);

    let design = spec.design.expect("seed.toml has [design]");
    assert_eq!(design.free, vec![GainKind::Leader, GainKind::Delayed]);
    assert_eq!(design.bounds, (0.0, 10.0));
    assert_eq!(design.min_margin, 1e-6);
    assert_eq!(design.transform_box, 10.0);
    assert_eq!(design.objective, DesignObjective::Coupling);
}

#[test]
fn defaults_fill_every_optional_field() {
    let spec = parse(MINIMAL, "specs/minimal.toml", &[]).expect("valid");
    assert_eq!(spec.name, "minimal");
    assert_eq!(spec.dimension, 2);
    assert_eq!(spec.topology.spacing, 1.0);
    assert_eq!(spec.topology.leader, LeaderLinks::All);
    assert_eq!(spec.agent, AgentModel::HandPosition);
    assert_eq!(spec.protocol.instant_gains, vec![0.0; 3]);
    assert!(spec.disturbances.is_empty());
    assert_eq!(spec.certificate.norm, Norm::Two);
    assert_eq!(spec.simulation.horizon, 80.0);
    assert_eq!(spec.simulation.leader_velocity, vec![0.0, 0.0]);
    assert_eq!(spec.simulation.rtol, 1e-8);
    assert!(spec.design.is_none());
    assert_eq!(parse(MINIMAL, "", &[]).expect("valid").name, "unnamed");
}

#[test]
fn default_coupling_is_the_identity() {
    let src = MINIMAL.replace("coupling = \"tanh(0.1*x)\"\n", "");
    let spec = parse(&src, "t", &[]).expect("valid");
    encloses(&spec.protocol.coupling, 0.7, 0.0, 0.7);
}

#[test]
fn edge_list_infers_the_agent_count_and_reads_a_varying_delay() {
    let spec = parse(include_str!("../fixtures/spec/edges_ok.toml"), "t", &[]).expect("valid");
    assert_eq!(
        spec.topology.kind,
        TopologyKind::Edges {
            agents: 3,
            edges: vec![(1, 0), (2, 1), (0, 2)]
        }
    );
    assert_eq!(spec.topology.leader, LeaderLinks::Agents(vec![0]));
    // 0.1 + 0.1 sin(t) lies in [0, 0.2]; its enclosure may exceed 0.2 by rounding, and the
    // stored tau_max is then the enclosure's upper end, never below 0.2.
    let Delay::Varying { max, .. } = &spec.protocol.delay else {
        panic!("expected a varying delay")
    };
    assert!((0.2..=0.2 + 1e-12).contains(max), "{max}");
}

#[test]
fn unicycle_with_default_offset_and_string_norms() {
    let src = MINIMAL.to_string()
        + "[agent]\nmodel = \"unicycle\"\n[certificate]\nnorm = \"inf\"\ntransform = [0.5, -1]\n";
    let spec = parse(&src, "t", &[]).expect("valid");
    assert_eq!(spec.agent, AgentModel::Unicycle { hand_offset: 0.1 });
    assert_eq!(spec.certificate.norm, Norm::Inf);
    assert_eq!(
        spec.certificate.transform,
        TransformChoice::Fixed(vec![0.5, -1.0])
    );
    for (text, norm) in [
        ("1", Norm::One),
        ("\"1\"", Norm::One),
        ("2", Norm::Two),
        ("\"2\"", Norm::Two),
    ] {
        let spec = parse(MINIMAL, "t", &[ov(&format!("certificate.norm={text}"))]).expect("valid");
        assert_eq!(spec.certificate.norm, norm, "norm = {text}");
    }
}

#[test]
fn overrides_replace_single_fields() {
    let overrides = [
        ov("protocol.delay=0.5"),
        ov("topology.circles=3"),
        ov("certificate.norm=\"inf\""),
        ov("certificate.transform=[0.1,0.2]"),
        ov("protocol.leader_gains.1=2.5"),
        ov("simulation.horizon=12"),
    ];
    let spec = parse(SEED, "seed.toml", &overrides).expect("valid");
    assert_eq!(spec.protocol.delay.max(), 0.5);
    assert_eq!(spec.topology.kind, TopologyKind::Circles { circles: 3 });
    assert_eq!(spec.certificate.norm, Norm::Inf);
    assert_eq!(
        spec.certificate.transform,
        TransformChoice::Fixed(vec![0.1, 0.2])
    );
    assert_eq!(spec.protocol.leader_gains, vec![1.4342, 2.5, 0.4937]);
    assert_eq!(spec.simulation.horizon, 12.0);
}

#[test]
fn override_can_add_a_table_and_a_varying_delay() {
    let overrides = [
        ov("certificate.coupling_box=2.5"),
        ov("protocol.delay={ expr = \"0.2 + 0.1*cos(t)\", max = 0.3 }"),
    ];
    let spec = parse(MINIMAL, "t", &overrides).expect("valid");
    assert_eq!(spec.certificate.coupling_box, Some(2.5));
    assert!(matches!(spec.protocol.delay, Delay::Varying { .. }));
}

#[test]
fn later_overrides_win() {
    let spec = parse(
        MINIMAL,
        "t",
        &[ov("protocol.delay=1"), ov("protocol.delay=2")],
    )
    .expect("valid");
    assert_eq!(spec.protocol.delay.max(), 2.0);
}

proptest! {
    #![proptest_config(proptest_config(64))]

    /// Law: a delay override d is accepted exactly when d >= 0, and then tau_max = d; a
    /// rejected one points at the override's value (column 16 of `protocol.delay=d`).
    #[test]
    fn delay_override_is_accepted_iff_nonnegative(d in -10.0f64..10.0) {
        let text = format!("{d:?}");
        let result = parse(MINIMAL, "t", &[ov(&format!("protocol.delay={text}"))]);
        if d >= 0.0 {
            let spec = result.expect("valid");
            prop_assert_eq!(spec.protocol.delay.max(), d);
        } else {
            let diags = result.expect_err("negative");
            prop_assert_eq!(diags.0.len(), 1);
            let diag = &diags.0[0];
            prop_assert_eq!((diag.line, diag.column), (1, 16));
            let is_override = matches!(diag.origin, Origin::Override { index: 0, .. });
            prop_assert!(is_override);
        }
    }

    /// Law: prepending n comment lines moves an error down n lines and keeps its column.
    #[test]
    fn comment_lines_shift_error_lines(n in 0usize..40) {
        let bad = MINIMAL.replace("delay = 0.33", "delay = -1");
        let shifted = "# comment\n".repeat(n) + &bad;
        let d0 = parse(&bad, "t", &[]).expect_err("bad").0;
        let d1 = parse(&shifted, "t", &[]).expect_err("bad").0;
        prop_assert_eq!(d0.len(), 1);
        prop_assert_eq!(d1[0].line, d0[0].line + n);
        prop_assert_eq!(d1[0].column, d0[0].column);
    }
}
