//! The hand-position model's right-hand side: against a hand-computed derivative, against
//! the absolute-coordinate reference (tests/suite/util/model.rs) for q = 0, 1, 3 and every psi
//! form, the layer chain, and the desired formation as an equilibrium (C1).

use crate::util::model::*;
use scalecert::network::Network;
use scalecert::sim::{ClosedLoop, DdeSystem, ModelOptions};

/// Three agents on a path, only agent 0 hears the leader, q = 1, n = 2.
fn path3(coupling: &str) -> String {
    format!(
        "[topology]\nkind = \"path\"\nagents = 3\nspacing = 1.0\nleader = [0]\n\
         [protocol]\nlayers = 1\ndelay = 0.2\nleader_gains = [2.0, 0.5]\n\
         instant_gains = [0.3, 0.1]\ndelayed_gains = [0.7, 0.2]\ncoupling = \"{coupling}\"\n\
         [simulation]\nleader_velocity = [0.3, -0.1]\n"
    )
}

#[test]
fn three_agent_path_matches_the_hand_computed_derivative() {
    let s = spec(&path3("x"));
    let (net, model) = build(&s);
    // The path's in-neighbours: 0 hears 1; 1 hears 0 and 2; 2 hears 1.
    assert_eq!(net.graph().neighbours(0), &[1]);
    assert_eq!(net.graph().neighbours(1), &[0, 2]);
    assert_eq!(net.graph().neighbours(2), &[1]);
    assert_eq!(model.dim(), 12);
    assert_eq!(model.delayed_components(), &[0, 1, 4, 5, 8, 9]);
    assert_eq!(model.coupling_form(), "linear");
    // y = [e_0, r_0 | e_1, r_1 | e_2, r_2], z = [e_0(t-tau), e_1(t-tau), e_2(t-tau)].
    let y = [1.0, 0.0, 0.5, 0.0, 0.0, 2.0, 0.0, 0.0, -1.0, 1.0, 0.0, -0.5];
    let z = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
    let mut dy = [0.0; 12];
    model.rhs(7.0, &y, &z, &mut dy);
    // psi = x. With S = sum_j (e_j - e_i), St the same at t - tau, lead = -e_i if l_i:
    // agent 0: S = (-1, 2), St = (1, 0), lead = (-1, 0)
    //   e_0' = 2 lead + 0.3 S + 0.7 St + r_0 = (-2 - 0.3 + 0.7 + 0.5, 0.6) = (-1.1, 0.6)
    //   r_0' = 0.5 lead + 0.1 S + 0.2 St = (-0.5 - 0.1 + 0.2, 0.2) = (-0.4, 0.2)
    // agent 1: S = (1, -2) + (-1, -1) = (0, -3), St = (-1, 0) + (-1, 0) = (-2, 0)
    //   e_1' = 0.3 S + 0.7 St + r_1 = (-1.4, -0.9); r_1' = 0.1 S + 0.2 St = (-0.4, -0.3)
    // agent 2: S = (1, 1), St = (1, 0)
    //   e_2' = (0.3 + 0.7, 0.3 - 0.5) = (1.0, -0.2); r_2' = (0.1 + 0.2, 0.1) = (0.3, 0.1)
    let want = [
        -1.1, 0.6, -0.4, 0.2, -1.4, -0.9, -0.4, -0.3, 1.0, -0.2, 0.3, 0.1,
    ];
    for (k, (g, w)) in dy.iter().zip(want).enumerate() {
        // A handful of roundings of O(1) numbers: a few ulps.
        assert!((g - w).abs() < 1e-15, "dy[{k}] = {g}, want {w}");
    }
}

