//! The desired solution of a custom network: x* = 0, or the network's equilibrium
//! F(x) = 0 with, for q = 0,
//!
//! ```text
//! F_i(x) = f_i(x_i) + (b_0 + c_0) sum_{j in N_i} w_ij psi(arg_ij),   arg_ij = x_j - x_i or x_j
//! ```
//!
//! (the leader term a_0 l_i (x_i* - x_i) vanishes at x* by definition: the leader broadcasts
//! each agent's desired state; the delay does not matter at rest). Computed by Newton from
//! x = 0 and verified by the Krawczyk test of [`super::solve`].

use super::{solve, Equilibrium, Settings, SparseRows, System, Undefined};
use crate::expr::{Compiled, Expr, Var};
use crate::interval::Interval;
use crate::jacobian::GainVector;
use crate::network::Network;
use crate::spec::{CouplingForm, Desired, Spec};

/// What deviations are measured from, for custom agents.
#[derive(Clone, Debug, PartialEq)]
pub struct DesiredSolution {
    /// x*, stacked agent by agent (n entries each).
    pub x: Vec<f64>,
    /// Intervals holding the true x*: x +- the equilibrium's error (points for x* = 0).
    pub enclosure: Vec<Interval>,
    /// The equilibrium's computation, for `desired = "equilibrium"`.
    pub equilibrium: Option<Equilibrium>,
}

impl DesiredSolution {
    /// The solution a computed equilibrium defines: x, and x +- its error when verified.
    pub fn from_equilibrium(eq: Equilibrium) -> DesiredSolution {
        let enclosure =
            eq.x.iter()
                .map(|&x| {
                    if eq.verified {
                        Interval::point(x) + Interval::symmetric(eq.error)
                    } else {
                        Interval::point(x)
                    }
                })
                .collect();
        DesiredSolution {
            x: eq.x.clone(),
            enclosure,
            equilibrium: Some(eq),
        }
    }

    /// Why nothing can be certified on top of it: the equilibrium is not verified.
    pub fn failure(&self) -> Option<String> {
        let e = self.equilibrium.as_ref()?;
        if e.verified {
            None
        } else {
            Some(
                e.failure
                    .clone()
                    .unwrap_or_else(|| "not verified".to_string()),
            )
        }
    }
}

/// The desired solution of a spec with custom agents on `net`; `None` for the formation
/// models (hand-position and unicycle), whose desired positions come from the geometry.
pub fn desired(spec: &Spec, net: &Network) -> Option<DesiredSolution> {
    let custom = spec.agent.custom()?;
    let m = net.agents() * spec.dimension;
    match custom.desired {
        Desired::Zero => Some(DesiredSolution {
            x: vec![0.0; m],
            enclosure: vec![Interval::ZERO; m],
            equilibrium: None,
        }),
        Desired::Equilibrium => {
            let sys = NetworkSystem::new(spec, net);
            let start = vec![0.0; m];
            // Uniqueness over the state box a local certificate covers, when it can be
            // proven there; else the Krawczyk test's own smallest radius.
            let eq = custom
                .state_box
                .map(|b| {
                    let settings = Settings {
                        radius: Some(b),
                        ..Settings::default()
                    };
                    solve(&sys, &start, &settings)
                })
                .filter(|e| e.verified)
                .unwrap_or_else(|| solve(&sys, &start, &Settings::default()));
            Some(DesiredSolution::from_equilibrium(eq))
        }
    }
}

/// One set of parameter values: f and its Jacobian's expressions.
struct Group {
    f: Vec<Expr>,
    compiled: Vec<Compiled>,
    /// d f_k / d x_l, row-major; `None` where f_k does not depend on x_l.
    jacobian: Vec<Option<(Expr, Compiled)>>,
}

/// F of the module documentation.
pub struct NetworkSystem<'a> {
    net: &'a Network,
    n: usize,
    form: CouplingForm,
    /// b_0 + c_0, the double and its enclosure.
    gain: (f64, Interval),
    psi: (Compiled, Expr),
    slope: (Compiled, Expr),
    /// w_ij per stored edge, double and enclosure.
    weights: Vec<(f64, Interval)>,
    groups: Vec<Group>,
    group_of: Vec<usize>,
}

