//! The checked configuration a spec file is turned into. Everything downstream reads these
//! types only; no strings that still need interpreting travel past `spec`.

use crate::expr::{Expr, ParamValue};

/// A whole formation spec, version 1 (DESIGN.md, "Spec file").
#[derive(Clone, Debug)]
pub struct Spec {
    /// Free-form name shown in reports.
    pub name: String,
    /// n: dimension of each agent's state x_i.
    pub dimension: usize,
    pub topology: Topology,
    pub agent: AgentModel,
    pub protocol: Protocol,
    pub disturbances: Vec<Disturbance>,
    pub certificate: CertificateSettings,
    pub simulation: SimulationSettings,
    /// The optional `[design]` table.
    pub design: Option<DesignSettings>,
    /// The optional `[report]` table (defaults when absent).
    pub report: ReportSettings,
    /// Enclosures of the numbers above that the spec wrote as decimals which are not
    /// doubles; the certifier certifies the numbers as written.
    pub decimals: super::Decimals,
}

impl Spec {
    /// tau_max, the largest delay: of the links (`topology.delays`), else `protocol.delay`'s.
    pub fn tau_max(&self) -> f64 {
        match &self.topology.delays {
            Some(d) => d.max(),
            None => self.protocol.delay.max(),
        }
    }

    /// The smallest double >= tau_max as written (`protocol.delay`, or its `max`; the
    /// largest over the links with `topology.delays`): what the
    /// rate lambda_hat, decreasing in tau, is computed with.
    pub fn tau_max_upper(&self) -> f64 {
        if let Some(d) = &self.topology.delays {
            return d.delays.iter().enumerate().fold(0.0, |acc, (k, tau)| {
                acc.max(self.decimals.upper(&d.field(k), tau.max()))
            });
        }
        let field = match self.protocol.delay {
            Delay::Constant(_) => "protocol.delay",
            Delay::Varying { .. } => "protocol.delay.max",
        };
        self.decimals.upper(field, self.protocol.delay.max())
    }

    /// The smallest double >= `certificate.coupling_box` as written: slopes bounded over
    /// [-box, box] for it cover the box the spec means.
    pub fn coupling_box_upper(&self) -> Option<f64> {
        self.certificate
            .coupling_box
            .map(|b| self.decimals.upper("certificate.coupling_box", b))
    }
}

/// Which graph family (or explicit graph) the agents form.
#[derive(Clone, Debug, PartialEq)]
pub enum TopologyKind {
    /// Concentric circles, circle k holding 4k robots (the seed formation).
    Circles { circles: usize },
    /// Each agent hears the agents just before and after it on a cycle.
    Ring { agents: usize },
    /// Each agent hears the agents just before and after it on a line.
    Path { agents: usize },
    /// rows x cols lattice, each agent hears its 4-neighbours.
    Grid { rows: usize, cols: usize },
    /// Explicit edges `(i, j)`: agent i hears agent j. Validated: indices < agents, no
    /// self-loops, no duplicates.
    Edges {
        agents: usize,
        edges: Vec<(usize, usize)>,
    },
}

/// Which agents hear the (virtual) leader.
#[derive(Clone, Debug, PartialEq)]
pub enum LeaderLinks {
    All,
    None,
    /// Sorted, deduplicated, each index < agents.
    Agents(Vec<usize>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Topology {
    pub kind: TopologyKind,
    /// Geometry scale in metres (circle radius step, ring/path/grid spacing).
    pub spacing: f64,
    pub leader: LeaderLinks,
    /// w_ij, one per edge of [`TopologyKind::Edges`] in its order; `None`: every weight 1.
    /// The numbers as written are enclosed by `Spec::decimals` under `topology.weights[k]`.
    pub weights: Option<Vec<f64>>,
    /// tau_ij, one per edge of the network (`topology.delays`); `None`: every link has
    /// `protocol.delay`. Never all equal constants: those are the single delay.
    pub delays: Option<LinkDelays>,
}

/// A delay per communication link: link k is `links[k] = (i, j)`, agent i hearing agent j,
/// with delay `delays[k]`. Every edge of the network is listed once: for explicit edges in
/// the order of `topology.edges` (or of the weight matrix's nonzeros), for a family row by
/// row. The numbers as written are enclosed by `Spec::decimals` under `topology.delays[k]`
/// (a constant) or `topology.delays[k].max`.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkDelays {
    pub links: Vec<(usize, usize)>,
    pub delays: Vec<Delay>,
    /// The CSV file the delays were read from, as the spec wrote its path; `None` inline.
    pub file: Option<String>,
}

impl LinkDelays {
    /// tau_max, the largest bound of the links' delays.
    pub fn max(&self) -> f64 {
        self.delays.iter().map(Delay::max).fold(0.0, f64::max)
    }

