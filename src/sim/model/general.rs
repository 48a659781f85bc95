//! The general closed loop: custom dynamics f_i, weights w_ij and either coupling form, in
//! deviation coordinates e_i = x_i - x_i* around the desired solution x* (zero, the
//! verified equilibrium, or for weighted hand-position formations the desired positions):
//!
//! ```text
//! e_i'     = f_i(x_i* + e_i, t) + h_{i,0} + h_{i,0}^tau + r_{i,1} + d_i
//! h_{i,k}  = -a_k l_i e_i + b_k sum_j w_ij psi(arg_ij),   h_{i,k}^tau = c_k sum_j w_ij psi(arg_ij(t - tau))
//! arg_ij   = (x_j* - x_i*) + (e_j - e_i)   (difference)   or   x_j* + e_j   (neighbour)
//! ```
//!
//! The leader broadcasts each agent's desired state, so its term is -a_k l_i e_i. At an
//! equilibrium f_i(x_i*) + (b_0 + c_0) sum_j w_ij psi(arg_ij*) = 0, so e = 0 is at rest (up to
//! the equilibrium's rounding). For the neighbour form psi(x_j) is computed once per agent
//! and evaluation, and the sums are weighted sums of those values.

use crate::expr::Compiled;

use super::coupling::Gains;
use super::psi::Psi;
use super::ClosedLoop;
use crate::spec::CouplingForm;

/// The parts of a general closed loop.
#[derive(Clone, Debug)]
pub(super) struct General {
    pub form: CouplingForm,
    /// f_i per parameter group (n programs each); `None` for hand-position agents.
    pub dynamics: Option<Vec<Vec<Compiled>>>,
    /// Agent i's group in `dynamics`.
    pub group_of: Vec<usize>,
    /// x*, n per agent.
    pub x_star: Vec<f64>,
    /// w_ij per stored edge (`Csr` order); `None`: every weight 1.
    pub weights: Option<Vec<f64>>,
}

impl ClosedLoop {
    /// dy without the disturbances; y holds `[e_i, r_{i,1}, ..., r_{i,q}]` per agent, z the
    /// delayed e_i.
    pub(super) fn general_rhs(&self, g: &General, t: f64, y: &[f64], z: &[f64], dy: &mut [f64]) {
        let (n, q, block) = (self.n, self.q, self.block);
        let (offsets, cols) = self.graph.raw_parts();
        let gains: &Gains = &self.gains;
        let mut scratch = self.scratch.borrow_mut();
        let agents = self.agents;
        let links = self.links.as_ref();
        let reads = links.map_or(agents, |l| l.reads());
        // Neighbour form: psi(x_j* + e_j) now and delayed, once per agent (per read, with
        // per-link delays) and component.
        let (now_psi, delayed_psi, env) = {
            let (a, rest) = scratch.split_at_mut(agents * n);
            let (b, env) = rest.split_at_mut(reads * n);
            (a, b, env)
        };
        if g.form == CouplingForm::Neighbour {
            for j in 0..agents {
                for c in 0..n {
                    let x = g.x_star[j * n + c];
                    if gains.any_instant {
                        now_psi[j * n + c] = self.psi.eval(x + y[j * block + c]);
                    }
                    if gains.any_delayed && links.is_none() {
                        delayed_psi[j * n + c] = self.psi.eval(x + z[j * n + c]);
                    }
                }
            }
            if let (Some(l), true) = (links, gains.any_delayed) {
                for (r, &a) in l.read_agent.iter().enumerate() {
                    for c in 0..n {
                        let x = g.x_star[a as usize * n + c];
                        delayed_psi[r * n + c] = self.psi.eval(x + z[r * n + c]);
                    }
                }
            }
        }
        let psi: &Psi = &self.psi;
        for i in 0..agents {
            let base = i * block;
            let slots = offsets[i]..offsets[i + 1];
            if g.dynamics.is_some() {
                env[0] = 0.0;
                env[1] = t;
                for c in 0..n {
                    env[2 + c] = g.x_star[i * n + c] + y[base + c];
                }
            }
            for c in 0..n {
                let ei = y[base + c];
                let (sum, sum_tau) = match g.form {
                    CouplingForm::Neighbour => {
                        let js = &cols[slots.clone()];
                        let ws = g.weights.as_deref().map(|w| &w[slots.clone()]);
                        (
                            if gains.any_instant {
                                weighted_sum(js, ws, now_psi, n, c)
                            } else {
                                0.0
                            },
                            match (gains.any_delayed, links) {
                                (false, _) => 0.0,
                                (true, None) => weighted_sum(js, ws, delayed_psi, n, c),
                                (true, Some(l)) => {
                                    weighted_sum(&l.from[slots.clone()], ws, delayed_psi, n, c)
                                }
                            },
                        )
                    }
                    CouplingForm::Difference => {
                        let (mut sum, mut sum_tau) = (0.0, 0.0);
                        for s in slots.clone() {
                            let j = cols[s] as usize;
                            let w = g.weights.as_ref().map_or(1.0, |w| w[s]);
                            let offset = g.x_star[j * n + c] - g.x_star[i * n + c];
                            if gains.any_instant {
                                sum += w * psi.eval(offset + (y[j * block + c] - ei));
                            }
                            if gains.any_delayed {
                                // e_j - e_i at t - tau: the shared delay, or link s's own.
                                let (zj, zi) = match links {
                                    None => (z[j * n + c], z[i * n + c]),
                                    Some(l) => (
                                        z[l.from[s] as usize * n + c],
                                        z[l.own[s] as usize * n + c],
                                    ),
                                };
                                sum_tau += w * psi.eval(offset + (zj - zi));
                            }
                        }
                        (sum, sum_tau)
                    }
                };
                let lead = if self.leader[i] { -ei } else { 0.0 };
                for k in 0..=q {
                    let h = gains.leader[k] * lead
                        + gains.instant[k] * sum
                        + gains.delayed[k] * sum_tau;
                    let next = if k < q { y[base + n + k * n + c] } else { 0.0 };
                    let slot = if k == 0 {
                        base + c
                    } else {
                        base + n + (k - 1) * n + c
                    };
                    dy[slot] = h + next;
                }
                if let Some(groups) = &g.dynamics {
                    dy[base + c] += groups[g.group_of[i]][c].eval_env(env);
                }
            }
        }
    }
}

/// sum_s w_s v[j_s n + c] over the links in their order (every w_s = 1 without weights; the
/// same additions in the same order as a loop, so the same bits).
#[inline]
fn weighted_sum(js: &[u32], ws: Option<&[f64]>, v: &[f64], n: usize, c: usize) -> f64 {
    match ws {
        Some(w) => js
            .iter()
            .zip(w)
            .fold(0.0, |acc, (&j, &w)| acc + w * v[j as usize * n + c]),
        None => js.iter().fold(0.0, |acc, &j| acc + v[j as usize * n + c]),
    }
}
