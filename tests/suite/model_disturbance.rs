//! Disturbances d_i(t) = w_i(t) + sum_m dbar_{i,m} t^m: values against closed forms, the
//! options that switch parts off, how they enter the rhs; delays; spec/network mismatches.

use crate::util::model::*;
use scalecert::network::Network;
use scalecert::sim::{ClosedLoop, DdeSystem, ModelError, ModelOptions};
use scalecert::spec::{AgentModel, TopologyKind};

const SEED: &str = include_str!("../../examples/seed.toml");

/// The seed's eq. (11) at t: [0.07 + 0.02 t + 0.05 sin(t) e^{-0.3 t},
/// 0.06 - 0.04 t + 0.06 sin(t) e^{-0.3 t}], split into (polynomial, residual).
fn eq11(t: f64) -> ([f64; 2], [f64; 2]) {
    let w = t.sin() * (-0.3 * t).exp();
    ([0.07 + 0.02 * t, 0.06 - 0.04 * t], [0.05 * w, 0.06 * w])
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

#[test]
fn seed_disturbance_is_eq_11() {
    let s = spec(SEED);
    let (_, model) = build(&s);
    assert_eq!(model.agents(), 220);
    assert_eq!(model.coupling_form(), "tanh");
    assert_eq!(
        model.disturbance_polynomial(0),
        &[vec![0.07, 0.06], vec![0.02, -0.04]]
    );
    assert!(model.disturbance_polynomial(1).is_empty());
    let mut d = [0.0; 2];
    let mut w = [0.0; 2];
    for t in [0.0, 0.5, 2.5, 17.0, 80.0] {
        let (poly, resid) = eq11(t);
        model.disturbance(0, t, &mut d);
        model.residual(0, t, &mut w);
        // std vs correctly rounded sin/exp and a different order of two additions: a few
        // ulps of values below 4.
        assert!(close(&w, &resid, 1e-16), "w at {t}: {w:?} vs {resid:?}");
        let want = [poly[0] + resid[0], poly[1] + resid[1]];
        assert!(close(&d, &want, 4e-15), "d at {t}: {d:?} vs {want:?}");
        model.disturbance(5, t, &mut d);
        assert_eq!(d, [0.0, 0.0]);
        model.residual(5, t, &mut w);
        assert_eq!(w, [0.0, 0.0]);
    }
}

#[test]
fn options_switch_the_residual_or_the_polynomial_off() {
    let s = spec(SEED);
    let net = Network::build(&s.topology).expect("builds");
    let only_poly = ModelOptions {
        residual: false,
        polynomial: true,
    };
    let only_resid = ModelOptions {
        residual: true,
        polynomial: false,
    };
    let a = ClosedLoop::new(&s, &net, &only_poly).expect("fits");
    let b = ClosedLoop::new(&s, &net, &only_resid).expect("fits");
    assert!(b.disturbance_polynomial(0).is_empty());
    let (mut d, mut w) = ([0.0; 2], [0.0; 2]);
    let t = 2.5;
    let (poly, resid) = eq11(t);
    a.disturbance(0, t, &mut d);
    a.residual(0, t, &mut w);
    assert!(close(&d, &poly, 1e-16) && w == [0.0, 0.0]);
    b.disturbance(0, t, &mut d);
    assert!(close(&d, &resid, 1e-16));
}

#[test]
fn disturbances_enter_only_the_disturbed_agents_position_equation() {
    // At the desired formation the couplings vanish, so dy is d_0(t) in e_0' and 0 elsewhere.
    let s = spec(SEED);
    let (_, model) = build(&s);
    let y = vec![0.0; model.dim()];
    let z = vec![0.0; model.delayed_components().len()];
    let mut dy = vec![1.0; model.dim()];
    let t = 3.7;
    model.rhs(t, &y, &z, &mut dy);
    let (poly, resid) = eq11(t);
    assert!(close(
        &dy[..2],
        &[poly[0] + resid[0], poly[1] + resid[1]],
        4e-15
    ));
    assert!(dy[2..].iter().all(|v| *v == 0.0));
}

#[test]
fn higher_powers_of_t() {
    // dbar_2 t^2 + dbar_3 t^3 in one dimension: 1 - 2t + 0.5 t^2 + 0.25 t^3.
    let src = "dimension = 1\n[topology]\nkind = \"path\"\nagents = 3\n\
               [protocol]\nlayers = 3\ndelay = 0.1\nleader_gains = [1, 1, 1, 1]\n\
               delayed_gains = [0, 0, 0, 0]\n\
               [[disturbance]]\nagent = 2\npolynomial = [[1], [-2], [0.5], [0.25]]\n";
    let (_, model) = build(&spec(src));
    let mut d = [0.0];
    for t in [0.0, 1.0, -3.0, 10.0] {
        model.disturbance(2, t, &mut d);
        let want = 1.0 - 2.0 * t + 0.5 * t * t + 0.25 * t * t * t;
        assert!(
            (d[0] - want).abs() <= 1e-15 * (1.0 + want.abs()),
            "{t}: {}",
            d[0]
        );
    }
}

#[test]
fn delay_constant_and_varying() {
    let (_, model) = build(&spec(SEED));
    assert!(model.constant_delay());
    assert_eq!((model.delay(5.0), model.max_delay()), (0.33, 0.33));
    let src = SEED.replace(
        "delay = 0.33 ",
        "delay = { expr = \"0.1 + 0.1*sin(t)\", max = 0.2 }",
    );
    let (_, model) = build(&spec(&src));
    assert!(!model.constant_delay());
    assert_eq!(model.max_delay(), 0.2);
    for t in [0.0, 1.0, 4.0] {
        assert!((model.delay(t) - (0.1 + 0.1 * f64::sin(t))).abs() < 1e-16);
    }
}

#[test]
fn a_disturbance_outside_a_smaller_network_is_an_error() {
    // A sweep builds the circles family at K = 1 (4 agents) for a spec disturbing agent 7.
    let src = SEED.replace("agent = 0", "agent = 7");
    let mut s = spec(&src);
    s.topology.kind = TopologyKind::Circles { circles: 1 };
    let net = Network::build(&s.topology).expect("builds");
    let err = ClosedLoop::new(&s, &net, &ModelOptions::default()).expect_err("mismatch");
    assert_eq!(
        err,
        ModelError::AgentOutOfRange {
            what: "a disturbance",
            agent: 7,
            agents: 4
        }
    );
    assert_eq!(
        err.to_string(),
        "a disturbance names agent 7, but the network has 4 agents"
    );
}

#[test]
fn an_offset_outside_the_network_and_bad_lengths_are_errors() {
    let mut s = spec(SEED);
    s.simulation.offsets = vec![(300, vec![0.0, 0.0])];
    let net = Network::build(&s.topology).expect("builds");
    let err = ClosedLoop::new(&s, &net, &ModelOptions::default()).expect_err("mismatch");
    assert_eq!(
        err.to_string(),
        "an offset names agent 300, but the network has 220 agents"
    );
    let mut s = spec(SEED);
    s.protocol.delayed_gains.pop();
    let err = ClosedLoop::new(&s, &net, &ModelOptions::default()).expect_err("mismatch");
    assert_eq!(
        err.to_string(),
        "protocol.delayed_gains has 2 entries, expected 3"
    );
}

#[test]
fn a_unicycle_outside_the_plane_is_an_error() {
    let mut s = spec(SEED);
    s.agent = AgentModel::Unicycle { hand_offset: 0.1 };
    s.dimension = 3;
    s.simulation.leader_velocity = vec![0.0; 3];
    s.disturbances.clear();
    let net = Network::build(&s.topology).expect("builds");
    let err = ClosedLoop::new(&s, &net, &ModelOptions::default()).expect_err("n = 3");
    assert_eq!(
        err.to_string(),
        "the unicycle model needs dimension = 2, found 3"
    );
}
