//! The four closed loops of the general-network examples in deviation coordinates, written
//! from DESIGN.md (see the parent module's documentation), and the checks that the example
//! files describe them.

use crate::util::load;

/// A closed loop in deviation coordinates, written by the test from DESIGN.md. The state
/// holds `block()` entries per agent, `[e_i (n), r_{i,1} (n), ..., r_{i,q} (n)]`; z the e_i
/// at t - tau.
pub trait Loop {
    fn agents(&self) -> usize;
    fn n(&self) -> usize;
    fn block(&self) -> usize;
    fn delay(&self) -> f64;
    fn horizon(&self) -> f64;
    fn rhs(&self, t: f64, y: &[f64], z: &[f64], dy: &mut [f64]);
}

/// A Hopfield chain: neuron i hears i - 1 and i - 2 with weight `weight`.
#[derive(Clone)]
pub struct Hopfield {
    pub neurons: usize,
    pub c: f64,
    pub u: f64,
    pub weight: f64,
    pub delay: f64,
    pub horizon: f64,
    /// x*, by forward substitution.
    pub x_star: Vec<f64>,
}

impl Hopfield {
    pub fn new(c: f64, u: f64) -> Hopfield {
        let mut h = Hopfield {
            neurons: 50,
            c,
            u,
            weight: 15.0,
            delay: 0.2,
            horizon: 40.0,
            x_star: Vec::new(),
        };
        // c x_i* = u + sum_{j in N_i} w tanh(x_j*), every j < i: one pass, in order.
        let mut x = vec![0.0_f64; h.neurons];
        for i in 0..h.neurons {
            let s: f64 = h.heard(i).map(|j| h.weight * x[j].tanh()).sum();
            x[i] = (u + s) / c;
        }
        h.x_star = x;
        h
    }

    /// `examples/hopfield-chain.toml`: c = 32 above the row sums 30, u = 0.5.
    pub fn certified() -> Hopfield {
        Hopfield::new(32.0, 0.5)
    }

    /// `examples/hopfield-chain-growing.toml`: c = 25 below the row sums, u = 0 (x* = 0).
    pub fn growing() -> Hopfield {
        Hopfield::new(25.0, 0.0)
    }

    /// The neurons i hears: i - 1 and i - 2 where they exist.
    fn heard(&self, i: usize) -> impl Iterator<Item = usize> {
        (1..=2).filter_map(move |k| i.checked_sub(k))
    }

    /// Asserts that the example at `path` is this chain: the edges and weights, the dynamics
    /// and parameters, the protocol, the disturbance and the horizon.
    pub fn matches(&self, path: &str) {
        use scalecert::spec::{CouplingForm, Delay, Desired, LeaderLinks, TopologyKind};
        let spec = load(path, &[]);
        assert_eq!(spec.dimension, 1, "{path}: dimension");
        let TopologyKind::Edges { agents, edges } = &spec.topology.kind else {
            panic!("{path}: an edge list");
        };
        assert_eq!(*agents, self.neurons, "{path}: neurons");
        let mut want: Vec<(usize, usize)> = (0..self.neurons)
            .flat_map(|i| self.heard(i).map(move |j| (i, j)))
            .collect();
        let mut got = edges.clone();
        want.sort_unstable();
        got.sort_unstable();
        assert_eq!(got, want, "{path}: edges");
        let weights = spec.topology.weights.as_ref().expect("weights");
        same(path, "weights", weights, &vec![self.weight; edges.len()]);
        assert_eq!(spec.topology.leader, LeaderLinks::None, "{path}: leader");
        let custom = spec.agent.custom().expect("custom agents");
        assert_eq!(dynamics(custom), ["-c*x1 + u"], "{path}: dynamics");
        same(path, "c", &[param(custom, "c")], &[self.c]);
        same(path, "u", &[param(custom, "u")], &[self.u]);
        assert_eq!(custom.desired, Desired::Equilibrium, "{path}: desired");
        let p = &spec.protocol;
        assert_eq!(p.layers, 0, "{path}: layers");
        assert_eq!(p.coupling_form, CouplingForm::Neighbour, "{path}: form");
        assert_eq!(p.coupling.to_string(), "tanh(x)", "{path}: coupling");
        same(path, "leader gains", &p.leader_gains, &[0.0]);
        same(path, "delayed gains", &p.delayed_gains, &[1.0]);
        same(path, "instant gains", &p.instant_gains, &[0.0]);
        let Delay::Constant(tau) = p.delay else {
            panic!("{path}: a constant delay")
        };
        same(path, "delay", &[tau], &[self.delay]);
        residual_is(&spec, path, 0, &["2*sin(2*t)*exp(-0.2*t)"], 0);
        same(path, "horizon", &[spec.simulation.horizon], &[self.horizon]);
        assert!(spec.simulation.offsets.is_empty(), "{path}: no offsets");
    }
}

