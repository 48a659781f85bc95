//! The certificate of a general network (DESIGN.md, "General networks: spec version 2
//! additions"): custom dynamics f_i, weights w_ij, the neighbour form. The rows of C2 and C3
//! are enclosed agent by agent around the desired solution ([`crate::jacobian::rows`]) and
//! evaluated by the same transform search and rigorous evaluation as the formation's classes.

use std::sync::Arc;

use serde_json::{json, Value};

use super::eta::Eta;
use super::{CertifyError, Problem};
use crate::equilibrium::{desired, DesiredSolution};
use crate::jacobian::{agent_rows, rows, AgentRows, Rows, StateDomain};
use crate::network::{family_classes, AgentClass, Network};
use crate::spec::{CouplingForm, Desired, Norm, Spec};

/// What a general network's certificate rests on besides the gains.
#[derive(Clone, Debug)]
pub struct General {
    /// One row per entry of the problem's classes.
    pub rows: Rows,
    /// x* for custom agents (`None` for the formation models).
    pub desired: Option<DesiredSolution>,
    /// Every agent's row and link factors, kept when the rows are weighed with a per-agent
    /// eta (given or searched), so that another eta weighs them without enclosing the
    /// Jacobians again (`with_eta`); `None` for uniform eta.
    pub agents: Option<Arc<AgentRows>>,
    /// eta of the composite norm (`None`: eta_i = 1).
    pub eta: Option<Eta>,
}

/// Whether a spec's model is general: custom agents, weights or the neighbour form (what the
/// simulator's general model serves too). A per-agent eta also makes the certificate take the
/// agents' own rows, whatever the model ([`super::eta::per_agent`]).
pub fn is_general(spec: &Spec, net: &Network) -> bool {
    spec.agent.custom().is_some()
        || net.weights().is_some()
        || spec.protocol.coupling_form == CouplingForm::Neighbour
}

/// The problem of a general network and whether it holds for every N: it does for a family
/// of custom agents with the same parameters and x* = 0, whose rows then depend on the
/// agent's class alone (its leader link and in-degree; no weights on a family).
pub(super) fn problem(
    spec: &Spec,
    net: &Network,
    norm: Norm,
) -> Result<(Problem, bool), CertifyError> {
    build(spec, net, norm, RowSource::Uniform { classes: true })
}

/// Whether custom agents have rows that depend on their class alone: the same parameters,
/// x* = 0 and no weights w_ij (a family has none).
pub(super) fn family_rows(spec: &Spec) -> bool {
    spec.agent
        .custom()
        .is_some_and(|c| c.uniform_parameters() && c.desired == Desired::Zero)
        && spec.topology.weights.is_none()
}

/// How the rows of a general network are built.
enum RowSource {
    /// The family's class rows when `classes` and the family applies, else the agents' own.
    Uniform { classes: bool },
    /// The agents' own rows weighed with eta (`None`: eta = 1, kept re-weighable).
    PerAgent(Option<Eta>),
}

/// The problem of a general network built as `how` says, and whether it holds for every N.
fn build(
    spec: &Spec,
    net: &Network,
    norm: Norm,
    how: RowSource,
) -> Result<(Problem, bool), CertifyError> {
    let custom = spec.agent.custom();
    let desired = desired(spec, net);
    let domain = StateDomain {
        x_star: desired.as_ref().map(|d| d.enclosure.as_slice()),
        state_box: custom.and_then(|c| c.state_box),
    };
    let family = match how {
        RowSource::Uniform { classes } => family_classes(&spec.topology)
            .filter(|_| classes && family_rows(spec) && net.weights().is_none()),
        RowSource::PerAgent(_) => None,
    };
    let (rows, classes, uniform, agents, eta) = match (family, how) {
        (Some(set), _) => {
            let classes: Vec<AgentClass> = set.into_iter().collect();
            let r = crate::jacobian::class_rows(spec, net, &domain, &classes)?;
            (r, classes, true, None, None)
        }
        (None, RowSource::Uniform { .. }) => {
            let r = rows(spec, net, &domain)?;
            let classes = classes_of(&r, net);
            (r, classes, false, None, None)
        }
        (None, RowSource::PerAgent(eta)) => {
            let all = agent_rows(spec, net, &domain)?;
            let r = all.rows(eta.as_ref().map(|e| e.enclosures.as_slice()));
            let classes = classes_of(&r, net);
            (r, classes, false, Some(Arc::new(all)), eta)
        }
    };
    let slopes =
        crate::jacobian::coupling_slopes(&spec.protocol.coupling, spec.coupling_box_upper())?;
    Ok((
        Problem {
            gains: super::gains_of(spec),
            norm,
            slopes,
            dimension: spec.dimension,
            classes,
            tau_max: spec.tau_max_upper(),
            general: Some(Arc::new(General {
                rows,
                desired,
                agents,
                eta,
            })),
        },
        uniform,
    ))
}

/// The class of each row's first agent: the problem's classes of agents' own rows.
fn classes_of(rows: &Rows, net: &Network) -> Vec<AgentClass> {
    rows.rows
        .iter()
        .map(|row| net.class_of(row.first_agent.unwrap_or(0)))
        .collect()
}

/// The problem of `spec` on `net` through the agents' own rows weighed with eta (`None`:
/// eta = 1, the start of the `"auto"` search); it holds for this network only.
pub(super) fn per_agent_problem(
    spec: &Spec,
    net: &Network,
    norm: Norm,
    eta: Option<Eta>,
) -> Result<(Problem, bool), CertifyError> {
    build(spec, net, norm, RowSource::PerAgent(eta))
}

