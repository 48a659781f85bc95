//! The hand-position model in error coordinates: e_i' = u_i + d_i (f_i = v_l cancels against
//! x_i*' = v_l), r_{i,k}' as in the protocol.

use super::coupling::{couple, Errors, Layout, LinkPlaces};
use super::psi::Psi;
use super::ClosedLoop;

impl ClosedLoop {
    /// dy without the disturbances: y holds `[e_i, r_{i,1}, ..., r_{i,q}]` per agent, z the
    /// delayed e_i.
    pub(super) fn hand_rhs(&self, y: &[f64], z: &[f64], dy: &mut [f64]) {
        let errors = Errors {
            now: y,
            now_stride: self.block,
            delayed: z,
            delayed_stride: self.n,
            links: self.link_places(),
        };
        let layout = Layout {
            n: self.n,
            q: self.q,
            block: self.block,
            first_layer: self.n,
        };
        self.couple_with(errors, layout, y, dy);
    }

    /// Where each link's delayed arguments are, with per-link delays.
    pub(super) fn link_places(&self) -> Option<LinkPlaces<'_>> {
        self.links.as_ref().map(|l| LinkPlaces {
            from: &l.from,
            own: &l.own,
        })
    }

    /// Runs the coupling pass with psi monomorphised for its specialised form.
    pub(super) fn couple_with(&self, e: Errors<'_>, layout: Layout, y: &[f64], dy: &mut [f64]) {
        let (graph, leader, gains) = (&self.graph, &self.leader[..], &self.gains);
        match &self.psi {
            Psi::Linear(k) => {
                let k = *k;
                couple(graph, leader, gains, |x| k * x, e, layout, y, dy);
            }
            Psi::Tanh(k) => {
                let k = *k;
                couple(
                    graph,
                    leader,
                    gains,
                    |x| core_math::tanh(k * x),
                    e,
                    layout,
                    y,
                    dy,
                );
            }
            Psi::General(c) => couple(graph, leader, gains, |x| c.eval(x, 0.0), e, layout, y, dy),
        }
    }

    /// e_i = offset_i (0 by default), r = 0, at every history time.
    pub(super) fn hand_history(&self, y: &mut [f64]) {
        y.fill(0.0);
        for (i, offset) in &self.offsets {
            y[i * self.block..][..self.n].copy_from_slice(offset);
        }
    }
}
