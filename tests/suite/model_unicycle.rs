//! The feedback-linearised unicycle reproduces the hand-position model: at corresponding
//! states the hand velocity eta_i' = p_i' + l theta_i' (-sin theta_i, cos theta_i) computed
//! from the unicycle's rhs equals v_l + e_i' of the hand-position rhs, and the layers agree.

use crate::util::model::*;
use scalecert::sim::dde::DdeSystem;
use scalecert::spec::AgentModel;

fn unicycle_spec(hand_offset: f64) -> String {
    format!(
        "[topology]\nkind = \"circles\"\ncircles = 3\nspacing = 0.4\nleader = [0, 1, 5, 9]\n\
         [agent]\nmodel = \"unicycle\"\nhand_offset = {hand_offset}\n\
         [protocol]\nlayers = 2\ndelay = 0.33\nleader_gains = [1.4342, 1.536, 0.4937]\n\
         instant_gains = [0.2, 0.1, 0.05]\ndelayed_gains = [0.321, 0.436, 0.213]\n\
         coupling = \"tanh(0.1*x)\"\n\
         [[disturbance]]\nagent = 1\npolynomial = [[0.07, 0.06], [0.02, -0.04]]\n\
         residual = [\"0.05*sin(t)*exp(-0.3*t)\", \"0.06*sin(t)*exp(-0.3*t)\"]\n\
         [simulation]\nleader_velocity = [0.04, 0.03]\n\
         offsets = [{{ agent = 4, value = [0.1, -0.05] }}]\n"
    )
}

/// The hand error of `[p_x, p_y, theta]` at time s, for agent i with desired offset p.
fn hand_error(s: &[f64], l: f64, vl: &[f64], p: &[f64], time: f64) -> [f64; 2] {
    [
        s[0] + l * s[2].cos() - (vl[0] * time + p[0]),
        s[1] + l * s[2].sin() - (vl[1] * time + p[1]),
    ]
}

fn reproduces_the_hand_position_model(l: f64, seed: u64) {
    let uni_spec = spec(&unicycle_spec(l));
    let mut hand_spec = uni_spec.clone();
    hand_spec.agent = AgentModel::HandPosition;
    let (net, uni) = build(&uni_spec);
    let (_, hand) = build(&hand_spec);
    assert_eq!(uni.hand_offset(), Some(l));
    assert_eq!(hand.hand_offset(), None);
    let (agents, q) = (uni.agents(), uni.layers());
    let (ub, hb) = (3 + 2 * q, 2 * (q + 1));
    assert_eq!(uni.dim(), agents * ub);
    let want_delayed: Vec<usize> = (0..agents).flat_map(|i| i * ub..i * ub + 3).collect();
    assert_eq!(uni.delayed_components(), &want_delayed[..]);
    let vl = &uni_spec.simulation.leader_velocity;
    let mut rng = Rng::new(seed);
    for _ in 0..20 {
        let t = rng.uniform(0.0, 30.0);
        let tau = uni.delay(t);
        let mut y = vec![0.0; uni.dim()];
        let mut z = vec![0.0; 3 * agents];
        let mut yh = vec![0.0; hand.dim()];
        let mut zh = vec![0.0; 2 * agents];
        for i in 0..agents {
            let p = offset(&net, i, 2);
            // Bodies within a metre of their desired place, any heading, layers O(1).
            let s = [
                vl[0] * t + p[0] + rng.uniform(-1.0, 1.0),
                vl[1] * t + p[1] + rng.uniform(-1.0, 1.0),
                rng.uniform(-3.2, 3.2),
            ];
            let sd = [
                vl[0] * (t - tau) + p[0] + rng.uniform(-1.0, 1.0),
                vl[1] * (t - tau) + p[1] + rng.uniform(-1.0, 1.0),
                rng.uniform(-3.2, 3.2),
            ];
            y[i * ub..i * ub + 3].copy_from_slice(&s);
            z[3 * i..3 * i + 3].copy_from_slice(&sd);
            yh[i * hb..i * hb + 2].copy_from_slice(&hand_error(&s, l, vl, &p, t));
            zh[2 * i..2 * i + 2].copy_from_slice(&hand_error(&sd, l, vl, &p, t - tau));
            for k in 0..2 * q {
                let r = rng.uniform(-1.0, 1.0);
                y[i * ub + 3 + k] = r;
                yh[i * hb + 2 + k] = r;
            }
            let mut e = [0.0; 2];
            uni.deviation(t, &y, i, &mut e);
            let want = &yh[i * hb..i * hb + 2];
            assert!((e[0] - want[0]).abs() < 1e-15 && (e[1] - want[1]).abs() < 1e-15);
        }
        let mut dy = vec![0.0; uni.dim()];
        let mut dyh = vec![0.0; hand.dim()];
        uni.rhs(t, &y, &z, &mut dy);
        hand.rhs(t, &yh, &zh, &mut dyh);
        for i in 0..agents {
            let (b, bh) = (i * ub, i * hb);
            let theta = y[b + 2];
            let eta = [
                dy[b] - l * theta.sin() * dy[b + 2],
                dy[b + 1] + l * theta.cos() * dy[b + 2],
            ];
            let want = [vl[0] + dyh[bh], vl[1] + dyh[bh + 1]];
            let scale = 1.0 + want[0].abs().max(want[1].abs());
            for c in 0..2 {
                // M^-1 then M: a few roundings of |nu| each (~1e-15 |nu|). The hand errors
                // here use std sin/cos, the model core-math's (1 ulp apart, times l), and
                // both round |p| <= 3: ~1e-15 per error, times the gain sums (< 3.5) and
                // the in-degree + 1 (<= 4) on the couplings: below 1.4e-14.
                let err = (eta[c] - want[c]).abs() / scale;
                assert!(
                    err < 2e-14,
                    "agent {i} eta'[{c}] {} vs {}: {err:e}",
                    eta[c],
                    want[c]
                );
            }
            for k in 0..2 * q {
                let (g, w) = (dy[b + 3 + k], dyh[bh + 2 + k]);
                assert!((g - w).abs() < 2e-14 * (1.0 + w.abs()), "agent {i} r'[{k}]");
            }
        }
    }
}

