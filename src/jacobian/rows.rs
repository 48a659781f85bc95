//! The rows of C2 and C3 of a general network, agent by agent: custom dynamics f_i, weights
//! w_ij and either coupling form (DESIGN.md, "General networks: spec version 2 additions").
//!
//! In deviation coordinates e_i = x_i - x_i* (x* the desired solution: zero or the verified
//! equilibrium), with the slopes s_ij = psi'(arg_ij) of link i <- j enclosed per component,
//! the blocks of agent i are, for the difference form psi(x_j - x_i - delta_ji),
//!
//! ```text
//! A_bar_ii = J (x) I_n + e_0 e_0^T (x) D_i + (-a l_i - b S_i) e_0^T     S_i = sum_j w_ij diag(s_ij)
//! A_bar_ij = b e_0^T (x) w_ij diag(s_ij),   B_bar_ii = -c e_0^T (x) S_i,   B_bar_ij = c e_0^T (x) w_ij diag(s_ij)
//! ```
//!
//! with D_i an enclosure of the Jacobian of f_i over the state domain, and for the neighbour
//! form psi(x_j) the same without S_i (psi(x_j) does not depend on x_i). With
//! beta = |T b|_p |e_0^T T^-1|_p* and gamma_c = |T c|_p |e_0^T T^-1|_p* (rank-one blocks,
//! and ||M (x) diag(s)||_p = ||M||_p max_k |s_k| for p in {1, 2, inf}):
//!
//! ```text
//! C2_i <= sup mu_p(T A_bar_ii T^-1) + beta sum_{j != i} |w_ij| max_k |s_ijk|           (`off`)
//! C3_i <= gamma_c (max_k |S_ik| + sum_j |w_ij| max_k |s_ijk|)                           (`delayed`)
//! ```
//!
//! The sup of mu_p is over D_i and S_i, each entry ranging independently over its enclosure
//! (a superset of the true pairs, so an upper bound); mu_p is convex, so it is attained at a
//! vertex (see the certifier's evaluation). The slopes of the diagonal block and of the
//! off-diagonal blocks are taken at their worst separately: an upper bound, exact when the
//! worst slopes agree.
//!
//! With the weights eta of the composite norm max_i |T x_i|_p / eta_i (`certificate.weights`)
//! the norm of block (i, j) is weighed by eta_j / eta_i, so `off` becomes an upper bound of
//! sum_{j != i} (eta_j / eta_i) a_ij with the link factors a_ij = |w_ij| max_k |s_ijk|
//! ([`AgentRows`] keeps them to weigh with any eta); the diagonal terms do not change.

use std::collections::{BTreeMap, HashMap};

use super::{coupling_domain, slope_range, JacobianError, SlopeError};
use crate::expr::{Expr, Tolerance, Var};
use crate::interval::{add_up, div_up, mul_up, Interval};
use crate::measure::IMat;
use crate::network::Network;
use crate::spec::{CouplingForm, Spec};

/// The enclosures C2 and C3 of one agent depend on (see the module documentation); agents
/// with equal rows share one.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// l_i = 1.
    pub leader: bool,
    /// D_i, n x n, enclosures of the Jacobian's entries (for q = 0 a diagonal entry may be
    /// its sup alone: see `jacobian`); `None` when f_i does not depend on x_i
    /// (hand-position agents).
    pub dynamics: Option<IMat>,
    /// S_i per component (difference form); empty for the neighbour form.
    pub self_slopes: Vec<Interval>,
    /// Upper bound of sum_{j != i} (eta_j / eta_i) |w_ij| max_k |s_ijk| (eta_j / eta_i = 1
    /// for the uniform eta).
    pub off: f64,
    /// The lowest-numbered agent with this row (`None` for a family class the instance
    /// does not have).
    pub first_agent: Option<usize>,
    /// Number of agents whose rows this one bounds (its own and those it dominates).
    pub agents: usize,
}

impl Row {
    /// max_k |S_ik|, the slope factor of B_bar_ii (0 for the neighbour form), rounded up.
    pub fn self_bound(&self) -> f64 {
        self.self_slopes.iter().map(|s| s.mag()).fold(0.0, f64::max)
    }

    /// Upper bound of max_k |S_ik| + `off`: C3's slope factor.
    pub fn delayed(&self) -> f64 {
        add_up(self.self_bound(), self.off)
    }

