//! The certificate as a value: the verdict and every number the bound (5) uses, and its
//! JSON (the `certify --json` contract).

use super::evaluate::{Evaluation, Problem};
use super::explicit::ExplicitCheck;
use super::rate::lambda_lower;
use super::search::{score_lower, SearchOutcome};
use super::verdict::{self, Evidence, C1};
use super::{gamma_upper, CertifyOptions, Condition, Verdict};
use crate::measure::MeasureError;
use crate::network::{AgentClass, Network};
use crate::spec::{Objective, Spec};
use serde_json::{json, Value};

/// One condition in the JSON contract: `{ holds, value, worst_agent, worst_class }` (a value
/// that is not finite is `null`).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ConditionValue {
    pub holds: bool,
    pub value: f64,
    pub worst_agent: Option<usize>,
    pub worst_class: Option<AgentClass>,
}

/// C2_i and C3_i of one agent class (its JSON: the class's fields, then these).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ClassValues {
    #[serde(flatten)]
    pub class: AgentClass,
    /// Agents of this class in the instance (0 for a class only larger instances have).
    pub agents: usize,
    pub first_agent: Option<usize>,
    pub c2: f64,
    pub c3: f64,
}

/// How the transform was found.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchSummary {
    pub objective: Objective,
    pub transform_box: f64,
    pub grid_points: usize,
    pub local_starts: usize,
    pub boxes: usize,
    /// A rigorous upper bound of the score of every certifying transform in the box.
    pub upper: Option<f64>,
    /// `upper` minus a rigorous lower bound of the chosen transform's score, rounded up:
    /// `None` unless the chosen transform is proven to certify.
    pub gap: Option<f64>,
    pub complete: bool,
}

/// What a transform search has proven, in the words every output uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SearchClaim {
    /// The chosen transform certifies and no transform in the box beats it by more than
    /// `gap` (objective units): both ends rigorous.
    ProvenOptimal { gap: f64 },
    /// The chosen transform certifies; the box budget ran out with this gap still open.
    GapOpen { gap: f64 },
    /// Every box was proven to hold no certifying transform.
    ProvenNone,
    /// No transform was proven to certify, and the search did not prove that none does
    /// (`exhausted`: the box budget ran out).
    NotFound { exhausted: bool },
}

impl SearchSummary {
    /// What the search proved, with the rigorous evaluation of the chosen transform behind
    /// `gap`.
    pub fn claim(&self) -> SearchClaim {
        match (self.gap, self.complete) {
            (Some(gap), true) => SearchClaim::ProvenOptimal { gap },
            (Some(gap), false) => SearchClaim::GapOpen { gap },
            (None, true) if self.upper.is_none() => SearchClaim::ProvenNone,
            (None, complete) => SearchClaim::NotFound {
                exhausted: !complete,
            },
        }
    }
}

/// The polynomial parts of the spec's disturbances against the q layers: q layers reject the
/// polynomials of degree < q, whatever C1-C3 say.
#[derive(Clone, Debug, PartialEq)]
pub struct PolynomialCheck {
    /// The largest degree of a polynomial part in the spec (`None`: no polynomial part).
    pub degree: Option<usize>,
    /// Every polynomial part has degree < q.
    pub rejects: bool,
    /// The disturbed agent whose polynomial part has the largest degree.
    pub agent: Option<usize>,
}

impl PolynomialCheck {
    pub fn of(spec: &Spec) -> PolynomialCheck {
        let worst = spec
            .disturbances
            .iter()
            .filter_map(|d| d.degree().map(|m| (m, d.agent)))
            .fold(None, |best: Option<(usize, usize)>, (m, a)| match best {
                Some((bm, _)) if bm >= m => best,
                _ => Some((m, a)),
            });
        let degree = worst.map(|w| w.0);
        PolynomialCheck {
            degree,
            rejects: crate::spec::layers_reject(spec.protocol.layers, degree),
            agent: worst.map(|w| w.1),
        }
    }

    /// One sentence on what the layers do with the polynomial part (`None`: there is none).
    pub fn sentence(&self, layers: usize) -> Option<String> {
        let (m, agent) = (self.degree?, self.agent?);
        Some(if self.rejects {
            format!(
                "the polynomial part of the disturbances (degree {m}, agent {agent}) is rejected: {layers} layers reject degrees < {layers}"
            )
        } else {
            format!(
                "the polynomial part of the disturbance on agent {agent} has degree {m} >= q = {layers}, so it is NOT rejected ({layers} layers reject degrees < {layers} only; a protocol with {} layers that certifies would), and the bound (5) does not apply to it",
                m + 1
            )
        })
    }
}

