//! The closed-loop models: agents with the multiplex protocol of the seed's eq. (9)-(10),
//! as a [`DdeSystem`] for the integrator.
//!
//! With d_i = w_i + sum_m dbar_{i,m} t^m, agent i with q layers follows
//!
//! ```text
//! x_i'     = f_i + h_{i,0} + h_{i,0}^tau + r_{i,1} + d_i
//! r_{i,k}' = h_{i,k} + h_{i,k}^tau + r_{i,k+1}          (k < q)
//! r_{i,q}' = h_{i,q} + h_{i,q}^tau
//! h_{i,k}      = a_k l_i (x_l - x_i - delta_li) + b_k sum_{j in N_i} psi(x_j - x_i - delta_ji)
//! h_{i,k}^tau  = c_k sum_{j in N_i} psi(x_j - x_i - delta_ji)   evaluated at t - tau(t)
//! ```
//!
//! (q = 0: u_i = h_{i,0} + h_{i,0}^tau). The leader moves as x_l(t) = v_l t from the origin,
//! the desired positions are x_i*(t) = x_l(t) + p_i* with p_i* the network's positions, so
//! delta_li = -p_i* and delta_ji = p_j* - p_i*.
//!
//! * Hand-position ([`AgentModel::HandPosition`]): f_i = v_l, integrated in error coordinates
//!   e_i = x_i - x_i*(t), where v_l cancels and the offsets drop out exactly. State per agent
//!   `[e_i (n), r_{i,1} (n), ..., r_{i,q} (n)]`; the delayed components are the e_i.
//! * Unicycle ([`AgentModel::Unicycle`], n = 2): state per agent
//!   `[p_x, p_y, theta, r_{i,1} (2), ..., r_{i,q} (2)]`, hand eta_i = p_i + l (cos theta,
//!   sin theta), control nu_i = v_l + h_{i,0} + h_{i,0}^tau + r_{i,1} on the hands,
//!   (v_i, Omega_i) = M(theta)^-1 nu_i with M = [[cos, -l sin], [sin, l cos]],
//!   p_i' = v_i (cos theta, sin theta) + d_i, theta' = Omega_i. The hand then follows
//!   eta_i' = nu_i + d_i, the hand-position model. The delayed components are p and theta.
//!
//! History: every agent (its hand, for the unicycle, with theta = 0) at x_i*(s) + offset_i
//! (the spec's `simulation.offsets`, 0 by default), every r = 0.

mod coupling;
mod disturbance;
mod general;
mod hand;
mod links;
mod psi;
mod unicycle;

use std::sync::{Mutex, MutexGuard};

use coupling::Gains;
use disturbance::Disturbances;
use psi::Psi;

use super::DdeSystem;
use crate::expr::Compiled;
use crate::network::{bandwidth, reverse_cuthill_mckee, Csr, Delays, Network, Order};
use crate::spec::{AgentModel, Spec};

/// Which parts of the disturbances the model applies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModelOptions {
    /// Apply the residuals w_i(t).
    pub residual: bool,
    /// Apply the polynomial parts sum_m dbar_{i,m} t^m.
    pub polynomial: bool,
}

impl Default for ModelOptions {
    /// Both parts on.
    fn default() -> ModelOptions {
        ModelOptions {
            residual: true,
            polynomial: true,
        }
    }
}

/// A spec and a network that do not fit together. Specs that passed validation with the
/// network built from their own topology never produce these; a network of another size
/// (a sweep over circles) may.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// The unicycle moves in the plane.
    #[error("the unicycle model needs dimension = 2, found {dimension}")]
    UnicycleDimension {
        /// n as given.
        dimension: usize,
    },
    /// A gain vector or the leader velocity has the wrong length.
    #[error("{what} has {found} entries, expected {expected}")]
    Length {
        /// Which vector ("protocol.leader_gains", ...).
        what: String,
        /// Its length.
        found: usize,
        /// q + 1 for gains, n for vectors of the state space.
        expected: usize,
    },
    /// The unicycle model has no weights, custom dynamics or neighbour form.
    #[error("the unicycle model takes neither weights nor the neighbour coupling form")]
    UnicycleWeights,
    /// A disturbance or an offset names an agent the network does not have.
    #[error("{what} names agent {agent}, but the network has {agents} agents")]
    AgentOutOfRange {
        /// "a disturbance" or "an offset".
        what: &'static str,
        /// The index given.
        agent: usize,
        /// N.
        agents: usize,
    },
}