    /// The bits of what the row's diagonal terms depend on (its leader link, D_i and S_i):
    /// rows with equal base keys differ in `off` alone, whatever eta.
    pub fn base_key(&self) -> Vec<u64> {
        let mut key = vec![u64::from(self.leader)];
        if let Some(d) = &self.dynamics {
            key.extend(
                d.as_slice()
                    .iter()
                    .flat_map(|x| [x.lo().to_bits(), x.hi().to_bits()]),
            );
        }
        key.extend(
            self.self_slopes
                .iter()
                .flat_map(|x| [x.lo().to_bits(), x.hi().to_bits()]),
        );
        key
    }
}

/// The distinct rows of a network, in order of their first agent.
#[derive(Clone, Debug, PartialEq)]
pub struct Rows {
    pub rows: Vec<Row>,
    /// n.
    pub dimension: usize,
}

/// The domain of the states the certificate covers, per agent and component: x_i* plus the
/// state box (all of R without one). `x_star` encloses x*, stacked agent by agent (`None`:
/// x* = 0).
pub struct StateDomain<'a> {
    pub x_star: Option<&'a [Interval]>,
    pub state_box: Option<f64>,
}

impl StateDomain<'_> {
    fn of(&self, i: usize, n: usize, k: usize) -> Interval {
        let centre = self.x_star.map_or(Interval::ZERO, |x| x[i * n + k]);
        match self.state_box {
            Some(b) => centre + Interval::symmetric(b),
            None => Interval::ENTIRE,
        }
    }
}

/// The rows of `spec` on `net` around the desired solution (eta uniform).
///
/// # Errors
/// As [`agent_rows`].
pub fn rows(spec: &Spec, net: &Network, domain: &StateDomain<'_>) -> Result<Rows, JacobianError> {
    Ok(agent_rows(spec, net, domain)?.rows(None))
}

/// Every agent's row of `spec` on `net` with the link factors a_ij = |w_ij| max_k |s_ijk| it
/// sums, before agents with equal rows are merged: what [`AgentRows::rows`] weighs with eta.
///
/// # Errors
/// A Jacobian entry of f_i or a slope of psi that is unbounded (or undefined) on the domain
/// it must be bounded on, naming the entry and the agent.
pub fn agent_rows(
    spec: &Spec,
    net: &Network,
    domain: &StateDomain<'_>,
) -> Result<AgentRows, JacobianError> {
    let n = spec.dimension;
    let form = spec.protocol.coupling_form;
    let psi = &spec.protocol.coupling;
    let coupling = coupling_domain(spec.coupling_box_upper());
    let custom = spec.agent.custom();
    let (offsets, cols) = net.graph().raw_parts();
    let weights = weight_enclosures(spec, net);
    let mut slopes = SlopeCache::new(psi, spec.coupling_box_upper());
    let mut jacobians: HashMap<Vec<u64>, IMat> = HashMap::new();
    let mut out: Vec<Row> = Vec::with_capacity(net.agents());
    let mut links: Vec<f64> = Vec::with_capacity(cols.len());
    for i in 0..net.agents() {
        let dynamics = match custom {
            Some(c) => {
                let values = c.parameter_values(i, &spec.decimals);
                let mut key: Vec<u64> = values
                    .iter()
                    .flat_map(|v| [v.enclosure.lo().to_bits(), v.enclosure.hi().to_bits()])
                    .collect();
                let dom: Vec<Interval> = (0..n).map(|k| domain.of(i, n, k)).collect();
                key.extend(
                    dom.iter()
                        .flat_map(|d| [d.lo().to_bits(), d.hi().to_bits()]),
                );
                let d = match jacobians.get(&key) {
                    Some(d) => d.clone(),
                    None => {
                        let fs = c.dynamics_of(i, &spec.decimals);
                        let d = dynamics_jacobian(&fs, &dom, i, c.state_box, spec.protocol.layers)?;
                        jacobians.insert(key, d.clone());
                        d
                    }
                };
                Some(d)
            }
            None => None,
        };
        let mut self_slopes = match form {
            CouplingForm::Difference => vec![Interval::ZERO; n],
            CouplingForm::Neighbour => Vec::new(),
        };
        let mut off = 0.0;
        for (s, &j) in cols
            .iter()
            .enumerate()
            .take(offsets[i + 1])
            .skip(offsets[i])
        {
            let j = j as usize;
            let w = weights.as_ref().map_or(Interval::ONE, |w| w[s]);
            let mut worst = 0.0f64;
            for k in 0..n {
                let arg = match form {
                    CouplingForm::Difference => {
                        let d = domain.of(j, n, k) - domain.of(i, n, k);
                        d.intersect(coupling).unwrap_or(coupling)
                    }
                    CouplingForm::Neighbour => {
                        let d = domain.of(j, n, k);
                        d.intersect(coupling).unwrap_or(coupling)
                    }
                };
                let s_jk = slopes.over(arg)?;
                worst = worst.max(s_jk.mag());
                if let Some(slot) = self_slopes.get_mut(k) {
                    *slot += w * s_jk;
                }
            }
            let link = mul_up(w.mag(), worst);
            links.push(link);
            off = add_up(off, link);
        }
        out.push(Row {
            leader: net.hears_leader(i),
            dynamics,
            self_slopes,
            off,
            first_agent: Some(i),
            agents: 1,
        });
    }
    Ok(AgentRows {
        rows: out,
        links,
        offsets: offsets.to_vec(),
        cols: cols.to_vec(),
        dimension: n,
    })
}