/// A certificate: the verdict and every number the bound (5) uses.
#[derive(Clone, Debug)]
pub struct Certificate {
    pub name: String,
    pub verdict: Verdict,
    pub norm: crate::spec::Norm,
    pub layers: usize,
    pub dimension: usize,
    pub agents: usize,
    pub transform: Vec<f64>,
    pub sigma_bar: f64,
    pub sigma_under: f64,
    pub margin: f64,
    pub lambda_hat: Option<f64>,
    pub kappa: f64,
    pub gamma: Option<f64>,
    pub uniform_in_n: bool,
    pub max_in_degree: usize,
    pub local: bool,
    pub coupling_box: Option<f64>,
    pub slopes: (f64, f64),
    pub tau_max: f64,
    pub c1: ConditionValue,
    pub c2: ConditionValue,
    pub c3: ConditionValue,
    pub classes: Vec<ClassValues>,
    pub explicit: Option<ExplicitCheck>,
    pub search: Option<SearchSummary>,
    pub coupling: String,
    pub topology: String,
    /// Whether the layers reject the spec's polynomial disturbances (independent of C1-C3).
    pub polynomial: PolynomialCheck,
    /// The headroom of the delayed coupling, when it was computed (`certify` computes it).
    pub headroom: Option<super::headroom::Headroom>,
    /// For a general network: its coupling form, weights, state box and equilibrium.
    pub general: Option<super::general::GeneralSummary>,
    /// The links' own delays (`topology.delays`), of which tau_max is the largest.
    pub link_delays: Option<LinkDelaySummary>,
    /// The eta of the composite norm, when the spec asked for one (`certificate.weights`
    /// given or `"auto"`); `None` for the seed's norm, eta_i = 1.
    pub eta: Option<super::eta::EtaSummary>,
}

/// What a certificate says of per-link delays: C1-C3 do not involve them; the rate
/// lambda_hat is computed with the largest, tau_max.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkDelaySummary {
    /// Number of links.
    pub links: usize,
    /// Number of distinct delays among them.
    pub distinct: usize,
    /// The smallest constant delay (`None`: every link's delay varies).
    pub smallest: Option<f64>,
    /// The largest delay bound as given (tau_max is its rigorous upper bound).
    pub largest: f64,
    /// The link (i hears j) whose delay bound is the largest.
    pub largest_link: (usize, usize),
    /// Number of links with a time-varying delay.
    pub time_varying: usize,
    /// The CSV file they came from, as the spec wrote it.
    pub file: Option<String>,
}

impl LinkDelaySummary {
    fn of(spec: &Spec, net: &Network) -> Option<LinkDelaySummary> {
        let d = spec.topology.delays.as_ref()?;
        Some(LinkDelaySummary {
            links: d.links.len(),
            distinct: net.delays().map_or(1, |n| n.distinct.len()),
            smallest: d.smallest_constant(),
            largest: d.max(),
            largest_link: d.links[d.largest_link()],
            time_varying: d.time_varying(),
            file: d.file.clone(),
        })
    }

    fn to_json(&self) -> Value {
        json!({
            "links": self.links,
            "distinct": self.distinct,
            "smallest": opt(self.smallest),
            "largest": num(self.largest),
            "largest_link": [self.largest_link.0, self.largest_link.1],
            "time_varying": self.time_varying,
            "file": self.file,
        })
    }
}

impl Certificate {
    pub fn certified(&self) -> bool {
        matches!(self.verdict, Verdict::Certified)
    }
}

pub(super) struct Inputs<'a> {
    pub spec: &'a Spec,
    pub net: &'a Network,
    pub problem: &'a Problem,
    pub uniform: bool,
    pub alpha: Vec<f64>,
    pub rigorous: Result<Evaluation, MeasureError>,
    pub approx: Option<Evaluation>,
    pub c1: C1,
    pub explicit: Option<ExplicitCheck>,
    pub search: Option<SearchOutcome>,
    pub opts: &'a CertifyOptions,
    /// A class that fails C2 for every transform of the search box on its own.
    pub culprit: Option<AgentClass>,
    /// C2 fails at the best transform, but some transform makes C2 alone hold: the delayed
    /// couplings (C3) are what fails.
    pub c2_fixable: bool,
    pub eta: Option<super::eta::EtaSummary>,
}

