//! The DC grid of `examples/dc-grid.toml` as the test writes it from DESIGN.md (see the parent
//! module): its numbers, the check that the file holds them bit for bit, the closed loop in
//! deviations for the reference, and the blocks of Proposition 1 as dense matrices.

use crate::util::load;
use nalgebra::{DMatrix, SymmetricEigen};

/// The grid: 5 terminals on a ring, each hearing both neighbours.
#[derive(Clone, Debug)]
pub struct Grid {
    /// g_i of f_i = -g_i x_i.
    pub g: [f64; 5],
    /// The links (i, j), terminal i hearing terminal j, in the file's edge order.
    pub links: [(usize, usize); 10],
    /// w_ij per link.
    pub weights: [f64; 10],
    /// tau_ij per link in microseconds (whole milliseconds in the file; the reference's step
    /// divides them).
    pub delays_us: [u32; 10],
    /// l_i: whether terminal i hears the nominal voltage (the leader).
    pub hears: [bool; 5],
    /// a_0..a_2, b_0..b_2, c_0..c_2.
    pub leader: [f64; 3],
    pub instant: [f64; 3],
    pub delayed: [f64; 3],
    /// The disturbed terminal and d(t) = step + ramp t + amplitude e^{-t/decay} sin(omega t).
    pub disturbed: usize,
    pub step: f64,
    pub ramp: f64,
    pub amplitude: f64,
    pub decay: f64,
    pub omega: f64,
    /// The history's deviations e_i(s), s <= 0.
    pub offsets: [f64; 5],
    pub horizon: f64,
    /// alpha_1, alpha_2 of the file's fixed transform.
    pub transform: [f64; 2],
}

impl Grid {
    /// `examples/dc-grid.toml`.
    pub fn example() -> Grid {
        Grid {
            g: [0.2, 0.1, 0.15, 0.1, 0.12],
            links: [
                (0, 1),
                (0, 4),
                (1, 0),
                (1, 2),
                (2, 1),
                (2, 3),
                (3, 2),
                (3, 4),
                (4, 3),
                (4, 0),
            ],
            weights: [
                0.05, 0.055, 0.05, 0.04, 0.04, 0.06, 0.06, 0.045, 0.045, 0.055,
            ],
            delays_us: [
                43_000, 127_000, 61_000, 275_000, 188_000, 19_000, 232_000, 96_000, 154_000,
                211_000,
            ],
            hears: [true; 5],
            leader: [3.5, 3.6, 1.5],
            instant: [1.0, 0.0, 0.0],
            delayed: [0.3, 0.15, 0.05],
            disturbed: 2,
            step: 0.05,
            ramp: 0.01,
            amplitude: 0.2,
            decay: 4.0,
            omega: 3.0,
            offsets: [0.02, 0.0, 0.0, -0.03, 0.0],
            horizon: 40.0,
            transform: [-0.64, -1.55],
        }
    }

    /// tau of link l in seconds: the double nearest us/10^6 (a correctly rounded quotient of
    /// exact integers, so the double the decimal in the file parses to).
    pub fn delay(&self, l: usize) -> f64 {
        f64::from(self.delays_us[l]) / 1e6
    }

    /// The largest delay and its link.
    pub fn tau_max(&self) -> (f64, usize) {
        let l = (0..10).max_by_key(|&l| self.delays_us[l]).expect("links");
        (self.delay(l), l)
    }

    /// S_i = sum_j w_ij.
    pub fn line_sum(&self, i: usize) -> f64 {
        self.links
            .iter()
            .zip(&self.weights)
            .filter(|((a, _), _)| *a == i)
            .map(|(_, w)| w)
            .sum()
    }

    /// d(t) on the disturbed terminal, t >= 0.
    pub fn disturbance(&self, t: f64) -> f64 {
        self.step
            + self.ramp * t
            + self.amplitude * (-t / self.decay).exp() * (self.omega * t).sin()
    }