#[test]
fn three_agent_path_with_tanh_coupling() {
    let s = spec(&path3("tanh(0.5*x)"));
    let (_, model) = build(&s);
    assert_eq!(model.coupling_form(), "tanh");
    let y = [1.0, 0.0, 0.5, 0.0, 0.0, 2.0, 0.0, 0.0, -1.0, 1.0, 0.0, -0.5];
    let z = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
    let mut dy = [0.0; 12];
    model.rhs(7.0, &y, &z, &mut dy);
    let p = |v: f64| (0.5 * v).tanh();
    // lead = -e_0 = (-1, 0) for agent 0, which alone hears the leader.
    let lead0 = -1.0;
    // As above with psi applied to every neighbour difference.
    let (s0, st0) = ([p(-1.0), p(2.0)], [p(1.0), p(0.0)]);
    let (s1, st1) = ([p(1.0) + p(-1.0), p(-2.0) + p(-1.0)], [2.0 * p(-1.0), 0.0]);
    let (s2, st2) = ([p(1.0), p(1.0)], [p(1.0), 0.0]);
    let want = [
        2.0 * lead0 + 0.3 * s0[0] + 0.7 * st0[0] + 0.5,
        0.3 * s0[1] + 0.7 * st0[1],
        0.5 * lead0 + 0.1 * s0[0] + 0.2 * st0[0],
        0.1 * s0[1] + 0.2 * st0[1],
        0.3 * s1[0] + 0.7 * st1[0],
        0.3 * s1[1] + 0.7 * st1[1],
        0.1 * s1[0] + 0.2 * st1[0],
        0.1 * s1[1] + 0.2 * st1[1],
        0.3 * s2[0] + 0.7 * st2[0],
        0.3 * s2[1] + 0.7 * st2[1] - 0.5,
        0.1 * s2[0] + 0.2 * st2[0],
        0.1 * s2[1] + 0.2 * st2[1],
    ];
    for (k, (g, w)) in dy.iter().zip(want).enumerate() {
        // std tanh vs the correctly rounded one: 1 ulp each, times gains < 3.
        assert!((g - w).abs() < 1e-15, "dy[{k}] = {g}, want {w}");
    }
}

/// A spec with q layers, dimension n, the given topology lines and coupling.
fn general(q: usize, n: usize, topology: &str, coupling: &str) -> String {
    let gains = |scale: f64| {
        let v: Vec<String> = (0..=q)
            .map(|k| format!("{}", scale * (1.0 + 0.25 * k as f64)))
            .collect();
        format!("[{}]", v.join(", "))
    };
    let velocity: Vec<String> = (0..n)
        .map(|c| format!("{}", 0.05 * (c as f64 + 1.0)))
        .collect();
    let poly: Vec<String> = (0..n)
        .map(|c| format!("{}", 0.01 * (c as f64 + 1.0)))
        .collect();
    let resid: Vec<String> = (0..n).map(|c| format!("\"{}*sin(t)\"", c + 1)).collect();
    format!(
        "dimension = {n}\n[topology]\n{topology}\n\
         [protocol]\nlayers = {q}\ndelay = 0.33\nleader_gains = {}\n\
         instant_gains = {}\ndelayed_gains = {}\ncoupling = \"{coupling}\"\n\
         [[disturbance]]\nagent = 1\npolynomial = [[{}], [{}]]\nresidual = [{}]\n\
         [simulation]\nleader_velocity = [{}]\n",
        gains(1.0),
        gains(0.2),
        gains(0.4),
        poly.join(", "),
        poly.join(", "),
        resid.join(", "),
        velocity.join(", ")
    )
}

/// The couplings of these tests in closed form, written in Rust: the reference never evaluates
/// the spec's expression (the library's `Expr::eval` or its specialised psi).
fn psi_of(text: &str) -> fn(f64) -> f64 {
    match text {
        "tanh(0.1*x)" => |x| (0.1 * x).tanh(),
        "x" => |x| x,
        "x + 0.1*sin(x)" => |x| x + 0.1 * x.sin(),
        "tanh(0.3*x)" => |x| (0.3 * x).tanh(),
        "atan(x)" => |x| x.atan(),
        "tanh(x*2)" => |x| (x * 2.0).tanh(),
        "max(-1, min(1, x))" => |x| x.clamp(-1.0, 1.0),
        other => panic!("no closed form written for the coupling {other}"),
    }
}

/// [`general`]'s residual of agent 1, component c: (c + 1) sin t.
fn general_residual(i: usize, c: usize, t: f64) -> f64 {
    assert_eq!(i, 1, "only agent 1 is disturbed");
    (c as f64 + 1.0) * t.sin()
}