/// Every agent's row and the link factors it sums (from [`agent_rows`]).
#[derive(Clone, Debug, PartialEq)]
pub struct AgentRows {
    /// Row i is agent i's (`agents` = 1), `off` its unweighted sum of `links`.
    pub rows: Vec<Row>,
    /// a_ij = |w_ij| max_k |s_ijk|, rounded up, per stored link in the graph's CSR order.
    pub links: Vec<f64>,
    /// The graph's CSR row offsets: agent i's links are `offsets[i]..offsets[i + 1]`.
    pub offsets: Vec<usize>,
    /// The agent j each link hears.
    pub cols: Vec<u32>,
    /// n.
    pub dimension: usize,
}

impl AgentRows {
    /// The distinct undominated rows, with `off` weighed by eta: for agent i an upper bound
    /// of sum_{j != i} (eta_j / eta_i) a_ij, from the eta enclosures with outward rounding
    /// (sum_j a_ij sup eta_j rounded up, over inf eta_i rounded down). `None`: eta uniform,
    /// `off` the plain sum.
    ///
    /// # Panics
    /// If `eta` does not have one entry per agent, or an entry is not positive (the caller
    /// checks the spec's eta).
    pub fn rows(&self, eta: Option<&[Interval]>) -> Rows {
        if let Some(eta) = eta {
            assert_eq!(eta.len(), self.rows.len(), "one eta_i per agent");
            assert!(eta.iter().all(|e| e.lo() > 0.0), "eta_i > 0");
        }
        let mut by_key: BTreeMap<Vec<u64>, usize> = BTreeMap::new();
        let mut out: Vec<Row> = Vec::new();
        for (i, row) in self.rows.iter().enumerate() {
            let off = match eta {
                None => row.off,
                Some(eta) => self.off_with_eta(i, eta),
            };
            let row = Row { off, ..row.clone() };
            let key = row_key(&row);
            match by_key.get(&key) {
                Some(&r) => out[r].agents += 1,
                None => {
                    by_key.insert(key, out.len());
                    out.push(row);
                }
            }
        }
        Rows {
            rows: undominated(out),
            dimension: self.dimension,
        }
    }

    /// Agent i's links as (j, a_ij).
    pub fn links_of(&self, i: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let range = self.offsets[i]..self.offsets[i + 1];
        self.cols[range.clone()]
            .iter()
            .zip(&self.links[range])
            .map(|(&j, &a)| (j as usize, a))
    }

    /// An upper bound of sum_{j != i} (eta_j / eta_i) a_ij.
    fn off_with_eta(&self, i: usize, eta: &[Interval]) -> f64 {
        let sum = self
            .links_of(i)
            .fold(0.0, |s, (j, a)| add_up(s, mul_up(a, eta[j].hi())));
        div_up(sum, eta[i].lo())
    }
}