/// The agent dynamics the closed loop integrates.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    HandPosition,
    Unicycle {
        hand_offset: f64,
    },
    /// Custom dynamics, weights or the neighbour form ([`general`]).
    General,
}

impl Kind {
    /// The leading entries of an agent's block that its deviation depends on, which are also
    /// its delayed components: e_i (n) for the hand-position and general models, p_i and
    /// theta_i (3) for the unicycle; the layers r_{i,k} follow them.
    fn support_width(self, n: usize) -> usize {
        match self {
            Kind::HandPosition | Kind::General => n,
            Kind::Unicycle { .. } => 3,
        }
    }
}

/// The buffer the right-hand side writes through `&self`, one lock per evaluation.
#[derive(Debug, Default)]
struct Scratch(Mutex<Vec<f64>>);

impl Scratch {
    fn lock(&self) -> MutexGuard<'_, Vec<f64>> {
        // A panic inside an evaluation leaves only scratch values behind: nothing to repair.
        self.0
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

impl Clone for Scratch {
    fn clone(&self) -> Scratch {
        Scratch(Mutex::new(self.lock().clone()))
    }
}

/// tau(t), evaluated.
#[derive(Clone, Debug)]
enum DelayFn {
    Constant(f64),
    Varying { tau: Compiled, max: f64 },
}

/// The closed loop of a spec on a network, as a delay-differential system.
///
/// `rhs` makes one pass over the in-neighbour lists, in parallel over chunks of agents
/// (fixed chunks: the same bits for any number of threads), and is linear in N + E.
/// The unicycle and the general model keep a scratch buffer (hand errors, values of psi)
/// behind a mutex that each evaluation holds: a `ClosedLoop` is `Sync`, but evaluations of
/// one closed loop from several threads at once wait for each other; a clone has its own.
#[derive(Clone, Debug)]
pub struct ClosedLoop {
    kind: Kind,
    agents: usize,
    n: usize,
    q: usize,
    /// Entries of y per agent.
    block: usize,
    graph: Csr,
    leader: Vec<bool>,
    gains: Gains,
    psi: Psi,
    delay: DelayFn,
    /// v_l, length n.
    leader_velocity: Vec<f64>,
    /// p_i*, n entries per agent (the network's positions, padded with zeros or cut to n).
    desired: Vec<f64>,
    /// (i, offset_i), sorted by agent.
    offsets: Vec<(usize, Vec<f64>)>,
    disturbances: Disturbances,
    delayed: Vec<usize>,
    /// Per-link delays: the reads of each distinct delay and each link's place among them
    /// (`None`: one delay, every link reads y_D(t - tau(t))).
    links: Option<links::LinkReads>,
    /// Unicycle: [per agent its hand error now and cos, sin of theta (4N) | delayed hand
    /// errors (2R) | with per-link delays, tau_k(t) per distinct delay].
    /// General: [psi now (nN) | psi delayed (nR)], R the number of delayed reads (N with one
    /// delay).
    scratch: Scratch,
    /// The parts of a general closed loop.
    general: Option<general::General>,
    /// The desired solution of custom agents (its equilibrium, if computed).
    solution: Option<crate::equilibrium::DesiredSolution>,
    /// The state box of a local certificate of custom agents.
    state_box: Option<f64>,
    /// The agents' order when renumbered ([`ClosedLoop::in_local_order`]): position p holds
    /// agent `order.agent[p]` of the network; `None`: the network's own numbering.
    order: Option<Order>,
}

impl ClosedLoop {
    /// The closed loop of `spec`'s agent model and protocol on `network` (built from
    /// `spec.topology`, or from another instance of its family), with `spec`'s disturbances
    /// as `options` select them, leader velocity and initial offsets.
    ///
    /// # Errors
    /// When the spec and the network do not fit: see [`ModelError`].
    pub fn new(
        spec: &Spec,
        network: &Network,
        options: &ModelOptions,
    ) -> Result<ClosedLoop, ModelError> {
        ClosedLoop::around(spec, network, options, None)
    }