impl<'a> NetworkSystem<'a> {
    /// The equilibrium equations of `spec` (custom agents, q = 0) on `net`.
    ///
    /// # Panics
    /// If the agents are not custom (the spec decides that before asking).
    pub fn new(spec: &Spec, net: &'a Network) -> NetworkSystem<'a> {
        let custom = spec
            .agent
            .custom()
            .expect("NetworkSystem needs custom agents");
        let n = spec.dimension;
        let g = crate::certify::gains_of(spec);
        let gain_enc = g.exact(GainVector::Instant, 0) + g.exact(GainVector::Delayed, 0);
        let gain = g.instant[0] + g.delayed[0];
        let psi = &spec.protocol.coupling;
        let slope = psi.derivative(Var::X);
        let (_, cols) = net.graph().raw_parts();
        let weights = match (net.weights(), crate::jacobian::weight_enclosures(spec, net)) {
            (Some(w), Some(e)) => w.values.iter().copied().zip(e).collect(),
            _ => vec![(1.0, Interval::ONE); cols.len()],
        };
        let (group_of, first) = custom.groups(net.agents(), &spec.decimals);
        let groups = first
            .iter()
            .map(|&i| {
                let f = custom.dynamics_of(i, &spec.decimals);
                let compiled = f.iter().map(Expr::compile).collect();
                let jacobian = f
                    .iter()
                    .flat_map(|fk| {
                        (0..n).map(move |l| {
                            let v = Var::State(l as u8);
                            fk.depends_on(v).then(|| {
                                let d = fk.derivative(v);
                                let c = d.compile();
                                (d, c)
                            })
                        })
                    })
                    .collect();
                Group {
                    f,
                    compiled,
                    jacobian,
                }
            })
            .collect();
        NetworkSystem {
            net,
            n,
            form: spec.protocol.coupling_form,
            gain: (gain, gain_enc),
            psi: (psi.compile(), psi.clone()),
            slope: (slope.compile(), slope),
            weights,
            groups,
            group_of,
        }
    }

    /// Agent i's in-neighbours with their stored-edge slots.
    fn links(&self, i: usize) -> impl Iterator<Item = (usize, usize)> + '_ {
        let (offsets, cols) = self.net.graph().raw_parts();
        (offsets[i]..offsets[i + 1]).map(move |s| (s, cols[s] as usize))
    }

    fn arg(&self, x: &[f64], i: usize, j: usize, k: usize) -> f64 {
        let n = self.n;
        match self.form {
            CouplingForm::Difference => x[j * n + k] - x[i * n + k],
            CouplingForm::Neighbour => x[j * n + k],
        }
    }

    fn arg_interval(&self, x: &[Interval], i: usize, j: usize, k: usize) -> Interval {
        let n = self.n;
        match self.form {
            CouplingForm::Difference => x[j * n + k] - x[i * n + k],
            CouplingForm::Neighbour => x[j * n + k],
        }
    }
}

/// The environment [x, t, x1..xn] of agent i at rest (t = 0: the dynamics of an
/// equilibrium do not depend on t).
fn env_of<T: Copy>(zero: T, xi: &[T]) -> Vec<T> {
    let mut env = vec![zero; 2 + xi.len()];
    env[2..].copy_from_slice(xi);
    env
}

fn undefined(what: &str, e: impl std::fmt::Display) -> Undefined {
    Undefined {
        message: format!("{what}: {e}"),
    }
}