/// The model's rhs at random error states equals the reference's x_i' - v_l (and r'), the
/// reference evaluating `coupling` by [`psi_of`].
fn agrees_with_reference(q: usize, n: usize, topology: &str, coupling: &str, seed: u64) {
    let src = general(q, n, topology, coupling);
    let forms = ClosedForms {
        psi: &psi_of(coupling),
        residual: &general_residual,
    };
    let s = spec(&src);
    let (net, model) = build(&s);
    let (n, q, agents) = (model.dimension(), model.layers(), model.agents());
    assert_eq!(model.dim(), agents * n * (q + 1));
    let mut rng = Rng::new(seed);
    let mut compared = 0;
    for _ in 0..5 {
        let t = rng.uniform(0.0, 20.0);
        let tau = model.delay(t);
        let y = rng.vec(model.dim(), -2.0, 2.0);
        let z = rng.vec(model.delayed_components().len(), -2.0, 2.0);
        let mut dy = vec![0.0; model.dim()];
        model.rhs(t, &y, &z, &mut dy);
        // Absolute coordinates: x_i = x_i*(t) + e_i, x_i(t - tau) = x_i*(t - tau) + z_i.
        let vl = &s.simulation.leader_velocity;
        let star = |i: usize, time: f64| -> Vec<f64> {
            let p = offset(&net, i, n);
            (0..n).map(|c| vl[c] * time + p[c]).collect()
        };
        let block = n * (q + 1);
        let x: Vec<Vec<f64>> = (0..agents)
            .map(|i| {
                let st = star(i, t);
                (0..n).map(|c| st[c] + y[i * block + c]).collect()
            })
            .collect();
        let xd: Vec<Vec<f64>> = (0..agents)
            .map(|i| {
                let st = star(i, t - tau);
                (0..n).map(|c| st[c] + z[i * n + c]).collect()
            })
            .collect();
        let r: Vec<Vec<Vec<f64>>> = (0..agents)
            .map(|i| {
                (1..=q)
                    .map(|k| model.layer_state(&y, i, k).to_vec())
                    .collect()
            })
            .collect();
        let (dx, dr) = reference(&s, &net, &forms, t, &x, &xd, &r);
        for i in 0..agents {
            for c in 0..n {
                // Rounding of the absolute coordinates (|x| <= ~15) enters every psi
                // argument with ~4 eps |x| ~ 1e-14; psi' <= 1, gains <= 2, in-degree <= 4:
                // below 1e-13. 1e-12 leaves room.
                let want = dx[i][c] - s.simulation.leader_velocity[c];
                let got = dy[i * block + c];
                assert!(
                    (got - want).abs() < 1e-12,
                    "e_{i}'[{c}] = {got}, want {want}"
                );
                for k in 1..=q {
                    let got = dy[i * block + k * n + c];
                    let want = dr[i][k - 1][c];
                    assert!(
                        (got - want).abs() < 1e-12,
                        "r_{i},{k}'[{c}] = {got}, want {want}"
                    );
                }
                compared += q + 1;
            }
        }
    }
    // Every entry of the right-hand side at each of the five states.
    assert_eq!(compared, 5 * model.dim(), "entries compared");
}

#[test]
fn no_layers_matches_the_reference() {
    let top = "kind = \"circles\"\ncircles = 2\nspacing = 0.4";
    agrees_with_reference(0, 2, top, "tanh(0.1*x)", 1);
}

#[test]
fn one_layer_matches_the_reference() {
    let top = "kind = \"ring\"\nagents = 7\nleader = [0, 3]";
    agrees_with_reference(1, 2, top, "x", 2);
}

#[test]
fn three_layers_match_the_reference() {
    let top = "kind = \"grid\"\nrows = 3\ncols = 4\nspacing = 0.5\nleader = [5]";
    agrees_with_reference(3, 2, top, "x + 0.1*sin(x)", 3);
}

#[test]
fn dimensions_other_than_two_match_the_reference() {
    // n = 1 uses the first coordinate of the positions, n = 3 pads with 0.
    let top = "kind = \"circles\"\ncircles = 2\nspacing = 0.4";
    agrees_with_reference(2, 1, top, "tanh(0.3*x)", 4);
    agrees_with_reference(2, 3, top, "atan(x)", 5);
    let edges = "kind = \"edges\"\nagents = 4\nedges = [[0, 1], [1, 2], [2, 0], [3, 0], [3, 2]]";
    agrees_with_reference(1, 3, edges, "tanh(x*2)", 6);
}

/// A saturation (the README's `max(-1, min(1, x))`): the random states put the coupling
/// arguments on both sides of +-1, so both the linear part and the clamp are compared.
#[test]
fn a_saturating_coupling_matches_the_reference() {
    let top = "kind = \"ring\"\nagents = 6\nleader = [0]";
    agrees_with_reference(2, 2, top, "max(-1, min(1, x))", 7);
}

#[test]
fn desired_formation_is_an_equilibrium_without_disturbances() {
    // C1: e = 0, r = 0 at every time gives dy = 0 exactly (psi(0) = 0, every term is a
    // product with 0).
    for (q, psi) in [(0, "x"), (2, "tanh(0.1*x)"), (3, "sin(x) + atan(2*x)")] {
        let top = "kind = \"circles\"\ncircles = 3";
        let mut s = spec(&general(q, 2, top, psi));
        s.disturbances.clear();
        let (_, model) = build(&s);
        let mut y = vec![1.0; model.dim()];
        model.history(-0.1, &mut y);
        assert!(
            y.iter().all(|v| *v == 0.0),
            "history at the desired formation"
        );
        let z = vec![0.0; model.delayed_components().len()];
        let mut dy = vec![1.0; model.dim()];
        model.rhs(3.0, &y, &z, &mut dy);
        assert!(dy.iter().all(|v| *v == 0.0), "q = {q}, psi = {psi}: {dy:?}");
    }
}