    /// [`ClosedLoop::new`] around an equilibrium already computed for this network (a
    /// certificate's), instead of computing it again.
    ///
    /// # Errors
    /// As [`ClosedLoop::new`].
    pub fn around(
        spec: &Spec,
        network: &Network,
        options: &ModelOptions,
        equilibrium: Option<&crate::equilibrium::Equilibrium>,
    ) -> Result<ClosedLoop, ModelError> {
        let n = spec.dimension;
        let agents = network.agents();
        let p = &spec.protocol;
        let q = p.layers;
        for (what, v) in [
            ("protocol.leader_gains", &p.leader_gains),
            ("protocol.instant_gains", &p.instant_gains),
            ("protocol.delayed_gains", &p.delayed_gains),
        ] {
            check_len(what, v.len(), q + 1)?;
        }
        check_len(
            "simulation.leader_velocity",
            spec.simulation.leader_velocity.len(),
            n,
        )?;
        for d in &spec.disturbances {
            check_agent("a disturbance", d.agent, agents)?;
            for (m, dbar) in d.polynomial.iter().enumerate() {
                check_len(&format!("disturbance polynomial dbar_{m}"), dbar.len(), n)?;
            }
            if !d.residual.is_empty() {
                check_len("disturbance residual", d.residual.len(), n)?;
            }
        }
        for (i, v) in &spec.simulation.offsets {
            check_agent("an offset", *i, agents)?;
            check_len("simulation.offsets value", v.len(), n)?;
        }
        let is_general = crate::certify::is_general(spec, network);
        let kind = match spec.agent {
            AgentModel::Unicycle { .. } if is_general => return Err(ModelError::UnicycleWeights),
            AgentModel::Unicycle { .. } if n != 2 => {
                return Err(ModelError::UnicycleDimension { dimension: n })
            }
            AgentModel::Unicycle { hand_offset } => Kind::Unicycle { hand_offset },
            _ if is_general => Kind::General,
            _ => Kind::HandPosition,
        };
        let block = match kind {
            Kind::HandPosition | Kind::General => n * (q + 1),
            Kind::Unicycle { .. } => 3 + 2 * q,
        };
        let known = equilibrium
            .filter(|e| spec.agent.custom().is_some() && e.x.len() == n * agents)
            .map(|e| crate::equilibrium::DesiredSolution::from_equilibrium(e.clone()));
        let solution = known.or_else(|| crate::equilibrium::desired(spec, network));
        let desired = match &solution {
            Some(s) => s.x.clone(),
            None => network
                .positions()
                .iter()
                .flat_map(|pos| (0..n).map(move |c| pos.get(c).copied().unwrap_or(0.0)))
                .collect(),
        };
        let general = (kind == Kind::General).then(|| general_parts(spec, network, &solution));
        let width = kind.support_width(n);
        let delayed = (0..agents)
            .flat_map(|i| i * block..i * block + width)
            .collect();
        let delay = DelayFn::of(&p.delay);
        let (offsets, cols) = network.graph().raw_parts();
        let links = network
            .delays()
            .map(|d| links::LinkReads::new(d, offsets, cols, p.coupling_form, width));
        let reads = links.as_ref().map_or(agents, links::LinkReads::reads);
        let distinct = links.as_ref().map_or(0, |l| l.taus.len());
        let scratch = match kind {
            Kind::HandPosition => Vec::new(),
            Kind::Unicycle { .. } => vec![0.0; 4 * agents + 2 * reads + distinct],
            Kind::General => vec![0.0; n * agents + n * reads],
        };
        let mut offsets = spec.simulation.offsets.clone();
        offsets.sort_by_key(|(i, _)| *i);
        Ok(ClosedLoop {
            kind,
            agents,
            n,
            q,
            block,
            graph: network.graph().clone(),
            leader: (0..agents).map(|i| network.hears_leader(i)).collect(),
            gains: Gains::new(&p.leader_gains, &p.instant_gains, &p.delayed_gains),
            psi: Psi::new(&p.coupling),
            delay,
            leader_velocity: spec.simulation.leader_velocity.clone(),
            desired,
            offsets,
            disturbances: Disturbances::new(
                &spec.disturbances,
                options.residual,
                options.polynomial,
            ),
            delayed,
            links,
            scratch: Scratch(Mutex::new(scratch)),
            general,
            solution,
            state_box: spec.agent.custom().and_then(|c| c.state_box),
            order: None,
        })
    }

