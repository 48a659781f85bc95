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

use std::ops::Range;

use crate::expr::Compiled;
use crate::sim::par;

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
        let (n, block) = (self.n, self.block);
        let gains: &Gains = &self.gains;
        let mut scratch = self.scratch.lock();
        let agents = self.agents;
        let links = self.links.as_ref();
        let reads = links.map_or(agents, |l| l.reads());
        // Neighbour form: psi(x_j* + e_j) now and delayed, once per agent (per read, with
        // per-link delays) and component.
        let (now_psi, delayed_psi) = scratch.split_at_mut(agents * n);
        let delayed_psi = &mut delayed_psi[..reads * n];
        if g.form == CouplingForm::Neighbour {
            if gains.any_instant {
                par::for_chunks(now_psi, par::AGENTS * n, |start, part| {
                    for (k, v) in part.iter_mut().enumerate() {
                        let (j, c) = ((start + k) / n, (start + k) % n);
                        *v = self.psi.eval(g.x_star[j * n + c] + y[j * block + c]);
                    }
                });
            }
            if gains.any_delayed {
                // Value r n + c is component c of read r: agent r with one delay, the read's
                // agent with per-link delays.
                par::for_chunks(delayed_psi, par::AGENTS * n, |start, part| {
                    for (k, v) in part.iter_mut().enumerate() {
                        let (r, c) = ((start + k) / n, (start + k) % n);
                        let a = links.map_or(r, |l| l.read_agent[r] as usize);
                        *v = self.psi.eval(g.x_star[a * n + c] + z[r * n + c]);
                    }
                });
            }
        }
        let (now_psi, delayed_psi) = (&*now_psi, &*delayed_psi);
        par::for_chunks(dy, par::AGENTS * block, |start, part| {
            let agents = start / block..(start + part.len()) / block;
            self.general_agents(g, t, y, z, (now_psi, delayed_psi), agents, part);
        });
    }

    /// [`ClosedLoop::general_rhs`] for the agents in `agents`, whose blocks of dy are `dy`
    /// (from the first's), given psi of the neighbour form now and delayed.
    #[allow(clippy::too_many_arguments)]
    fn general_agents(
        &self,
        g: &General,
        t: f64,
        y: &[f64],
        z: &[f64],
        (now_psi, delayed_psi): (&[f64], &[f64]),
        agents: Range<usize>,
        dy: &mut [f64],
    ) {
        let (n, q, block) = (self.n, self.q, self.block);
        let (offsets, cols) = self.graph.raw_parts();
        let gains: &Gains = &self.gains;
        let links = self.links.as_ref();
        let psi: &Psi = &self.psi;
        // The environment of f_i: (x, t) then x_i* + e_i.
        let mut env = vec![0.0; 2 + n];
        let first = agents.start;
        for i in agents {
            let base = i * block;
            let local = (i - first) * block;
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
                        local + c
                    } else {
                        local + n + (k - 1) * n + c
                    };
                    dy[slot] = h + next;
                }
                if let Some(groups) = &g.dynamics {
                    dy[local + c] += groups[g.group_of[i]][c].eval_env(&env);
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