#[test]
fn with_zero_gains_the_layers_form_a_chain() {
    // a = b = c = 0: e' = r_1, r_k' = r_{k+1}, r_q' = 0 (q = 3, n = 2).
    let src = "[topology]\nkind = \"ring\"\nagents = 4\n[protocol]\nlayers = 3\ndelay = 0.1\n\
               leader_gains = [0, 0, 0, 0]\ndelayed_gains = [0, 0, 0, 0]\n";
    let (_, model) = build(&spec(src));
    let mut rng = Rng::new(7);
    let y = rng.vec(model.dim(), -1.0, 1.0);
    let z = rng.vec(model.delayed_components().len(), -1.0, 1.0);
    let mut dy = vec![f64::NAN; model.dim()];
    model.rhs(0.5, &y, &z, &mut dy);
    for i in 0..4 {
        let b = i * 8;
        assert_eq!(dy[b..b + 6], y[b + 2..b + 8], "agent {i}");
        assert_eq!(dy[b + 6..b + 8], [0.0, 0.0], "agent {i}");
        assert_eq!(model.layer_state(&y, i, 2), &y[b + 4..b + 6]);
    }
}

#[test]
fn the_last_layer_has_no_successor() {
    // q = 1, only the leader gain of layer 1 nonzero: r_1' = -a_1 e, e' = r_1.
    let src = "[topology]\nkind = \"path\"\nagents = 2\n[protocol]\nlayers = 1\ndelay = 0.1\n\
               leader_gains = [0, 3]\ndelayed_gains = [0, 0]\n";
    let (_, model) = build(&spec(src));
    let y = [0.25, -0.5, 1.0, 2.0, 0.0, 0.0, 0.0, 0.0];
    let mut dy = [0.0; 8];
    model.rhs(0.0, &y, &[0.0; 4], &mut dy);
    assert_eq!(dy, [1.0, 2.0, -0.75, 1.5, 0.0, 0.0, 0.0, 0.0]);
}

#[test]
#[should_panic(expected = "layer_state: layer 1 outside 1..=0")]
fn no_layers_have_no_layer_state() {
    let top = "kind = \"ring\"\nagents = 3";
    let (_, model) = build(&spec(&general(0, 2, top, "x")));
    let y = vec![0.0; model.dim()];
    model.layer_state(&y, 0, 1);
}

#[test]
fn offsets_start_the_history_off_the_formation() {
    let src = general(2, 2, "kind = \"circles\"\ncircles = 2", "x")
        + "offsets = [{ agent = 3, value = [0.1, -0.2] }]\n";
    let (_, model) = build(&spec(&src));
    let mut y = vec![0.0; model.dim()];
    model.history(-0.2, &mut y);
    let mut e = [0.0; 2];
    for i in 0..model.agents() {
        model.deviation(-0.2, &y, i, &mut e);
        let want = if i == 3 { [0.1, -0.2] } else { [0.0, 0.0] };
        assert_eq!(e, want, "agent {i}");
        for k in 1..=2 {
            assert_eq!(model.layer_state(&y, i, k), &[0.0, 0.0]);
        }
    }
    // position = desired + deviation; desired moves with v_l = (0.05, 0.1) from p_i*.
    let net = Network::build(&spec(&src).topology).expect("builds");
    let mut x = [0.0; 2];
    model.position(2.0, &y, 3, &mut x);
    let p = net.positions()[3];
    assert!((x[0] - (p[0] + 0.1 + 0.1)).abs() < 1e-15);
    assert!((x[1] - (p[1] + 0.2 - 0.2)).abs() < 1e-15);
}

#[test]
fn a_large_ring_is_an_equilibrium_too() {
    // 10^5 agents: construction and one rhs are linear in N.
    let src = "[topology]\nkind = \"ring\"\nagents = 100000\n[protocol]\ndelay = 0.33\n\
               leader_gains = [1.4342, 1.536, 0.4937]\ndelayed_gains = [0.321, 0.436, 0.213]\n\
               coupling = \"tanh(0.1*x)\"\n";
    let s = spec(src);
    let net = Network::build(&s.topology).expect("builds");
    let model = ClosedLoop::new(&s, &net, &ModelOptions::default()).expect("fits");
    let y = vec![0.0; model.dim()];
    let z = vec![0.0; model.delayed_components().len()];
    let mut dy = vec![1.0; model.dim()];
    model.rhs(1.0, &y, &z, &mut dy);
    assert!(dy.iter().all(|v| *v == 0.0));
}