fn topology_text(spec: &Spec) -> String {
    use crate::spec::TopologyKind::*;
    match &spec.topology.kind {
        Circles { circles } => format!("circles, {circles} circles"),
        Ring { agents } => format!("ring of {agents}"),
        Path { agents } => format!("path of {agents}"),
        Grid { rows, cols } => format!("grid {rows} x {cols}"),
        Edges { edges, .. } => format!("edge list, {} edges", edges.len()),
    }
}

pub(super) fn assemble(inp: Inputs<'_>) -> Certificate {
    let p = inp.problem;
    let instance = inp.net.classes();
    // The first agent of entry k of the problem's classes: of its class in the instance, or
    // the agent of a general network's row.
    let first_of = |k: usize| match &p.general {
        Some(g) => g.rows.rows[k].first_agent,
        None => instance.get(&p.classes[k]).map(|info| info.first_agent),
    };
    let c1 = ConditionValue {
        holds: inp.c1.holds(),
        value: inp.c1.value(),
        worst_agent: None,
        worst_class: None,
    };
    // The gap is measured from a rigorous lower bound of the chosen transform's score, never
    // from the search's floating-point incumbent.
    let chosen = inp
        .rigorous
        .as_ref()
        .ok()
        .and_then(|ev| score_lower(ev, inp.opts.objective, p.tau_max));
    let search = inp.search.as_ref().map(|o| SearchSummary {
        objective: inp.opts.objective,
        transform_box: inp.opts.search.transform_box,
        grid_points: o.grid_points,
        local_starts: o.local_starts,
        boxes: o.boxes,
        upper: o.upper,
        gap: o
            .upper
            .zip(chosen)
            .map(|(u, l)| crate::interval::sub_up(u, l).max(0.0)),
        complete: o.complete,
    });
    let base = |verdict: Verdict, ev: Option<&Evaluation>| {
        let nan = f64::NAN;
        let (sb, su, margin, kappa) = match ev {
            Some(e) => (e.sigma_bar(), e.sigma_under(), e.margin(), e.kappa),
            None => (nan, nan, nan, nan),
        };
        let certified = matches!(verdict, Verdict::Certified);
        let c2 = ev.map(|e| {
            let cl = p.classes[e.c2_worst];
            ConditionValue {
                holds: sb > 0.0,
                value: e.c2_max(),
                worst_agent: first_of(e.c2_worst),
                worst_class: Some(cl),
            }
        });
        let c3 = ev.map(|e| {
            let cl = p.classes[e.c3_worst];
            ConditionValue {
                holds: su < sb,
                value: e.c3_max(),
                worst_agent: first_of(e.c3_worst),
                worst_class: Some(cl),
            }
        });
        let empty = ConditionValue {
            holds: false,
            value: nan,
            worst_agent: None,
            worst_class: None,
        };
        let classes = ev
            .map(|e| {
                p.classes
                    .iter()
                    .enumerate()
                    .map(|(k, cl)| ClassValues {
                        class: *cl,
                        agents: match &p.general {
                            Some(g) => g.rows.rows[k].agents,
                            None => instance.get(cl).map_or(0, |i| i.count),
                        },
                        first_agent: first_of(k),
                        c2: e.c2[k].value,
                        c3: e.c3[k].value,
                    })
                    .collect()
            })
            .unwrap_or_default();
        Certificate {
            name: inp.spec.name.clone(),
            verdict,
            norm: p.norm,
            layers: p.gains.layers(),
            dimension: p.dimension,
            agents: inp.net.agents(),
            transform: inp.alpha.clone(),
            sigma_bar: sb,
            sigma_under: su,
            margin,
            lambda_hat: if certified {
                lambda_lower(sb, su, p.tau_max)
            } else {
                None
            },
            kappa,
            gamma: if certified {
                gamma_upper(kappa, margin)
            } else {
                None
            },
            uniform_in_n: inp.uniform,
            max_in_degree: inp.net.max_in_degree(),
            local: inp.spec.certificate.coupling_box.is_some()
                || inp
                    .spec
                    .agent
                    .custom()
                    .is_some_and(|c| c.state_box.is_some()),
            coupling_box: inp.spec.certificate.coupling_box,
            slopes: (p.slopes.lo(), p.slopes.hi()),
            tau_max: p.tau_max,
            c1: c1.clone(),
            c2: c2.unwrap_or_else(|| empty.clone()),
            c3: c3.unwrap_or(empty),
            classes,
            explicit: inp.explicit.clone(),
            search: search.clone(),
            coupling: inp.spec.protocol.coupling.to_string(),
            topology: topology_text(inp.spec),
            polynomial: PolynomialCheck::of(inp.spec),
            headroom: None,
            general: p
                .general
                .as_ref()
                .map(|g| super::general::GeneralSummary::of(inp.spec, g)),
            link_delays: LinkDelaySummary::of(inp.spec, inp.net),
            eta: inp.eta.clone(),
        }
    };
    let verdict = verdict::decide(&Evidence {
        problem: p,
        rigorous: &inp.rigorous,
        approx: inp.approx.as_ref(),
        c1: inp.c1,
        first_agent: &first_of,
        transform_box: inp.opts.search.transform_box,
        culprit: inp.culprit,
        c2_fixable: inp.c2_fixable,
        search_proved_none: inp.search.as_ref().map(|o| o.complete && o.upper.is_none()),
        unverified: p
            .general
            .as_ref()
            .and_then(|g| g.desired.as_ref()?.failure()),
    });
    // Without rigorous bounds the certificate shows the floating-point estimates.
    let ev = inp.rigorous.as_ref().ok().or(inp.approx.as_ref());
    let mut cert = base(verdict, ev);
    // The condition's worst agent is the one the verdict names.
    if let Verdict::NotCertified { failing } = &cert.verdict {
        let named = ConditionValue {
            holds: false,
            value: if failing.condition == Condition::C3 {
                cert.c3.value
            } else {
                failing.amount
            },
            worst_agent: failing.agent,
            worst_class: failing.class,
        };
        match failing.condition {
            Condition::C2 => cert.c2 = named,
            Condition::C3 => cert.c3 = named,
            Condition::C1 => {}
        }
    }
    cert
}

