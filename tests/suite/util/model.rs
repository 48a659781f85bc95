//! Helpers shared by the model tests: specs from TOML text, a seeded generator, and an
//! independent reference of the closed loop written in absolute coordinates from DESIGN.md's
//! formulas (explicit offsets delta_li = -p_i*, delta_ji = p_j* - p_i*, the leader at
//! x_l(t) = v_l t, t^m by `powi`), with psi and the residuals w_i passed in as closures the
//! test writes in closed form (tanh, the identity, a saturation, ...), so that it shares
//! neither the error-coordinate shortcut nor any evaluation of the spec's expressions
//! (`Expr::eval`, the specialised psi) with the library.

use scalecert::network::Network;
use scalecert::sim::{ClosedLoop, ModelOptions};
use scalecert::spec::{parse, Spec};

pub fn spec(src: &str) -> Spec {
    match parse(src, "test.toml", &[]) {
        Ok(s) => s,
        Err(d) => panic!("test spec rejected: {d:#?}\n{src}"),
    }
}

pub fn build(spec: &Spec) -> (Network, ClosedLoop) {
    let net = Network::build(&spec.topology).expect("test network builds");
    let model = ClosedLoop::new(spec, &net, &ModelOptions::default()).expect("model fits");
    (net, model)
}

/// splitmix64: a fixed seed gives the same numbers on every run and platform.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }

    pub fn vec(&mut self, len: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..len).map(|_| self.uniform(lo, hi)).collect()
    }
}

/// p_i* with n entries: the network's position, cut or padded with zeros.
pub fn offset(net: &Network, i: usize, n: usize) -> Vec<f64> {
    (0..n)
        .map(|c| net.positions()[i].get(c).copied().unwrap_or(0.0))
        .collect()
}

/// The closed forms the reference evaluates: psi(v), and w_i(t) component c as
/// `residual(i, c, t)`.
pub struct ClosedForms<'a> {
    pub psi: &'a dyn Fn(f64) -> f64,
    pub residual: &'a dyn Fn(usize, usize, f64) -> f64,
}

/// The reference right-hand side in absolute coordinates. `x[i]` = x_i(t), `xd[i]` =
/// x_i(t - tau), `r[i][k - 1]` = r_{i,k}. Returns (x_i', r_{i,k}').
pub fn reference(
    spec: &Spec,
    net: &Network,
    forms: &ClosedForms<'_>,
    t: f64,
    x: &[Vec<f64>],
    xd: &[Vec<f64>],
    r: &[Vec<Vec<f64>>],
) -> (Vec<Vec<f64>>, Vec<Vec<Vec<f64>>>) {
    let n = spec.dimension;
    let p = &spec.protocol;
    let q = p.layers;
    let vl = &spec.simulation.leader_velocity;
    let psi = forms.psi;
    let mut dx = Vec::new();
    let mut dr = Vec::new();
    for i in 0..net.agents() {
        let pi = offset(net, i, n);
        // h[k][c] = h_{i,k} + h_{i,k}^tau, component c.
        let mut h = vec![vec![0.0; n]; q + 1];
        for c in 0..n {
            let xl = vl[c] * t;
            let delta_li = -pi[c];
            let lead = if net.hears_leader(i) {
                xl - x[i][c] - delta_li
            } else {
                0.0
            };
            let mut sum = 0.0;
            let mut sum_tau = 0.0;
            for &j in net.graph().neighbours(i) {
                let j = j as usize;
                let delta_ji = offset(net, j, n)[c] - pi[c];
                sum += psi(x[j][c] - x[i][c] - delta_ji);
                sum_tau += psi(xd[j][c] - xd[i][c] - delta_ji);
            }
            for (k, hk) in h.iter_mut().enumerate() {
                hk[c] = p.leader_gains[k] * lead
                    + p.instant_gains[k] * sum
                    + p.delayed_gains[k] * sum_tau;
            }
        }
        let d = disturbance(spec, forms, i, t);
        let xi: Vec<f64> = (0..n)
            .map(|c| vl[c] + h[0][c] + if q > 0 { r[i][0][c] } else { 0.0 } + d[c])
            .collect();
        let ri: Vec<Vec<f64>> = (1..=q)
            .map(|k| {
                (0..n)
                    .map(|c| h[k][c] + if k < q { r[i][k][c] } else { 0.0 })
                    .collect()
            })
            .collect();
        dx.push(xi);
        dr.push(ri);
    }
    (dx, dr)
}

/// d_i(t): the spec's polynomial coefficients by powi, the residual from `forms`.
pub fn disturbance(spec: &Spec, forms: &ClosedForms<'_>, i: usize, t: f64) -> Vec<f64> {
    let n = spec.dimension;
    let mut d = vec![0.0; n];
    for dist in spec.disturbances.iter().filter(|d| d.agent == i) {
        for (c, dc) in d.iter_mut().enumerate() {
            for (m, dbar) in dist.polynomial.iter().enumerate() {
                *dc += dbar[c] * t.powi(m as i32);
            }
            if c < dist.residual.len() {
                *dc += (forms.residual)(i, c, t);
            }
        }
    }
    d
}