impl Loop for Hopfield {
    fn agents(&self) -> usize {
        self.neurons
    }
    fn n(&self) -> usize {
        1
    }
    fn block(&self) -> usize {
        1
    }
    fn delay(&self) -> f64 {
        self.delay
    }
    fn horizon(&self) -> f64 {
        self.horizon
    }
    fn rhs(&self, t: f64, y: &[f64], z: &[f64], dy: &mut [f64]) {
        for i in 0..self.neurons {
            let s: f64 = self
                .heard(i)
                .map(|j| self.weight * ((self.x_star[j] + z[j]).tanh() - self.x_star[j].tanh()))
                .sum();
            let d = if i == 0 {
                2.0 * (2.0 * t).sin() * (-0.2 * t).exp()
            } else {
                0.0
            };
            dy[i] = -self.c * y[i] + s + d;
        }
    }
}

/// The ring of FitzHugh-Nagumo oscillators of `examples/fhn-ring.toml`.
#[derive(Clone)]
pub struct Fhn {
    pub agents: usize,
    /// I, a, b, eps.
    pub current: f64,
    pub a: f64,
    pub b: f64,
    pub eps: f64,
    pub leader: f64,
    pub delayed: f64,
    pub delay: f64,
    pub horizon: f64,
    /// (v*, w*).
    pub x_star: [f64; 2],
}

impl Fhn {
    pub fn new() -> Fhn {
        let (current, a, b) = (0.5, 0.7, 0.8);
        // g(v) = v - v^3/3 - (v + a)/b + I, strictly decreasing for b < 1 (g' = 1 - v^2 - 1/b
        // < 0): one root, found by Newton from 0.
        let g = |v: f64| v - v * v * v / 3.0 - (v + a) / b + current;
        let dg = |v: f64| 1.0 - v * v - 1.0 / b;
        let mut v = 0.0_f64;
        for _ in 0..100 {
            let step = g(v) / dg(v);
            v -= step;
            if step.abs() < 1e-17 {
                break;
            }
        }
        assert!(g(v).abs() < 1e-15, "Newton converged: g = {:e}", g(v));
        Fhn {
            agents: 20,
            current,
            a,
            b,
            eps: 0.08,
            leader: 3.0,
            delayed: 0.2,
            delay: 0.1,
            horizon: 40.0,
            x_star: [v, (v + a) / b],
        }
    }

    fn f(&self, v: f64, w: f64) -> [f64; 2] {
        [
            v - v * v * v / 3.0 - w + self.current,
            self.eps * (v + self.a - self.b * w),
        ]
    }

    pub fn matches(&self, path: &str) {
        use scalecert::spec::{CouplingForm, Delay, Desired, LeaderLinks, TopologyKind};
        let spec = load(path, &[]);
        assert_eq!(spec.dimension, 2, "{path}: dimension");
        assert_eq!(
            spec.topology.kind,
            TopologyKind::Ring {
                agents: self.agents
            },
            "{path}: topology"
        );
        assert_eq!(spec.topology.weights, None, "{path}: weights");
        assert_eq!(spec.topology.leader, LeaderLinks::All, "{path}: leader");
        let custom = spec.agent.custom().expect("custom agents");
        assert_eq!(
            dynamics(custom),
            ["x1 - x1^3/3 - x2 + I", "eps*(x1 + a - b*x2)"],
            "{path}: dynamics"
        );
        for (name, v) in [
            ("I", self.current),
            ("a", self.a),
            ("b", self.b),
            ("eps", self.eps),
        ] {
            same(path, name, &[param(custom, name)], &[v]);
        }
        assert_eq!(custom.desired, Desired::Equilibrium, "{path}: desired");
        let p = &spec.protocol;
        assert_eq!(p.layers, 0, "{path}: layers");
        assert_eq!(p.coupling_form, CouplingForm::Difference, "{path}: form");
        assert_eq!(p.coupling.to_string(), "tanh(x)", "{path}: coupling");
        same(path, "leader gains", &p.leader_gains, &[self.leader]);
        same(path, "delayed gains", &p.delayed_gains, &[self.delayed]);
        same(path, "instant gains", &p.instant_gains, &[0.0]);
        let Delay::Constant(tau) = p.delay else {
            panic!("{path}: a constant delay")
        };
        same(path, "delay", &[tau], &[self.delay]);
        residual_is(&spec, path, 0, &["0.6*sin(t)*exp(-0.5*t)", "0"], 0);
        same(path, "horizon", &[spec.simulation.horizon], &[self.horizon]);
        assert!(spec.simulation.offsets.is_empty(), "{path}: no offsets");
    }
}

