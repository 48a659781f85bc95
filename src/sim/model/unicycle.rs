//! The unicycle, feedback-linearised at its hand (the seed's Section 5):
//! eta_i = p_i + l (cos theta_i, sin theta_i), (v_i, Omega_i) = M(theta_i)^-1 nu_i with
//! M = [[cos, -l sin], [sin, l cos]], so that eta_i' = nu_i + d_i.

use super::coupling::{Errors, Layout};
use super::ClosedLoop;
use crate::sim::par;

impl ClosedLoop {
    /// The hand error eta_i - eta_i*(t) of agent i from its `[p_x, p_y, theta]`.
    pub(super) fn hand_error(&self, t: f64, i: usize, s: &[f64]) -> [f64; 2] {
        let l = self
            .hand_offset()
            .expect("internal: hand_error of a unicycle");
        let (sin, cos) = core_math::sincos(s[2]);
        let hand = [s[0] + l * cos, s[1] + l * sin];
        let mut star = [0.0; 2];
        self.desired(t, i, &mut star);
        [hand[0] - star[0], hand[1] - star[1]]
    }

    /// dy without the disturbances: y holds `[p_x, p_y, theta, r_{i,1}, ..., r_{i,q}]` per
    /// agent, z the delayed `[p_x, p_y, theta]`. The couplings act on the hand errors, which
    /// equal the absolute arguments eta_j - eta_i - delta_ji and eta_l - eta_i - delta_li
    /// (negated) exactly in real arithmetic.
    pub(super) fn unicycle_rhs(&self, t: f64, l: f64, y: &[f64], z: &[f64], dy: &mut [f64]) {
        let agents = self.agents;
        let reads = self.links.as_ref().map_or(agents, |r| r.reads());
        let mut scratch = self.scratch.lock();
        // Per agent [hand error (2) | cos, sin of theta], then the delayed hand errors (2 per
        // read), then tau_k(t) per distinct delay.
        let (now, rest) = scratch.split_at_mut(4 * agents);
        let (delayed, taus) = rest.split_at_mut(2 * reads);
        par::for_chunks(now, 4 * par::AGENTS, |start, part| {
            for (k, a) in part.chunks_exact_mut(4).enumerate() {
                let i = start / 4 + k;
                let s = &y[i * self.block..][..3];
                let (sin, cos) = core_math::sincos(s[2]);
                let star = self.desired_pair(t, i);
                a[0] = s[0] + l * cos - star[0];
                a[1] = s[1] + l * sin - star[1];
                a[2] = cos;
                a[3] = sin;
            }
        });
        match &self.links {
            None => {
                let past = t - self.delay(t);
                par::for_chunks(delayed, 2 * par::AGENTS, |start, part| {
                    for (k, d) in part.chunks_exact_mut(2).enumerate() {
                        let i = start / 2 + k;
                        d.copy_from_slice(&self.hand_error(past, i, &z[3 * i..3 * i + 3]));
                    }
                });
            }
            // Read r is agent read_agent[r] at t - tau_k(t), k its delay.
            Some(links) => {
                for (tau, f) in taus.iter_mut().zip(&links.taus) {
                    *tau = f.at(t);
                }
                let taus = &*taus;
                par::for_chunks(delayed, 2 * par::AGENTS, |start, part| {
                    for (k, d) in part.chunks_exact_mut(2).enumerate() {
                        let r = start / 2 + k;
                        let (a, delay) = (links.read_agent[r], links.read_delay[r]);
                        let past = t - taus[delay as usize];
                        d.copy_from_slice(&self.hand_error(past, a as usize, &z[3 * r..3 * r + 3]));
                    }
                });
            }
        }
        let errors = Errors {
            now,
            now_stride: 4,
            delayed,
            delayed_stride: 2,
            links: self.link_places(),
        };
        let layout = Layout {
            n: 2,
            q: self.q,
            block: self.block,
            first_layer: 3,
        };
        self.couple_with(errors, layout, y, dy);
        // dy[base..base + 2] holds h_{i,0} + h_{i,0}^tau + r_{i,1}; add v_l and linearise.
        let (vx, vy) = (self.leader_velocity[0], self.leader_velocity[1]);
        let now = &*now;
        par::for_chunks(dy, par::AGENTS * self.block, |start, part| {
            for (k, d) in part.chunks_exact_mut(self.block).enumerate() {
                let i = start / self.block + k;
                let nu = [vx + d[0], vy + d[1]];
                let (cos, sin) = (now[4 * i + 2], now[4 * i + 3]);
                // M^-1 = [[cos, sin], [-sin / l, cos / l]] (det M = l > 0).
                let v = cos * nu[0] + sin * nu[1];
                let omega = (cos * nu[1] - sin * nu[0]) / l;
                d[0] = v * cos;
                d[1] = v * sin;
                d[2] = omega;
            }
        });
    }

    /// eta_i*(t) for the plane.
    pub(super) fn desired_pair(&self, t: f64, i: usize) -> [f64; 2] {
        let mut star = [0.0; 2];
        self.desired(t, i, &mut star);
        star
    }

    /// Hands at eta_i*(t) + offset_i with theta = 0 (so p_i = eta_i* + offset_i - (l, 0)),
    /// r = 0.
    pub(super) fn unicycle_history(&self, t: f64, l: f64, y: &mut [f64]) {
        y.fill(0.0);
        for i in 0..self.agents {
            let star = self.desired_pair(t, i);
            let base = i * self.block;
            y[base] = star[0] - l;
            y[base + 1] = star[1];
        }
        for (i, offset) in &self.offsets {
            let base = i * self.block;
            y[base] += offset[0];
            y[base + 1] += offset[1];
        }
    }
}