    /// The first link whose delay bound is tau_max.
    pub fn largest_link(&self) -> usize {
        let max = self.max();
        self.delays.iter().position(|d| d.max() >= max).unwrap_or(0)
    }

    /// The smallest constant delay (`None` when every link's delay varies).
    pub fn smallest_constant(&self) -> Option<f64> {
        self.delays
            .iter()
            .filter_map(|d| match d {
                Delay::Constant(v) => Some(*v),
                Delay::Varying { .. } => None,
            })
            .reduce(f64::min)
    }

    /// Number of links with a time-varying delay.
    pub fn time_varying(&self) -> usize {
        self.delays
            .iter()
            .filter(|d| matches!(d, Delay::Varying { .. }))
            .count()
    }

    /// The field of link k's bound tau_max,k as written: `topology.delays[k]` or its `.max`.
    pub fn field(&self, k: usize) -> String {
        match self.delays[k] {
            Delay::Constant(_) => format!("topology.delays[{k}]"),
            Delay::Varying { .. } => format!("topology.delays[{k}].max"),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum AgentModel {
    /// x_i' = v_l(t) + u_i + d_i in hand coordinates (the seed's eq. (10)).
    HandPosition,
    /// Unicycle with heading, feedback-linearised at the hand, `hand_offset` = l_i > 0.
    Unicycle { hand_offset: f64 },
    /// x_i' = f_i(x_i, t) + u_i + d_i with f_i written by the user.
    Custom(Box<CustomAgent>),
}

impl AgentModel {
    /// The custom agent, if the model is one.
    pub fn custom(&self) -> Option<&CustomAgent> {
        match self {
            AgentModel::Custom(c) => Some(c),
            _ => None,
        }
    }
}

/// `model = "custom"`: intrinsic dynamics f_i(x_i, t) written as expressions.
#[derive(Clone, Debug, PartialEq)]
pub struct CustomAgent {
    /// f_i, n expressions in x1..xn, t and the parameters (`Var::Param(k)` is
    /// `parameters[k]`), unbound: [`CustomAgent::dynamics_of`] binds agent i's values.
    pub dynamics: Vec<Expr>,
    /// The named parameters, in the order `Var::Param` indexes them.
    pub parameters: Vec<Parameter>,
    pub desired: Desired,
    /// Bound the Jacobian of f_i only where every component of x_i - x_i* lies in
    /// [-box, box] (a local certificate).
    pub state_box: Option<f64>,
}

impl CustomAgent {
    /// Agent i's value of each parameter, with the enclosure of the number as written.
    pub fn parameter_values(&self, i: usize, decimals: &super::Decimals) -> Vec<ParamValue> {
        self.parameters
            .iter()
            .map(|p| {
                let value = p.values.of(i);
                let field = match p.values {
                    ParameterValues::Every(_) => format!("agent.parameters.{}", p.name),
                    ParameterValues::PerAgent(_) => format!("agent.parameters.{}[{i}]", p.name),
                };
                ParamValue {
                    value,
                    enclosure: decimals.enclose(&field, value),
                }
            })
            .collect()
    }

    /// f_i: the dynamics with agent i's parameters bound.
    pub fn dynamics_of(&self, i: usize, decimals: &super::Decimals) -> Vec<Expr> {
        let values = self.parameter_values(i, decimals);
        self.dynamics
            .iter()
            .map(|f| f.bind_params(&values))
            .collect()
    }

    /// Agents with the same parameter values (as written) share their dynamics: for each of
    /// the `agents`, its group, and for each group its first agent.
    pub fn groups(&self, agents: usize, decimals: &super::Decimals) -> (Vec<usize>, Vec<usize>) {
        let mut index: std::collections::HashMap<Vec<u64>, usize> = Default::default();
        let mut first = Vec::new();
        let group_of = (0..agents)
            .map(|i| {
                let key: Vec<u64> = self
                    .parameter_values(i, decimals)
                    .iter()
                    .flat_map(|v| {
                        [
                            v.value.to_bits(),
                            v.enclosure.lo().to_bits(),
                            v.enclosure.hi().to_bits(),
                        ]
                    })
                    .collect();
                *index.entry(key).or_insert_with(|| {
                    first.push(i);
                    first.len() - 1
                })
            })
            .collect();
        (group_of, first)
    }

    /// Whether every agent has the same parameters (no per-agent lists).
    pub fn uniform_parameters(&self) -> bool {
        self.parameters
            .iter()
            .all(|p| matches!(p.values, ParameterValues::Every(_)))
    }
}

/// A named parameter of the custom dynamics.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    pub name: String,
    pub values: ParameterValues,
}

/// A parameter's value for every agent, or one per agent (a list or a CSV column). The
/// numbers as written are enclosed by `Spec::decimals` under `agent.parameters.NAME` or
/// `agent.parameters.NAME[i]`.
#[derive(Clone, Debug, PartialEq)]
pub enum ParameterValues {
    Every(f64),
    PerAgent(Vec<f64>),
}

impl ParameterValues {
    /// Agent i's value.
    ///
    /// # Panics
    /// If the values are per agent and `i` is out of range.
    pub fn of(&self, i: usize) -> f64 {
        match self {
            ParameterValues::Every(v) => *v,
            ParameterValues::PerAgent(v) => v[i],
        }
    }
}

/// The solution the deviations are measured from, for custom agents.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Desired {
    /// x_i* = 0, which the spec checks is an equilibrium: f_i(0, t) = 0 for every t.
    Zero,
    /// The network's equilibrium, computed by Newton and verified by a Krawczyk test.
    Equilibrium,
}

/// What the coupling function psi is applied to.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CouplingForm {
    /// psi(x_j - x_i - delta_ji), the seed's protocol.
    #[default]
    Difference,
    /// psi(x_j): the neighbour's state (Hopfield-type networks).
    Neighbour,
}

impl CouplingForm {
    /// The name in the spec: "difference" or "neighbour".
    pub fn as_str(self) -> &'static str {
        match self {
            CouplingForm::Difference => "difference",
            CouplingForm::Neighbour => "neighbour",
        }
    }
}

