//! What an observer sees of one accepted step.

use super::tableau::{dense_coefficients, dense_eval, E};

/// The 4th-order continuous extension of one component over one step
/// ([`StepView::interpolant`]).
#[derive(Clone, Copy, Debug)]
pub struct Interpolant {
    t_prev: f64,
    h: f64,
    r: [f64; 5],
}

impl Interpolant {
    /// The component at s in [t_prev, t] (outside, it extrapolates).
    #[inline]
    pub fn at(&self, s: f64) -> f64 {
        dense_eval((s - self.t_prev) / self.h, self.r)
    }

    /// Whether the component is constant over the step (every coefficient but the value at
    /// the start is 0): [`Interpolant::at`] then gives that value at every s in the step.
    pub fn is_constant(&self) -> bool {
        self.r[1..].iter().all(|&r| r == 0.0)
    }
}

/// One accepted step [t_prev, t] with its continuous extension, borrowed from the integrator
/// until its next step.
pub struct StepView<'a> {
    pub(super) t_prev: f64,
    pub(super) t: f64,
    pub(super) y_prev: &'a [f64],
    pub(super) y: &'a [f64],
    /// The stages k_1..k_7 of the step (k_7 = f(t, y)).
    pub(super) k: &'a [Vec<f64>; 7],
}

impl StepView<'_> {
    /// Start of the step.
    pub fn t_prev(&self) -> f64 {
        self.t_prev
    }

    /// End of the step.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// The step size t - t_prev.
    pub fn h(&self) -> f64 {
        self.t - self.t_prev
    }

    /// y(t), all components.
    pub fn y(&self) -> &[f64] {
        self.y
    }

    /// y(t_prev), all components.
    pub fn y_prev(&self) -> &[f64] {
        self.y_prev
    }

    /// The 4th-order continuous extension y(s), all components, for s in [t_prev, t]
    /// (outside, it extrapolates). `out` has `y().len()` entries.
    ///
    /// # Panics
    /// If `out` is shorter than the state.
    pub fn dense(&self, s: f64, out: &mut [f64]) {
        assert!(
            out.len() >= self.y.len(),
            "dense: output shorter than the state"
        );
        for (i, o) in out[..self.y.len()].iter_mut().enumerate() {
            *o = self.dense_component(s, i);
        }
    }

    /// Component i of the continuous extension at s in [t_prev, t].
    ///
    /// # Panics
    /// If i is not a component index.
    pub fn dense_component(&self, s: f64, i: usize) -> f64 {
        self.interpolant(i).at(s)
    }

    /// The continuous extension of component i over the step, its coefficients computed
    /// once: [`Interpolant::at`] gives what [`StepView::dense_component`] does, bit for bit,
    /// at a fraction of the cost when a component is evaluated at several times.
    ///
    /// # Panics
    /// If i is not a component index.
    pub fn interpolant(&self, i: usize) -> Interpolant {
        let h = self.h();
        let k = self.k;
        let ki = [
            k[0][i], k[1][i], k[2][i], k[3][i], k[4][i], k[5][i], k[6][i],
        ];
        Interpolant {
            t_prev: self.t_prev,
            h,
            r: dense_coefficients(h, self.y_prev[i], self.y[i], ki),
        }
    }

    /// Component i of the step's local error estimate, h sum_j e_j k_j with e = b - b_hat:
    /// the difference of the 5th- and embedded 4th-order solutions, the estimate the step-size
    /// controller accepted the step on (it estimates the error of the 4th-order solution, so
    /// it over-estimates that of the 5th-order one the integrator continues with).
    ///
    /// # Panics
    /// If i is not a component index.
    pub fn local_error(&self, i: usize) -> f64 {
        let k = self.k;
        self.h()
            * (E[0] * k[0][i]
                + E[2] * k[2][i]
                + E[3] * k[3][i]
                + E[4] * k[4][i]
                + E[5] * k[5][i]
                + E[6] * k[6][i])
    }
}