    /// For an explicit graph (`kind = "edges"`: its edges listed, or the nonzeros of a
    /// weight matrix), the closed loop
    /// renumbered in reverse Cuthill-McKee order ([`reverse_cuthill_mckee`]) when that
    /// narrows the bandwidth, so that the agents a right-hand side reads together sit near
    /// each other in memory; the families are numbered so already and are left alone.
    pub fn in_local_order(self, network: &Network) -> ClosedLoop {
        if network.family().is_some() || self.order.is_some() {
            return self;
        }
        let order = reverse_cuthill_mckee(network.graph());
        if bandwidth(network.graph(), Some(&order)) < bandwidth(network.graph(), None) {
            self.renumbered(network, order)
        } else {
            self
        }
    }

    /// The same closed loop with its agents at the positions of `order`: the state, the graph
    /// and every part given per agent or per link in that numbering (position p holds agent
    /// `order.agent[p]` of `network`, which this closed loop was built on). Agent indices
    /// into this closed loop ([`ClosedLoop::deviation`] and the others) are then positions;
    /// [`ClosedLoop::order`] maps them back.
    ///
    /// # Panics
    /// If the closed loop is renumbered already or `order` is not of the network's agents.
    pub fn renumbered(mut self, network: &Network, order: Order) -> ClosedLoop {
        assert!(self.order.is_none(), "renumbered: renumbered already");
        assert_eq!(
            order.len(),
            self.agents,
            "renumbered: an order of other agents"
        );
        let n = self.n;
        let (graph, slot) = self.graph.renumbered(&order);
        let position = |i: usize| order.position[i] as usize;
        self.leader = order.gather(&self.leader, 1);
        self.desired = order.gather(&self.desired, n);
        for (i, _) in &mut self.offsets {
            *i = position(*i);
        }
        self.offsets.sort_by_key(|(i, _)| *i);
        self.disturbances.renumber(position);
        let per_slot = |v: &[f64]| slot.iter().map(|&s| v[s]).collect::<Vec<f64>>();
        let mut form = crate::spec::CouplingForm::Difference;
        if let Some(g) = &mut self.general {
            form = g.form;
            if !g.group_of.is_empty() {
                g.group_of = order.gather(&g.group_of, 1);
            }
            g.x_star = order.gather(&g.x_star, n);
            g.weights = g.weights.as_deref().map(per_slot);
        }
        if let Some(d) = network.delays() {
            let d = Delays {
                distinct: d.distinct.clone(),
                of_slot: slot.iter().map(|&s| d.of_slot[s]).collect(),
                spec_index: slot.iter().map(|&s| d.spec_index[s]).collect(),
            };
            let (offsets, cols) = graph.raw_parts();
            self.links = Some(links::LinkReads::new(
                &d,
                offsets,
                cols,
                form,
                self.support_width(),
            ));
        }
        self.graph = graph;
        self.order = Some(order);
        self
    }