/// The communication delay tau(t).
#[derive(Clone, Debug, PartialEq)]
pub enum Delay {
    /// tau(t) = value >= 0.
    Constant(f64),
    /// tau(t) = expr(t), validated to lie in [0, max] for all t >= 0.
    Varying { expr: Expr, max: f64 },
}

impl Delay {
    /// tau_max, the bound used by the certificate.
    pub fn max(&self) -> f64 {
        match self {
            Delay::Constant(v) => *v,
            Delay::Varying { max, .. } => *max,
        }
    }
}

/// The multiplex protocol: q layers and the gain vectors, each of length q + 1.
#[derive(Clone, Debug)]
pub struct Protocol {
    /// q, number of integral layers (0..=MAX_LAYERS).
    pub layers: usize,
    /// tau(t) of every link without its own delay (`topology.delays`); when the spec gives
    /// every link its own delay and omits `protocol.delay`, the links' tau_max.
    pub delay: Delay,
    /// a_0..a_q
    pub leader_gains: Vec<f64>,
    /// c_0..c_q
    pub delayed_gains: Vec<f64>,
    /// b_0..b_q (default zeros)
    pub instant_gains: Vec<f64>,
    /// psi, an expression in `x` (default `x`); bounded slope checked on the coupling box.
    pub coupling: Expr,
    /// psi of the difference of the states (default) or of the neighbour's state.
    pub coupling_form: CouplingForm,
}

