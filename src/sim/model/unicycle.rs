//! The unicycle, feedback-linearised at its hand (the seed's Section 5):
//! eta_i = p_i + l (cos theta_i, sin theta_i), (v_i, Omega_i) = M(theta_i)^-1 nu_i with
//! M = [[cos, -l sin], [sin, l cos]], so that eta_i' = nu_i + d_i.

use super::coupling::{Errors, Layout};
use super::ClosedLoop;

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
        let mut scratch = self.scratch.borrow_mut();
        let (now, rest) = scratch.split_at_mut(2 * agents);
        let (delayed, rest) = rest.split_at_mut(2 * reads);
        let (trig, taus) = rest.split_at_mut(2 * agents);
        for i in 0..agents {
            let s = &y[i * self.block..][..3];
            let (sin, cos) = core_math::sincos(s[2]);
            trig[2 * i] = cos;
            trig[2 * i + 1] = sin;
            let star = self.desired_pair(t, i);
            now[2 * i] = s[0] + l * cos - star[0];
            now[2 * i + 1] = s[1] + l * sin - star[1];
        }
        match &self.links {
            None => {
                let past = t - self.delay(t);
                for i in 0..agents {
                    let e = self.hand_error(past, i, &z[3 * i..3 * i + 3]);
                    delayed[2 * i] = e[0];
                    delayed[2 * i + 1] = e[1];
                }
            }
            // Read r is agent read_agent[r] at t - tau_k(t), k its delay.
            Some(links) => {
                for (tau, f) in taus.iter_mut().zip(&links.taus) {
                    *tau = f.at(t);
                }
                for (r, (&a, &k)) in links.read_agent.iter().zip(&links.read_delay).enumerate() {
                    let past = t - taus[k as usize];
                    let e = self.hand_error(past, a as usize, &z[3 * r..3 * r + 3]);
                    delayed[2 * r] = e[0];
                    delayed[2 * r + 1] = e[1];
                }
            }
        }
        let errors = Errors {
            now,
            now_stride: 2,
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
        for i in 0..agents {
            let base = i * self.block;
            let nu = [vx + dy[base], vy + dy[base + 1]];
            let (cos, sin) = (trig[2 * i], trig[2 * i + 1]);
            // M^-1 = [[cos, sin], [-sin / l, cos / l]] (det M = l > 0).
            let v = cos * nu[0] + sin * nu[1];
            let omega = (cos * nu[1] - sin * nu[0]) / l;
            dy[base] = v * cos;
            dy[base + 1] = v * sin;
            dy[base + 2] = omega;
        }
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