    /// The order of a renumbered closed loop ([`ClosedLoop::renumbered`]); `None` in the
    /// network's numbering.
    pub fn order(&self) -> Option<&Order> {
        self.order.as_ref()
    }

    /// The in-neighbour graph, in the closed loop's numbering.
    pub fn graph(&self) -> &Csr {
        &self.graph
    }

    /// The equilibrium the deviations are measured from, when the spec asks for one.
    pub fn equilibrium(&self) -> Option<&crate::equilibrium::Equilibrium> {
        self.solution.as_ref()?.equilibrium.as_ref()
    }

    /// The state box of a local certificate of custom agents.
    pub fn state_box(&self) -> Option<f64> {
        self.state_box
    }

    /// The argument of psi on link i <- j, component c, at the deviations e_i and e_j of
    /// that component: e_j - e_i for the formations, around x* for the general closed loop.
    pub fn psi_argument(&self, i: usize, j: usize, c: usize, ei: f64, ej: f64) -> f64 {
        let n = self.n;
        match &self.general {
            None => ej - ei,
            Some(g) => match g.form {
                crate::spec::CouplingForm::Difference => {
                    (g.x_star[j * n + c] - g.x_star[i * n + c]) + (ej - ei)
                }
                crate::spec::CouplingForm::Neighbour => g.x_star[j * n + c] + ej,
            },
        }
    }

    /// N, the number of agents.
    pub fn agents(&self) -> usize {
        self.agents
    }

    /// n, the dimension of x_i (2 for the unicycle: its hand).
    pub fn dimension(&self) -> usize {
        self.n
    }

    /// q, the number of multiplex layers.
    pub fn layers(&self) -> usize {
        self.q
    }

    /// l_i of the unicycle model, `None` for the other models.
    pub fn hand_offset(&self) -> Option<f64> {
        match self.kind {
            Kind::HandPosition | Kind::General => None,
            Kind::Unicycle { hand_offset } => Some(hand_offset),
        }
    }

    /// Which specialised form psi runs in: "linear" (k x), "tanh" (tanh(k x)) or "general".
    pub fn coupling_form(&self) -> &'static str {
        self.psi.form()
    }

    /// x_i*(t) = v_l t + p_i*, the desired position (of the hand, for the unicycle).
    ///
    /// # Panics
    /// If `i >= agents()` or `out.len() != dimension()`.
    pub fn desired(&self, t: f64, i: usize, out: &mut [f64]) {
        assert_eq!(out.len(), self.n, "desired: out must have n entries");
        let p = &self.desired[i * self.n..(i + 1) * self.n];
        for ((o, v), p) in out.iter_mut().zip(&self.leader_velocity).zip(p) {
            *o = v * t + p;
        }
    }

    /// The deviation x_i - x_i*(t) at state y (for the unicycle, of the hand eta_i).
    ///
    /// # Panics
    /// If `i >= agents()`, `y.len() != dim()` or `out.len() != dimension()`.
    pub fn deviation(&self, t: f64, y: &[f64], i: usize, out: &mut [f64]) {
        assert_eq!(y.len(), self.dim(), "deviation: y must have dim() entries");
        self.deviation_from(t, i, &y[self.support(i)], out);
    }

    /// The entries of y that agent i's deviation depends on: its position error e_i, or
    /// the unicycle's p_i and theta_i; the first `support_width()` entries of its block.
    pub fn support(&self, i: usize) -> std::ops::Range<usize> {
        let base = i * self.block;
        base..base + self.support_width()
    }

    /// The number of entries of [`ClosedLoop::support`]: n, or 3 for the unicycle.
    pub fn support_width(&self) -> usize {
        self.kind.support_width(self.n)
    }