/// Largest number of multiplex layers a spec may ask for.
pub const MAX_LAYERS: usize = 6;

/// Disturbance on one agent: d_i(t) = w_i(t) + sum_m dbar_{i,m} t^m.
#[derive(Clone, Debug)]
pub struct Disturbance {
    pub agent: usize,
    /// dbar_{i,0}, dbar_{i,1}, ...: one vector of length `dimension` per power of t.
    pub polynomial: Vec<Vec<f64>>,
    /// w_i: one expression in `t` per component (length `dimension`), or empty for none.
    pub residual: Vec<Expr>,
}

impl Disturbance {
    /// The degree of the polynomial part dbar_i(t): the largest power with a non-zero
    /// coefficient, `None` when every coefficient is zero (or none is given).
    pub fn degree(&self) -> Option<usize> {
        polynomial_degree(&self.polynomial)
    }
}

/// The degree of a polynomial given by one coefficient vector per power of t: the largest
/// power with a non-zero coefficient, `None` when every coefficient is zero.
pub fn polynomial_degree(coefficients: &[Vec<f64>]) -> Option<usize> {
    coefficients
        .iter()
        .rposition(|v| v.iter().any(|&c| c != 0.0))
}

/// Whether q integral layers reject a polynomial disturbance of this degree: q layers reject
/// the polynomials of degree < q (the seed's two layers reject ramps), and a disturbance
/// without a polynomial part has nothing to reject.
pub fn layers_reject(layers: usize, degree: Option<usize>) -> bool {
    degree.is_none_or(|m| m < layers)
}

/// The p of the p-norms in C2, C3 and the bound (5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Norm {
    One,
    Two,
    Inf,
}

impl Norm {
    /// The name used in the JSON contract: "1", "2" or "inf".
    pub fn as_str(self) -> &'static str {
        match self {
            Norm::One => "1",
            Norm::Two => "2",
            Norm::Inf => "inf",
        }
    }
    /// The dual norm p* with 1/p + 1/p* = 1.
    pub fn dual(self) -> Norm {
        match self {
            Norm::One => Norm::Inf,
            Norm::Two => Norm::Two,
            Norm::Inf => Norm::One,
        }
    }
}

/// How the transform T is chosen.
#[derive(Clone, Debug, PartialEq)]
pub enum TransformChoice {
    /// Searched globally over [-10, 10]^q for the objective.
    Auto,
    /// alpha_1..alpha_q as given (length q).
    Fixed(Vec<f64>),
}

/// What the automatic transform search optimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Objective {
    /// Minimise gamma = kappa / (sigma_bar - sigma_under).
    Gain,
    /// Maximise sigma_bar - sigma_under.
    Margin,
    /// Maximise lambda_hat.
    Rate,
}

/// B of the transform box [-B, B]^q that `certify` searches and `design` designs over,
/// unless `design.transform_box` says otherwise.
pub const DEFAULT_TRANSFORM_BOX: f64 = 10.0;
/// Default distance l_i of the unicycle's hand to its wheel axis, metres.
pub const DEFAULT_HAND_OFFSET: f64 = 0.1;
/// Default simulation horizon, seconds.
pub const DEFAULT_HORIZON: f64 = 80.0;
/// Default relative tolerance of the integrator.
pub const DEFAULT_RTOL: f64 = 1e-8;