impl Loop for Fhn {
    fn agents(&self) -> usize {
        self.agents
    }
    fn n(&self) -> usize {
        2
    }
    fn block(&self) -> usize {
        2
    }
    fn delay(&self) -> f64 {
        self.delay
    }
    fn horizon(&self) -> f64 {
        self.horizon
    }
    fn rhs(&self, t: f64, y: &[f64], z: &[f64], dy: &mut [f64]) {
        let n = self.agents;
        let [vs, ws] = self.x_star;
        let rest = self.f(vs, ws);
        for i in 0..n {
            let f = self.f(vs + y[2 * i], ws + y[2 * i + 1]);
            for c in 0..2 {
                let s: f64 = [(i + n - 1) % n, (i + 1) % n]
                    .iter()
                    .map(|&j| (z[2 * j + c] - z[2 * i + c]).tanh())
                    .sum();
                let d = if i == 0 && c == 0 {
                    0.6 * t.sin() * (-0.5 * t).exp()
                } else {
                    0.0
                };
                dy[2 * i + c] =
                    (f[c] - rest[c]) - self.leader * y[2 * i + c] + self.delayed * s + d;
            }
        }
    }
}

/// The weighted formation of `examples/weighted.toml`, its weights read from the CSV.
#[derive(Clone)]
pub struct Weighted {
    /// Per robot, (j, w_ij) for every nonzero entry of row i.
    pub heard: Vec<Vec<(usize, f64)>>,
    pub leader: [f64; 3],
    pub delayed: [f64; 3],
    pub delay: f64,
    pub horizon: f64,
}

impl Weighted {
    pub fn new() -> Weighted {
        let text = std::fs::read_to_string(crate::util::repo().join("examples/weighted-w.csv"))
            .expect("the CSV exists");
        let heard: Vec<Vec<(usize, f64)>> = text
            .lines()
            .filter(|l| !l.trim().is_empty())
            .map(|l| {
                l.split(',')
                    .enumerate()
                    .filter_map(|(j, v)| {
                        let w: f64 = v.trim().parse().expect("a number");
                        (w != 0.0).then_some((j, w))
                    })
                    .collect()
            })
            .collect();
        assert_eq!(heard.len(), 30, "30 rows");
        Weighted {
            heard,
            leader: [1.4342, 1.536, 0.4937],
            delayed: [0.321, 0.436, 0.213],
            delay: 0.33,
            horizon: 80.0,
        }
    }

    pub fn matches(&self, path: &str) {
        use scalecert::spec::{AgentModel, CouplingForm, Delay, LeaderLinks, TopologyKind};
        let spec = load(path, &[]);
        assert_eq!(spec.dimension, 2, "{path}: dimension");
        let TopologyKind::Edges { agents, edges } = &spec.topology.kind else {
            panic!("{path}: an edge list");
        };
        assert_eq!(*agents, self.heard.len(), "{path}: robots");
        let weights = spec.topology.weights.as_ref().expect("weights");
        let mut got: Vec<(usize, usize, u64)> = edges
            .iter()
            .zip(weights)
            .map(|(&(i, j), w)| (i, j, w.to_bits()))
            .collect();
        let mut want: Vec<(usize, usize, u64)> = (0..self.heard.len())
            .flat_map(|i| self.heard[i].iter().map(move |&(j, w)| (i, j, w.to_bits())))
            .collect();
        got.sort_unstable();
        want.sort_unstable();
        assert_eq!(got, want, "{path}: edges and weights");
        assert_eq!(spec.topology.leader, LeaderLinks::All, "{path}: leader");
        assert_eq!(spec.agent, AgentModel::HandPosition, "{path}: agents");
        let p = &spec.protocol;
        assert_eq!(p.layers, 2, "{path}: layers");
        assert_eq!(p.coupling_form, CouplingForm::Difference, "{path}: form");
        assert_eq!(p.coupling.to_string(), "tanh(0.1*x)", "{path}: coupling");
        same(path, "leader gains", &p.leader_gains, &self.leader);
        same(path, "delayed gains", &p.delayed_gains, &self.delayed);
        same(path, "instant gains", &p.instant_gains, &[0.0; 3]);
        let Delay::Constant(tau) = p.delay else {
            panic!("{path}: a constant delay")
        };
        same(path, "delay", &[tau], &[self.delay]);
        residual_is(
            &spec,
            path,
            0,
            &["0.05*sin(t)*exp(-0.3*t)", "0.06*sin(t)*exp(-0.3*t)"],
            2,
        );
        let poly: Vec<f64> = spec.disturbances[0].polynomial.concat();
        same(path, "polynomial", &poly, &[0.07, 0.06, 0.02, -0.04]);
        same(path, "horizon", &[spec.simulation.horizon], &[self.horizon]);
        assert!(spec.simulation.offsets.is_empty(), "{path}: no offsets");
    }