    /// [`ClosedLoop::deviation`] from agent i's support entries alone (`support_width()` of
    /// them, the values of [`ClosedLoop::support`] at time t).
    ///
    /// # Panics
    /// If `support` is shorter than `support_width()` or `out.len() != dimension()`.
    pub fn deviation_from(&self, t: f64, i: usize, support: &[f64], out: &mut [f64]) {
        assert_eq!(out.len(), self.n, "deviation: out must have n entries");
        match self.kind {
            Kind::HandPosition | Kind::General => out.copy_from_slice(&support[..self.n]),
            Kind::Unicycle { .. } => out.copy_from_slice(&self.hand_error(t, i, &support[..3])),
        }
    }

    /// The position x_i (for the unicycle, the hand eta_i) at state y and time t.
    ///
    /// # Panics
    /// As [`ClosedLoop::deviation`].
    pub fn position(&self, t: f64, y: &[f64], i: usize, out: &mut [f64]) {
        self.deviation(t, y, i, out);
        let p = &self.desired[i * self.n..(i + 1) * self.n];
        for ((o, v), p) in out.iter_mut().zip(&self.leader_velocity).zip(p) {
            *o += v * t + p;
        }
    }

    /// r_{i,k} at state y, k = 1..q (n entries).
    ///
    /// # Panics
    /// If k is 0 or > q, `i >= agents()`, or y is too short.
    pub fn layer_state<'y>(&self, y: &'y [f64], i: usize, k: usize) -> &'y [f64] {
        assert!(
            (1..=self.q).contains(&k),
            "layer_state: layer {k} outside 1..={}",
            self.q
        );
        &y[i * self.block + self.first_layer() + (k - 1) * self.n..][..self.n]
    }

    /// dbar_{i,0}, dbar_{i,1}, ... as applied (empty when agent i is not disturbed or the
    /// polynomial parts are switched off).
    pub fn disturbance_polynomial(&self, i: usize) -> &[Vec<f64>] {
        self.disturbances
            .get(i)
            .map_or(&[][..], |d| d.polynomial.as_slice())
    }

    /// w_i(t) as applied (zeros when agent i has no residual or residuals are off).
    ///
    /// # Panics
    /// If `out.len() != dimension()`.
    pub fn residual(&self, i: usize, t: f64, out: &mut [f64]) {
        assert_eq!(out.len(), self.n, "residual: out must have n entries");
        match self.disturbances.get(i) {
            Some(d) => out
                .iter_mut()
                .enumerate()
                .for_each(|(c, o)| *o = d.residual(c, t)),
            None => out.fill(0.0),
        }
    }

    /// d_i(t) = w_i(t) + sum_m dbar_{i,m} t^m as applied.
    ///
    /// # Panics
    /// If `out.len() != dimension()`.
    pub fn disturbance(&self, i: usize, t: f64, out: &mut [f64]) {
        assert_eq!(out.len(), self.n, "disturbance: out must have n entries");
        match self.disturbances.get(i) {
            Some(d) => out
                .iter_mut()
                .enumerate()
                .for_each(|(c, o)| *o = d.value(c, t)),
            None => out.fill(0.0),
        }
    }

    /// Length of z: the delayed components once (one delay), or per read.
    fn delayed_values(&self) -> usize {
        match &self.links {
            None => self.delayed.len(),
            Some(l) => l.reads() * self.delayed.len() / self.agents,
        }
    }

    /// Offset of r_{i,1} inside an agent's block: the layers follow the support.
    fn first_layer(&self) -> usize {
        self.support_width()
    }

    /// Adds d_i(t) to the first n entries of every disturbed agent's block of dy.
    fn add_disturbances(&self, t: f64, dy: &mut [f64]) {
        for d in self.disturbances.iter() {
            let base = d.agent * self.block;
            for c in 0..self.n {
                dy[base + c] += d.value(c, t);
            }
        }
    }
}