    /// Asserts that the file at `path` is this grid: edges, weights, delays, leader links,
    /// dynamics and parameters, gains, coupling, disturbance, offsets, horizon and transform.
    pub fn matches(&self, path: &str) {
        use scalecert::spec::{
            CouplingForm, Delay, Desired, LeaderLinks, Norm, ParameterValues, TopologyKind,
            TransformChoice,
        };
        let spec = load(path, &[]);
        assert_eq!(spec.dimension, 1, "{path}: dimension");
        let TopologyKind::Edges { agents, edges } = &spec.topology.kind else {
            panic!("{path}: an edge list");
        };
        assert_eq!(*agents, 5, "{path}: terminals");
        assert_eq!(edges.as_slice(), self.links.as_slice(), "{path}: edges");
        let weights = spec.topology.weights.as_ref().expect("weights");
        same(path, "weights", weights, &self.weights);
        let d = spec.topology.delays.as_ref().expect("per-link delays");
        assert_eq!(d.links.as_slice(), self.links.as_slice(), "{path}: links");
        assert_eq!(d.file, None, "{path}: inline delays");
        let taus: Vec<f64> = d
            .delays
            .iter()
            .map(|x| match x {
                Delay::Constant(v) => *v,
                Delay::Varying { .. } => panic!("{path}: constant delays"),
            })
            .collect();
        let mine: Vec<f64> = (0..10).map(|l| self.delay(l)).collect();
        same(path, "delays", &taus, &mine);
        assert!(
            self.hears.iter().all(|&l| l),
            "the example's terminals all hear the leader"
        );
        assert_eq!(spec.topology.leader, LeaderLinks::All, "{path}: leader");
        let custom = spec.agent.custom().expect("custom agents");
        assert_eq!(custom.dynamics.len(), 1);
        assert_eq!(
            custom.dynamics[0].to_string().replace("<param 0>", "g"),
            "-g*x1",
            "{path}: dynamics"
        );
        assert_eq!(custom.parameters.len(), 1, "{path}: one parameter");
        let ParameterValues::PerAgent(g) = &custom.parameters[0].values else {
            panic!("{path}: g per terminal");
        };
        same(path, "g", g, &self.g);
        assert_eq!(custom.desired, Desired::Zero, "{path}: desired");
        assert_eq!(custom.state_box, None, "{path}: global");
        let p = &spec.protocol;
        assert_eq!(p.layers, 2, "{path}: layers");
        assert_eq!(p.coupling_form, CouplingForm::Difference, "{path}: form");
        assert_eq!(p.coupling.to_string(), "x", "{path}: coupling");
        same(path, "leader gains", &p.leader_gains, &self.leader);
        same(path, "instant gains", &p.instant_gains, &self.instant);
        same(path, "delayed gains", &p.delayed_gains, &self.delayed);
        assert_eq!(spec.disturbances.len(), 1, "{path}: one disturbance");
        let dist = &spec.disturbances[0];
        assert_eq!(dist.agent, self.disturbed, "{path}: disturbed terminal");
        let poly: Vec<f64> = dist.polynomial.iter().map(|v| v[0]).collect();
        same(path, "polynomial", &poly, &[self.step, self.ramp]);
        let residual: Vec<String> = dist.residual.iter().map(|e| e.to_string()).collect();
        assert_eq!(residual, ["0.2*exp(-t/4)*sin(3*t)"], "{path}: residual");
        let mut offsets = [0.0; 5];
        for (i, v) in &spec.simulation.offsets {
            offsets[*i] = v[0];
        }
        same(path, "offsets", &offsets, &self.offsets);
        same(path, "horizon", &[spec.simulation.horizon], &[self.horizon]);
        assert_eq!(spec.certificate.norm, Norm::Two, "{path}: norm");
        assert_eq!(
            spec.certificate.transform,
            TransformChoice::Fixed(self.transform.to_vec()),
            "{path}: transform"
        );
    }

    /// The closed loop in deviations, y = [e_i, r_{i,1}, r_{i,2}] per terminal, `z[l]` =
    /// (e_j, e_i) of link l = (i, j) at t - tau_l:
    ///
    /// ```text
    /// e_i'     = -g_i e_i - a_0 l_i e_i + b_0 L_i + c_0 L_i^tau + r_{i,1} + d_i
    /// r_{i,1}' = -a_1 l_i e_i + b_1 L_i + c_1 L_i^tau + r_{i,2}
    /// r_{i,2}' = -a_2 l_i e_i + b_2 L_i + c_2 L_i^tau
    /// L_i = sum_j w_ij (e_j - e_i),   L_i^tau = sum_j w_ij (e_j - e_i)(t - tau_ij)
    /// ```
    pub fn rhs(&self, t: f64, y: &[f64], z: &[(f64, f64)], dy: &mut [f64]) {
        let mut now = [0.0; 5];
        let mut late = [0.0; 5];
        for (l, &(i, j)) in self.links.iter().enumerate() {
            now[i] += self.weights[l] * (y[3 * j] - y[3 * i]);
            late[i] += self.weights[l] * (z[l].0 - z[l].1);
        }
        for i in 0..5 {
            let e = y[3 * i];
            let lead = if self.hears[i] { -e } else { 0.0 };
            let h = |k: usize| {
                self.leader[k] * lead + self.instant[k] * now[i] + self.delayed[k] * late[i]
            };
            let d = if i == self.disturbed {
                self.disturbance(t)
            } else {
                0.0
            };
            dy[3 * i] = -self.g[i] * e + h(0) + y[3 * i + 1] + d;
            dy[3 * i + 1] = h(1) + y[3 * i + 2];
            dy[3 * i + 2] = h(2);
        }
    }