/// Whether row `a` bounds row `b` for every transform: the same leader link, D_b and S_b
/// inside D_a and S_a entry by entry (mu_p is convex, so its sup over a smaller box is
/// smaller), and `off`, `delayed` at least b's. Then C2_b <= C2_a and C3_b <= C3_a, and b
/// can be left out of the maxima over agents without changing them.
fn dominates(a: &Row, b: &Row) -> bool {
    let inside = |x: &[Interval], y: &[Interval]| {
        x.len() == y.len() && x.iter().zip(y).all(|(x, y)| x.encloses(*y))
    };
    a.leader == b.leader
        && a.off >= b.off
        && a.delayed() >= b.delayed()
        && inside(&a.self_slopes, &b.self_slopes)
        && match (&a.dynamics, &b.dynamics) {
            (Some(da), Some(db)) => inside(da.as_slice(), db.as_slice()),
            (None, None) => true,
            _ => false,
        }
}

/// The rows no other row dominates ([`dominates`]), in order of their first agents; each
/// keeps the agents of the rows it dominates in its count. The kept set is usually a handful
/// of rows (one per leader flag when the weights are positive and psi' >= 0), so this is
/// O(R K) for R rows and K kept.
fn undominated(rows: Vec<Row>) -> Vec<Row> {
    let mut kept: Vec<Row> = Vec::new();
    for r in rows {
        if let Some(k) = kept.iter_mut().find(|k| dominates(k, &r)) {
            k.agents += r.agents;
            continue;
        }
        let mut absorbed = r.agents;
        kept.retain(|k| {
            let gone = dominates(&r, k);
            if gone {
                absorbed += k.agents;
            }
            !gone
        });
        kept.push(Row {
            agents: absorbed,
            ..r
        });
    }
    kept.sort_by_key(|r| r.first_agent);
    kept
}

/// The weights w_ij as written, per stored edge (`Csr` order); `None` for unit weights.
pub fn weight_enclosures(spec: &Spec, net: &Network) -> Option<Vec<Interval>> {
    let w = net.weights()?;
    Some(
        w.values
            .iter()
            .zip(&w.spec_index)
            .map(|(&v, &k)| spec.decimals.enclose(&format!("topology.weights[{k}]"), v))
            .collect(),
    )
}

/// The bits a row is identified by (everything but its agents).
fn row_key(r: &Row) -> Vec<u64> {
    let mut key = vec![r.off.to_bits()];
    key.extend(r.base_key());
    key
}

/// D_i: tight enclosures of d f_k / d x_l over the state domain and t >= 0.
///
/// Without layers (q = 0, T_i = I) A_bar_ii is D_i minus nonnegative-slope and leader terms,
/// and mu_p (p in {1, 2, inf}) is nondecreasing in each diagonal entry (for p = 2, adding a
/// nonnegative diagonal matrix raises the largest eigenvalue of the symmetric part), so the
/// sup over the states takes every diagonal entry at its sup: a diagonal entry needs only an
/// upper bound (x' = -x - x^3 has d f/d x = -1 - 3 x^2 in [-inf, -1], taken as -1). With
/// layers T mixes the entries, and every entry must be bounded.
///
/// # Errors
/// [`JacobianError::Dynamics`] naming the first entry that is not bounded where it must be.
pub fn dynamics_jacobian(
    fs: &[Expr],
    dom: &[Interval],
    agent: usize,
    state_box: Option<f64>,
    layers: usize,
) -> Result<IMat, JacobianError> {
    let n = fs.len();
    let mut env = vec![Interval::ZERO; 2 + n];
    env[1] = Interval::new(0.0, f64::INFINITY);
    env[2..].copy_from_slice(dom);
    let mut d = IMat::zeros(n, n);
    for (k, f) in fs.iter().enumerate() {
        for l in 0..n {
            let v = Var::State(l as u8);
            if !f.depends_on(v) {
                continue;
            }
            let entry = f.derivative(v);
            let failed = |enclosure: String| JacobianError::Dynamics {
                component: k,
                entry: format!("d f_{}/d x{}", k + 1, l + 1),
                expression: entry.to_string(),
                agent,
                domain: match state_box {
                    Some(b) => format!("the state box |x - x*| <= {b}"),
                    None => "all of R^n".to_string(),
                },
                enclosure,
            };
            match entry.tight_range_env(&env, Tolerance::default()) {
                Ok(r) if r.enclosure.is_finite() => d.set(k, l, r.enclosure),
                Ok(r) if k == l && layers == 0 && r.enclosure.hi().is_finite() => {
                    d.set(k, l, Interval::point(r.enclosure.hi()));
                }
                Ok(r) => return Err(failed(r.enclosure.to_string())),
                Err(e) => return Err(failed(format!("not known: {e}"))),
            }
        }
    }
    Ok(d)
}