impl ClosedLoop {
    /// tau(t), in [0, tau_max], of the links without their own delay (every link without
    /// `topology.delays`).
    pub fn delay(&self, t: f64) -> f64 {
        self.delay.at(t)
    }

    /// Number of distinct link delays with `topology.delays` (1 without).
    pub fn distinct_delays(&self) -> usize {
        self.links.as_ref().map_or(1, |l| l.taus.len())
    }
}

impl DdeSystem for ClosedLoop {
    fn dim(&self) -> usize {
        self.agents * self.block
    }

    fn delayed_components(&self) -> &[usize] {
        &self.delayed
    }

    fn delayed_reads(&self) -> Option<&crate::sim::dde::DelayedReads> {
        self.links.as_ref().map(|l| &l.lists)
    }

    /// With a delay per link, each delay carries the jump of its own links' share of the
    /// coupling only: steps cross the merged breakpoints (when there are many) instead of
    /// landing on each.
    fn cross_breakpoints(&self) -> bool {
        self.links.is_some()
    }

    fn delay(&self, k: usize, t: f64, _scratch: &mut [f64]) -> f64 {
        match &self.links {
            None => self.delay(t),
            Some(l) => l.taus[k].at(t),
        }
    }

    /// phi at the listed delayed components, each from its agent's history alone: O(reads),
    /// the same values as [`DdeSystem::history`].
    fn history_reads(&self, t: f64, positions: &[u32], out: &mut [f64]) {
        let width = self.support_width();
        for (o, &p) in out.iter_mut().zip(positions) {
            let (i, c) = (p as usize / width, p as usize % width);
            let offset = self
                .offsets
                .binary_search_by_key(&i, |(a, _)| *a)
                .ok()
                .map(|k| &self.offsets[k].1);
            *o = match self.kind {
                Kind::HandPosition | Kind::General => offset.map_or(0.0, |v| v[c]),
                Kind::Unicycle { hand_offset } => {
                    let star = self.desired_pair(t, i);
                    let shift = offset.map_or(0.0, |v| v.get(c).copied().unwrap_or(0.0));
                    match c {
                        0 => star[0] - hand_offset + shift,
                        1 => star[1] + shift,
                        _ => 0.0,
                    }
                }
            };
        }
    }

    fn delay_count(&self) -> usize {
        self.distinct_delays()
    }

    fn delays(&self, t: f64, out: &mut [f64]) {
        match &self.links {
            None => out[0] = self.delay(t),
            Some(l) => {
                for (o, tau) in out.iter_mut().zip(&l.taus) {
                    *o = tau.at(t);
                }
            }
        }
    }

    fn max_delay(&self) -> f64 {
        match &self.links {
            None => self.delay.max(),
            Some(l) => l.tau_max,
        }
    }

    fn constant_delay(&self) -> bool {
        match &self.links {
            None => matches!(self.delay, DelayFn::Constant(_)),
            Some(l) => l.constant(),
        }
    }

    fn rhs(&self, t: f64, y: &[f64], z: &[f64], dy: &mut [f64]) {
        assert_eq!(y.len(), self.dim(), "rhs: y must have dim() entries");
        assert_eq!(dy.len(), self.dim(), "rhs: dy must have dim() entries");
        assert_eq!(
            z.len(),
            self.delayed_values(),
            "rhs: z must hold the delayed values the system reads"
        );
        match self.kind {
            Kind::HandPosition => self.hand_rhs(y, z, dy),
            Kind::Unicycle { hand_offset } => self.unicycle_rhs(t, hand_offset, y, z, dy),
            Kind::General => {
                let g = self
                    .general
                    .as_ref()
                    .expect("a general closed loop has its parts");
                self.general_rhs(g, t, y, z, dy);
            }
        }
        self.add_disturbances(t, dy);
    }