/// `p` (a per-agent problem of [`per_agent_problem`] on `net`) with its rows weighed by
/// `eta` instead; `None` when `p` does not keep its agents' rows.
pub(super) fn with_eta(p: &Problem, net: &Network, eta: Eta) -> Option<Problem> {
    let g = p.general.as_ref()?;
    let agents = g.agents.as_ref()?;
    let rows = agents.rows(Some(&eta.enclosures));
    Some(Problem {
        classes: classes_of(&rows, net),
        general: Some(Arc::new(General {
            rows,
            desired: g.desired.clone(),
            agents: Some(Arc::clone(agents)),
            eta: Some(eta),
        })),
        ..p.clone()
    })
}

/// The per-agent check of a general network at the transform `alpha`: its own rows, agent
/// by agent (also for a family, whose certificate is taken over the family's classes), as
/// an [`super::ExplicitCheck`]. `None` when a verified bound fails or the rows cannot be
/// enclosed.
pub fn agent_check(
    spec: &Spec,
    net: &Network,
    alpha: &[crate::interval::Interval],
    norm: Norm,
) -> Option<super::ExplicitCheck> {
    let (p, _) = build(spec, net, norm, RowSource::Uniform { classes: false }).ok()?;
    rows_check(&p, net, alpha)
}

/// [`agent_check`] of a problem whose rows are already the agents' own.
pub fn rows_check(
    p: &Problem,
    net: &Network,
    alpha: &[crate::interval::Interval],
) -> Option<super::ExplicitCheck> {
    let g = p.general.as_ref()?;
    let first: Vec<usize> = g
        .rows
        .rows
        .iter()
        .map(|row| row.first_agent.unwrap_or(0))
        .collect();
    let ev = super::evaluate(p, alpha, super::Mode::Upper).ok()?;
    let (c2, c3) = (ev.c2_max(), ev.c3_max());
    Some(super::ExplicitCheck {
        agents: net.agents(),
        c2_max: c2,
        c2_worst_agent: first[ev.c2_worst],
        c3_max: c3,
        c3_worst_agent: first[ev.c3_worst],
        certified: -c2 > crate::interval::max_nan(c3, 0.0),
        consistent: true,
        nonzeros: 0,
    })
}

/// What a general network's certificate says besides the numbers of the conditions.
#[derive(Clone, Debug, PartialEq)]
pub struct GeneralSummary {
    pub coupling_form: CouplingForm,
    /// Whether the couplings carry weights w_ij.
    pub weighted: bool,
    /// The state box of a local certificate of custom agents.
    pub state_box: Option<f64>,
    /// The computed equilibrium, for `desired = "equilibrium"`.
    pub equilibrium: Option<crate::equilibrium::Equilibrium>,
}

impl GeneralSummary {
    pub(super) fn of(spec: &Spec, general: &General) -> GeneralSummary {
        GeneralSummary {
            coupling_form: spec.protocol.coupling_form,
            weighted: spec.topology.weights.is_some(),
            state_box: spec.agent.custom().and_then(|c| c.state_box),
            equilibrium: general.desired.as_ref().and_then(|d| d.equilibrium.clone()),
        }
    }

    /// The lines `certify` prints on the state box and the equilibrium.
    pub fn render(&self) -> String {
        let mut s = String::new();
        if let Some(b) = self.state_box {
            s.push_str(&format!(
                "  state box |x_i - x_i*| <= {b} in every component (local certificate): the Jacobians of f_i are enclosed there\n"
            ));
        }
        if let Some(e) = &self.equilibrium {
            s.push_str(&format!("  equilibrium x*: {}\n", equilibrium_words(e)));
        }
        s
    }

    /// Adds `coupling_form`, `weighted`, `state_box` and `equilibrium` to `certify --json`.
    pub(super) fn add_json(&self, v: &mut Value) {
        v["coupling_form"] = json!(self.coupling_form.as_str());
        v["weighted"] = json!(self.weighted);
        v["state_box"] = json!(self.state_box);
        if let Some(e) = &self.equilibrium {
            v["equilibrium"] = equilibrium_json(e);
        }
    }
}

/// `{ "x": [...], "verified": bool, "radius": r, "error": e }` (radius and error null when
/// not verified).
pub fn equilibrium_json(e: &crate::equilibrium::Equilibrium) -> Value {
    let finite = |x: f64| {
        if x.is_finite() && e.verified {
            json!(x)
        } else {
            Value::Null
        }
    };
    json!({
        "x": e.x,
        "verified": e.verified,
        "radius": finite(e.radius),
        "error": finite(e.error),
        "newton_steps": e.newton_steps,
        "fixed_point_sweeps": e.fixed_point_sweeps,
        "failure": e.failure,
    })
}

/// What the equilibrium's verification showed, in words.
pub fn equilibrium_words(e: &crate::equilibrium::Equilibrium) -> String {
    let size = e.x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if e.verified {
        format!(
            "verified by the Krawczyk test: exactly one equilibrium within {} (inf-norm) of the computed x, and it lies within {} of x; max_i |x_i*| = {}",
            crate::numfmt::lower(e.radius),
            crate::numfmt::upper(e.error),
            crate::numfmt::format(size, 4, crate::numfmt::Rounding::Nearest)
        )
    } else {
        format!(
            "NOT verified ({}); nothing is certified on top of it",
            e.failure.as_deref().unwrap_or("the Krawczyk test failed")
        )
    }
}