/// `[certificate]`; the default is a global certificate in the 2-norm with the transform
/// searched for the smallest gain gamma.
#[derive(Clone, Debug, PartialEq)]
pub struct CertificateSettings {
    pub norm: Norm,
    pub transform: TransformChoice,
    pub objective: Objective,
    /// Certify only where every argument of psi has |.| <= box (a local certificate).
    pub coupling_box: Option<f64>,
    /// eta of the composite norm max_i |x_i|_p / eta_i.
    pub weights: NormWeights,
}

/// The weights eta_i > 0 of the composite norm max_i |T x_i|_p / eta_i (`certificate.weights`).
/// With eta, C2_i and C3_i weigh the coupling of agent i to agent j by eta_j / eta_i, and the
/// bound (5) holds in the weighted norm: kappa gains max eta / min eta.
#[derive(Clone, Debug, PartialEq)]
pub enum NormWeights {
    /// eta_i = 1 (the seed's norm).
    Uniform,
    /// eta searched to maximise the margin (an explicit network; uniform for a family).
    Auto,
    /// eta as given, one per agent; the numbers as written are enclosed by `Spec::decimals`
    /// under `certificate.weights[i]`.
    Given(Vec<f64>),
}

impl NormWeights {
    /// The word the spec uses: "uniform", "auto" or "given".
    pub fn name(&self) -> &'static str {
        match self {
            NormWeights::Uniform => "uniform",
            NormWeights::Auto => "auto",
            NormWeights::Given(_) => "given",
        }
    }
}

impl Default for CertificateSettings {
    fn default() -> CertificateSettings {
        CertificateSettings {
            norm: Norm::Two,
            transform: TransformChoice::Auto,
            objective: Objective::Gain,
            coupling_box: None,
            weights: NormWeights::Uniform,
        }
    }
}

/// `[simulation]`; [`SimulationSettings::default_for`] gives the defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulationSettings {
    pub horizon: f64,
    /// v_l, length `dimension`.
    pub leader_velocity: Vec<f64>,
    pub rtol: f64,
    /// Initial deviations `(i, x_i - x_i*)` of the history, one vector of length `dimension`
    /// per listed agent, sorted by agent, at most one per agent; empty by default (the
    /// history starts at the desired formation).
    pub offsets: Vec<(usize, Vec<f64>)>,
}

impl SimulationSettings {
    /// The defaults for agents of dimension n: 80 s with the leader at rest, rtol 1e-8, the
    /// history at the desired formation.
    pub fn default_for(dimension: usize) -> SimulationSettings {
        SimulationSettings {
            horizon: DEFAULT_HORIZON,
            leader_velocity: vec![0.0; dimension],
            rtol: DEFAULT_RTOL,
            offsets: Vec::new(),
        }
    }
}

/// Which gain vectors `design` may change.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum GainKind {
    Leader,
    Delayed,
    Instant,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DesignObjective {
    /// Maximise the sum of the delayed gains c_k.
    Coupling,
    /// Maximise sigma_bar - sigma_under.
    Margin,
    /// Minimise gamma.
    Gain,
}

/// `[design]`; the default designs the leader and delayed gains in [0, 10] for the largest
/// delayed coupling with a margin of at least 1e-6, transforms in [-10, 10]^q.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignSettings {
    pub free: Vec<GainKind>,
    pub bounds: (f64, f64),
    pub min_margin: f64,
    /// B: transforms are searched in [-B, B]^q.
    pub transform_box: f64,
    pub objective: DesignObjective,
}

impl Default for DesignSettings {
    fn default() -> DesignSettings {
        DesignSettings {
            free: vec![GainKind::Leader, GainKind::Delayed],
            bounds: (0.0, 10.0),
            min_margin: 1e-6,
            transform_box: DEFAULT_TRANSFORM_BOX,
            objective: DesignObjective::Coupling,
        }
    }
}

/// The typeface of the report's figures: DejaVu Sans, or Libertinus Serif to match a paper's
/// serif body text (both embedded in the binary).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FigureFont {
    #[default]
    Sans,
    Serif,
}

/// The optional `[report]` table.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ReportSettings {
    pub font: FigureFont,
}