/// psi' over argument domains, each computed once.
struct SlopeCache<'a> {
    psi: &'a Expr,
    coupling_box: Option<f64>,
    known: HashMap<(u64, u64), Interval>,
}

impl<'a> SlopeCache<'a> {
    fn new(psi: &'a Expr, coupling_box: Option<f64>) -> SlopeCache<'a> {
        SlopeCache {
            psi,
            coupling_box,
            known: HashMap::new(),
        }
    }

    fn over(&mut self, arg: Interval) -> Result<Interval, JacobianError> {
        let key = (arg.lo().to_bits(), arg.hi().to_bits());
        if let Some(&s) = self.known.get(&key) {
            return Ok(s);
        }
        let s = slope_range(self.psi, Var::X, arg, Interval::ZERO).map_err(|e| {
            let domain = if arg == coupling_domain(self.coupling_box) {
                match self.coupling_box {
                    Some(b) => format!("the coupling box [-{b}, {b}]"),
                    None => "all of R".to_string(),
                }
            } else {
                format!("{arg}")
            };
            match e {
                SlopeError::Unbounded(enclosure) => JacobianError::Unbounded {
                    psi: self.psi.to_string(),
                    domain,
                    enclosure: enclosure.to_string(),
                },
                SlopeError::Undefined(reason) => JacobianError::Undefined {
                    psi: self.psi.to_string(),
                    domain,
                    reason,
                },
            }
        })?;
        self.known.insert(key, s);
        Ok(s)
    }
}

/// The rows of the family classes, for custom agents with the same parameters, x* = 0 and
/// unit weights: every agent of class (l, d) has the same row (its Jacobian D, its d links
/// with the same slopes), whatever the number of agents. Counts and first agents are the
/// instance's.
///
/// # Errors
/// As [`rows`].
pub fn class_rows(
    spec: &Spec,
    net: &Network,
    domain: &StateDomain<'_>,
    classes: &[crate::network::AgentClass],
) -> Result<Rows, JacobianError> {
    let n = spec.dimension;
    let form = spec.protocol.coupling_form;
    let coupling = coupling_domain(spec.coupling_box_upper());
    let mut slopes = SlopeCache::new(&spec.protocol.coupling, spec.coupling_box_upper());
    let dom: Vec<Interval> = (0..n).map(|k| domain.of(0, n, k)).collect();
    let dynamics = match spec.agent.custom() {
        Some(c) => Some(dynamics_jacobian(
            &c.dynamics_of(0, &spec.decimals),
            &dom,
            0,
            c.state_box,
            spec.protocol.layers,
        )?),
        None => None,
    };
    // The slope of every link, per component: the argument's domain is the same for all.
    let mut link = Vec::with_capacity(n);
    for d in &dom {
        let arg = match form {
            // The difference of two states each anywhere in the domain (interval
            // subtraction of independent values, not 0).
            #[allow(clippy::eq_op)]
            CouplingForm::Difference => *d - *d,
            CouplingForm::Neighbour => *d,
        };
        link.push(slopes.over(arg.intersect(coupling).unwrap_or(coupling))?);
    }
    let worst = link.iter().map(|s| s.mag()).fold(0.0, f64::max);
    let instance = net.classes();
    let rows = classes
        .iter()
        .map(|c| {
            let d = Interval::point(c.in_degree as f64);
            let self_slopes: Vec<Interval> = match form {
                CouplingForm::Difference => link.iter().map(|&s| d * s).collect(),
                CouplingForm::Neighbour => Vec::new(),
            };
            let off = mul_up(c.in_degree as f64, worst);
            let info = instance.get(c);
            Row {
                leader: c.hears_leader,
                dynamics: dynamics.clone(),
                self_slopes,
                off,
                first_agent: info.map(|i| i.first_agent),
                agents: info.map_or(0, |i| i.count),
            }
        })
        .collect();
    Ok(Rows { rows, dimension: n })
}