    /// d_0(t), t >= 0.
    fn disturbance(t: f64) -> [f64; 2] {
        let decay = t.sin() * (-0.3 * t).exp();
        [
            0.07 + 0.02 * t + 0.05 * decay,
            0.06 - 0.04 * t + 0.06 * decay,
        ]
    }
}

impl Loop for Weighted {
    fn agents(&self) -> usize {
        self.heard.len()
    }
    fn n(&self) -> usize {
        2
    }
    fn block(&self) -> usize {
        6
    }
    fn delay(&self) -> f64 {
        self.delay
    }
    fn horizon(&self) -> f64 {
        self.horizon
    }
    fn rhs(&self, t: f64, y: &[f64], z: &[f64], dy: &mut [f64]) {
        let [a0, a1, a2] = self.leader;
        let [c0, c1, c2] = self.delayed;
        let d0 = Weighted::disturbance(t);
        for (i, heard) in self.heard.iter().enumerate() {
            for c in 0..2 {
                let s: f64 = heard
                    .iter()
                    .map(|&(j, w)| w * (0.1 * (z[2 * j + c] - z[2 * i + c])).tanh())
                    .sum();
                let b = 6 * i;
                let (e, r1, r2) = (y[b + c], y[b + 2 + c], y[b + 4 + c]);
                let d = if i == 0 { d0[c] } else { 0.0 };
                dy[b + c] = -a0 * e + c0 * s + r1 + d;
                dy[b + 2 + c] = -a1 * e + c1 * s + r2;
                dy[b + 4 + c] = -a2 * e + c2 * s;
            }
        }
    }
}

/// The value of the custom agent's parameter `name` (the same for every agent).
fn param(custom: &scalecert::spec::CustomAgent, name: &str) -> f64 {
    use scalecert::spec::ParameterValues;
    let p = custom
        .parameters
        .iter()
        .find(|p| p.name == name)
        .unwrap_or_else(|| panic!("parameter {name}"));
    match p.values {
        ParameterValues::Every(v) => v,
        ParameterValues::PerAgent(_) => panic!("{name}: one value for every agent"),
    }
}

/// The custom dynamics as text, each `<param k>` of the unbound expressions named.
fn dynamics(custom: &scalecert::spec::CustomAgent) -> Vec<String> {
    custom
        .dynamics
        .iter()
        .map(|e| {
            let mut text = e.to_string();
            for (k, p) in custom.parameters.iter().enumerate() {
                text = text.replace(&format!("<param {k}>"), &p.name);
            }
            text
        })
        .collect()
}

/// Asserts that the spec has one disturbance, on `agent`, with residual `texts` and
/// `powers` polynomial coefficients.
fn residual_is(
    spec: &scalecert::spec::Spec,
    path: &str,
    agent: usize,
    texts: &[&str],
    powers: usize,
) {
    assert_eq!(spec.disturbances.len(), 1, "{path}: one disturbance");
    let d = &spec.disturbances[0];
    assert_eq!(d.agent, agent, "{path}: disturbed agent");
    let got: Vec<String> = d.residual.iter().map(|e| e.to_string()).collect();
    assert_eq!(got, texts, "{path}: residual");
    assert_eq!(d.polynomial.len(), powers, "{path}: polynomial part");
}

/// The spec's numbers are the test's, bit for bit (the same decimals, correctly rounded).
fn same(path: &str, what: &str, got: &[f64], want: &[f64]) {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(
        bits(got),
        bits(want),
        "{path}: {what} {got:?}, the test has {want:?}"
    );
}