#[test]
fn unicycle_hand_follows_the_hand_position_model() {
    reproduces_the_hand_position_model(0.1, 11);
}

#[test]
fn unicycle_with_a_long_hand_follows_the_hand_position_model() {
    reproduces_the_hand_position_model(0.75, 12);
}

#[test]
fn unicycle_history_puts_the_hands_on_the_formation() {
    let s = spec(&unicycle_spec(0.1));
    let (net, uni) = build(&s);
    let mut y = vec![f64::NAN; uni.dim()];
    let mut e = [0.0; 2];
    for t in [-0.33, -0.1, 0.0] {
        uni.history(t, &mut y);
        for i in 0..uni.agents() {
            let b = i * 7;
            assert_eq!(y[b + 2], 0.0, "theta = 0");
            assert_eq!(&y[b + 3..b + 7], &[0.0; 4], "r = 0");
            // theta = 0: p_i = eta_i*(t) + offset - (l, 0).
            let p = net.positions()[i];
            let off = if i == 4 { [0.1, -0.05] } else { [0.0, 0.0] };
            assert!((y[b] - (0.04 * t + p[0] + off[0] - 0.1)).abs() < 1e-15);
            assert!((y[b + 1] - (0.03 * t + p[1] + off[1])).abs() < 1e-15);
            uni.deviation(t, &y, i, &mut e);
            assert!((e[0] - off[0]).abs() < 1e-15 && (e[1] - off[1]).abs() < 1e-15);
        }
    }
}

#[test]
fn unicycle_desired_formation_moves_with_the_leader() {
    // C1 for the unicycle: from the history (no offsets, no disturbance), the hands move at
    // v_l and the layers stay at rest, up to the rounding of p + l - l (~1e-16).
    let mut s = spec(&unicycle_spec(0.1));
    s.disturbances.clear();
    s.simulation.offsets.clear();
    let (_, uni) = build(&s);
    let t = 0.0;
    let mut y = vec![0.0; uni.dim()];
    let mut past = vec![0.0; uni.dim()];
    uni.history(t, &mut y);
    uni.history(t - uni.delay(t), &mut past);
    let z: Vec<f64> = uni.delayed_components().iter().map(|&k| past[k]).collect();
    let mut dy = vec![0.0; uni.dim()];
    uni.rhs(t, &y, &z, &mut dy);
    let l = 0.1;
    for i in 0..uni.agents() {
        let b = i * 7;
        // theta = 0: eta' = (p_x', p_y' + l theta').
        let eta = [dy[b], dy[b + 1] + l * dy[b + 2]];
        assert!((eta[0] - 0.04).abs() < 1e-15 && (eta[1] - 0.03).abs() < 1e-15);
        // theta = 0 means M = diag(1, l): v = v_l,x, Omega = v_l,y / l, so p_y' = 0.
        assert!((dy[b + 2] - 0.3).abs() < 1e-14 && dy[b + 1].abs() < 1e-15);
        for k in 3..7 {
            assert!(dy[b + k].abs() < 1e-15, "agent {i} r'");
        }
    }
}