impl System for NetworkSystem<'_> {
    fn dim(&self) -> usize {
        self.net.agents() * self.n
    }

    fn eval(&self, x: &[f64], out: &mut [f64]) {
        let n = self.n;
        for i in 0..self.net.agents() {
            let g = &self.groups[self.group_of[i]];
            let env = env_of(0.0, &x[i * n..(i + 1) * n]);
            for k in 0..n {
                let mut sum = 0.0;
                for (s, j) in self.links(i) {
                    sum += self.weights[s].0 * self.psi.0.eval(self.arg(x, i, j, k), 0.0);
                }
                out[i * n + k] = g.compiled[k].eval_env(&env) + self.gain.0 * sum;
            }
        }
    }

    fn eval_interval(&self, x: &[Interval], out: &mut [Interval]) -> Result<(), Undefined> {
        let n = self.n;
        for i in 0..self.net.agents() {
            let g = &self.groups[self.group_of[i]];
            let env = env_of(Interval::ZERO, &x[i * n..(i + 1) * n]);
            for k in 0..n {
                let mut sum = Interval::ZERO;
                for (s, j) in self.links(i) {
                    let p = self
                        .psi
                        .1
                        .eval_interval(self.arg_interval(x, i, j, k), Interval::ZERO)
                        .map_err(|e| undefined("the coupling psi", e))?;
                    sum += self.weights[s].1 * p;
                }
                let f = g.f[k]
                    .eval_interval_env(&env)
                    .map_err(|e| undefined(&format!("component {} of f_{i}", k + 1), e))?;
                out[i * n + k] = f + self.gain.1 * sum;
            }
        }
        Ok(())
    }

    fn diagonal(&self, x: &[f64], out: &mut [f64]) {
        let n = self.n;
        for i in 0..self.net.agents() {
            let g = &self.groups[self.group_of[i]];
            let env = env_of(0.0, &x[i * n..(i + 1) * n]);
            for k in 0..n {
                let mut d = g.jacobian[k * n + k]
                    .as_ref()
                    .map_or(0.0, |(_, c)| c.eval_env(&env));
                if self.form == CouplingForm::Difference {
                    for (s, j) in self.links(i) {
                        d -= self.gain.0
                            * self.weights[s].0
                            * self.slope.0.eval(self.arg(x, i, j, k), 0.0);
                    }
                }
                out[i * n + k] = d;
            }
        }
    }

    fn jacobian(&self, x: &[f64]) -> SparseRows<f64> {
        let n = self.n;
        let mut rows = SparseRows::new(self.dim());
        let mut entries: Vec<(usize, f64)> = Vec::new();
        for i in 0..self.net.agents() {
            let g = &self.groups[self.group_of[i]];
            let env = env_of(0.0, &x[i * n..(i + 1) * n]);
            for k in 0..n {
                entries.clear();
                for l in 0..n {
                    if let Some((_, c)) = &g.jacobian[k * n + l] {
                        entries.push((i * n + l, c.eval_env(&env)));
                    }
                }
                let mut own = 0.0;
                for (s, j) in self.links(i) {
                    let d = self.gain.0
                        * self.weights[s].0
                        * self.slope.0.eval(self.arg(x, i, j, k), 0.0);
                    entries.push((j * n + k, d));
                    own -= d;
                }
                if self.form == CouplingForm::Difference {
                    entries.push((i * n + k, own));
                }
                rows.push_row(merged(&mut entries));
            }
        }
        rows
    }

    fn jacobian_enclosure(&self, x: &[Interval]) -> Result<SparseRows<Interval>, Undefined> {
        let n = self.n;
        let mut rows = SparseRows::new(self.dim());
        let mut entries: Vec<(usize, Interval)> = Vec::new();
        for i in 0..self.net.agents() {
            let g = &self.groups[self.group_of[i]];
            let env = env_of(Interval::ZERO, &x[i * n..(i + 1) * n]);
            for k in 0..n {
                entries.clear();
                for l in 0..n {
                    if let Some((e, _)) = &g.jacobian[k * n + l] {
                        let v = e.eval_interval_env(&env).map_err(|err| {
                            undefined(&format!("d f_{}/d x{} of agent {i}", k + 1, l + 1), err)
                        })?;
                        entries.push((i * n + l, v));
                    }
                }
                let mut own = Interval::ZERO;
                for (s, j) in self.links(i) {
                    let sl = self
                        .slope
                        .1
                        .eval_interval(self.arg_interval(x, i, j, k), Interval::ZERO)
                        .map_err(|e| undefined("the slope of psi", e))?;
                    let d = self.gain.1 * self.weights[s].1 * sl;
                    entries.push((j * n + k, d));
                    own -= d;
                }
                if self.form == CouplingForm::Difference {
                    entries.push((i * n + k, own));
                }
                rows.push_row(merged(&mut entries));
            }
        }
        Ok(rows)
    }
}

/// The entries sorted by column, entries of one column added.
fn merged<T: Copy + std::ops::Add<Output = T>>(entries: &mut [(usize, T)]) -> Vec<(usize, T)> {
    entries.sort_by_key(|e| e.0);
    let mut out: Vec<(usize, T)> = Vec::with_capacity(entries.len());
    for &(c, v) in entries.iter() {
        match out.last_mut() {
            Some(last) if last.0 == c => last.1 = last.1 + v,
            _ => out.push((c, v)),
        }
    }
    out
}