fn num(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

fn opt(x: Option<f64>) -> Value {
    x.map_or(Value::Null, num)
}

impl Certificate {
    /// The JSON object of `certify --json` (DESIGN.md contract plus evidence).
    pub fn to_json(&self) -> Value {
        let verdict = match &self.verdict {
            Verdict::Certified => json!({ "kind": "certified" }),
            Verdict::NotCertified { failing } => json!({
                "kind": "not_certified",
                "condition": failing.condition.name(),
                "agent": failing.agent,
                "class": failing.class,
                "amount": num(failing.amount),
                "message": failing.message,
            }),
            Verdict::Inconclusive { reason } => json!({ "kind": "inconclusive", "reason": reason }),
        };
        let objective = |o: Objective| match o {
            Objective::Gain => "gain",
            Objective::Margin => "margin",
            Objective::Rate => "rate",
        };
        let mut v = json!({
            "name": self.name,
            "certified": self.certified(),
            "verdict": verdict,
            "norm": self.norm.as_str(),
            "layers": self.layers,
            "dimension": self.dimension,
            "agents": self.agents,
            "topology": self.topology,
            "transform": self.transform,
            "sigma_bar": num(self.sigma_bar),
            "sigma_under": num(self.sigma_under),
            "margin": num(self.margin),
            "lambda_hat": opt(self.lambda_hat),
            "kappa": num(self.kappa),
            "gamma": opt(self.gamma),
            "uniform_in_n": self.uniform_in_n,
            "max_in_degree": self.max_in_degree,
            "local": self.local,
            "coupling_box": opt(self.coupling_box),
            "coupling": self.coupling,
            "slopes": [num(self.slopes.0), num(self.slopes.1)],
            "tau_max": num(self.tau_max),
            "rejects_polynomial": self.polynomial.rejects,
            "polynomial_degree": self.polynomial.degree,
            "conditions": {
                "c1": self.c1,
                "c2": self.c2,
                "c3": self.c3,
            },
            "classes": self.classes,
            "explicit": self.explicit.as_ref().map(|e| e.to_json()),
            "search": self.search.as_ref().map(|s| json!({
                "objective": objective(s.objective),
                "box": [-s.transform_box, s.transform_box],
                "grid_points": s.grid_points,
                "local_starts": s.local_starts,
                "boxes": s.boxes,
                "optimality_gap": opt(s.gap),
                "complete": s.complete,
            })),
        });
        self.headroom.iter().for_each(|h| h.add_json(&mut v));
        self.general.iter().for_each(|g| g.add_json(&mut v));
        if let Some(d) = &self.link_delays {
            v["link_delays"] = d.to_json();
        }
        if let Some(e) = &self.eta {
            v["weights"] = e.to_json();
        }
        v
    }
}