    /// The blocks of the seed's eq. (4) for terminal i, from the partial derivatives of the
    /// protocol (psi(x) = x, slope 1): A_bar_ii, then (j, A_bar_ij) and (j, B_bar_ij) for
    /// every j, B_bar_ii included.
    ///
    /// ```text
    /// A_bar_ii = [[-g_i + dh_0/dx_i, 1, 0], [dh_1/dx_i, 0, 1], [dh_2/dx_i, 0, 0]],  dh_k/dx_i = -a_k l_i - b_k S_i
    /// A_bar_ij = [dh_k/dx_j] in the first column,  dh_k/dx_j = b_k w_ij
    /// B_bar_ii = [-c_k S_i],  B_bar_ij = [c_k w_ij]  in the first column
    /// ```
    pub fn blocks(&self, i: usize) -> (DMatrix<f64>, Vec<DMatrix<f64>>, Vec<DMatrix<f64>>) {
        let s = self.line_sum(i);
        let column = |v: [f64; 3]| {
            let mut m = DMatrix::<f64>::zeros(3, 3);
            for k in 0..3 {
                m[(k, 0)] = v[k];
            }
            m
        };
        let lead = if self.hears[i] { 1.0 } else { 0.0 };
        let mut a = column([0, 1, 2].map(|k| -lead * self.leader[k] - self.instant[k] * s));
        a[(0, 0)] -= self.g[i];
        a[(0, 1)] = 1.0;
        a[(1, 2)] = 1.0;
        let mut off = Vec::new();
        let mut delayed = vec![column(self.delayed.map(|c| -c * s))];
        for (l, &(k, _)) in self.links.iter().enumerate() {
            if k == i {
                let w = self.weights[l];
                off.push(column(self.instant.map(|b| b * w)));
                delayed.push(column(self.delayed.map(|c| c * w)));
            }
        }
        (a, off, delayed)
    }

    /// (C2_i, C3_i) at the transform alpha, the 2-norm: mu_2 from nalgebra's symmetric
    /// eigenvalues, the norms from its singular values, T^-1 by its LU.
    pub fn conditions(&self, i: usize, alpha: [f64; 2]) -> (f64, f64) {
        let (t, ti) = transform(alpha);
        let (a, off, delayed) = self.blocks(i);
        let c2 = mu2(&(&t * a * &ti)) + off.iter().map(|m| norm2(&(&t * m * &ti))).sum::<f64>();
        let c3 = delayed.iter().map(|m| norm2(&(&t * m * &ti))).sum::<f64>();
        (c2, c3)
    }
}

/// T = [[1, alpha_1, 0], [0, 1, alpha_2], [0, 0, 1]] and its inverse by nalgebra's LU.
pub fn transform(alpha: [f64; 2]) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut t = DMatrix::<f64>::identity(3, 3);
    t[(0, 1)] = alpha[0];
    t[(1, 2)] = alpha[1];
    let ti = t.clone().lu().try_inverse().expect("T invertible");
    (t, ti)
}

/// mu_2(M), the largest eigenvalue of (M + M^T)/2.
pub fn mu2(m: &DMatrix<f64>) -> f64 {
    SymmetricEigen::new((m + m.transpose()) * 0.5)
        .eigenvalues
        .max()
}

/// ||M||_2, the largest singular value.
pub fn norm2(m: &DMatrix<f64>) -> f64 {
    m.clone().svd(false, false).singular_values.max()
}

/// The file's numbers are the test's, bit for bit (the same decimals, correctly rounded).
fn same(path: &str, what: &str, got: &[f64], want: &[f64]) {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(
        bits(got),
        bits(want),
        "{path}: {what} {got:?}, the test has {want:?}"
    );
}