    /// The error coordinates the tolerance measures: the hand-position model integrates e_i
    /// already; the unicycle's wheel axis p_i is measured from where it sits when the hand is
    /// in place, x_i*(t) - l (cos theta_r, sin theta_r), and theta_i from theta_r, the
    /// leader's heading (0 when the leader stands still). Both models measure r_{i,k} from
    /// -dbar_i^{(k-1)}(t), where it settles once the polynomial part is rejected (the seed's
    /// zeta_{i,k} = r_{i,k} + dbar_i^{(k-1)}). So rtol scales with the deviations, not with
    /// the positions or the ramp's size.
    fn tolerance_origin(&self, t: f64, c: &mut [f64]) -> bool {
        let polynomial = self.disturbances.iter().any(|d| !d.polynomial.is_empty());
        if matches!(self.kind, Kind::HandPosition | Kind::General) && !polynomial {
            return false;
        }
        let unicycle = match self.kind {
            Kind::Unicycle { hand_offset: l } => {
                let (vx, vy) = (self.leader_velocity[0], self.leader_velocity[1]);
                let speed = vx.hypot(vy);
                Some(if speed > 0.0 {
                    (l, vx / speed, vy / speed, vy.atan2(vx))
                } else {
                    (l, 1.0, 0.0, 0.0)
                })
            }
            Kind::HandPosition | Kind::General => None,
        };
        crate::sim::par::for_chunks(c, crate::sim::par::AGENTS * self.block, |start, part| {
            part.fill(0.0);
            if let Some((l, cos, sin, theta)) = unicycle {
                let mut star = [0.0; 2];
                for (k, a) in part.chunks_exact_mut(self.block).enumerate() {
                    self.desired(t, start / self.block + k, &mut star);
                    a[0] = star[0] - l * cos;
                    a[1] = star[1] - l * sin;
                    a[2] = theta;
                }
            }
        });
        let first = self.first_layer();
        for d in self.disturbances.iter() {
            let base = d.agent * self.block + first;
            for k in 1..=self.q {
                for comp in 0..self.n {
                    c[base + (k - 1) * self.n + comp] = -d.polynomial_derivative(comp, k - 1, t);
                }
            }
        }
        true
    }

    fn history(&self, t: f64, y: &mut [f64]) {
        assert_eq!(y.len(), self.dim(), "history: y must have dim() entries");
        match self.kind {
            Kind::HandPosition | Kind::General => self.hand_history(y),
            Kind::Unicycle { hand_offset } => self.unicycle_history(t, hand_offset, y),
        }
    }
}

/// The parts of the general closed loop of `spec` on `network`.
fn general_parts(
    spec: &Spec,
    network: &Network,
    solution: &Option<crate::equilibrium::DesiredSolution>,
) -> general::General {
    let n = spec.dimension;
    let (group_of, dynamics) = match spec.agent.custom() {
        Some(c) => {
            let (group_of, first) = c.groups(network.agents(), &spec.decimals);
            let programs = first
                .iter()
                .map(|&i| {
                    c.dynamics_of(i, &spec.decimals)
                        .iter()
                        .map(crate::expr::Expr::compile)
                        .collect()
                })
                .collect();
            (group_of, Some(programs))
        }
        None => (Vec::new(), None),
    };
    general::General {
        form: spec.protocol.coupling_form,
        dynamics,
        group_of,
        x_star: solution
            .as_ref()
            .map_or_else(|| vec![0.0; n * network.agents()], |s| s.x.clone()),
        weights: network.weights().map(|w| w.values.clone()),
    }
}

fn check_len(what: &str, found: usize, expected: usize) -> Result<(), ModelError> {
    if found == expected {
        Ok(())
    } else {
        Err(ModelError::Length {
            what: what.to_string(),
            found,
            expected,
        })
    }
}

fn check_agent(what: &'static str, agent: usize, agents: usize) -> Result<(), ModelError> {
    if agent < agents {
        Ok(())
    } else {
        Err(ModelError::AgentOutOfRange {
            what,
            agent,
            agents,
        })
    }
}
