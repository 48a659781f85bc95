//! The certificate as a value: verdict, evidence, and its JSON and human renderings.

use super::evaluate::{positive, Evaluation, Problem};
use super::explicit::ExplicitCheck;
use super::rate::lambda_lower;
use super::search::SearchOutcome;
use super::{gamma_upper, CertifyOptions};
use crate::measure::MeasureError;
use crate::network::{AgentClass, Network};
use crate::spec::{Objective, Spec, TransformChoice};
use serde_json::{json, Value};
use std::fmt::Write as _;

/// Which condition of Proposition 1 failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Condition {
    C1,
    C2,
    C3,
}

impl Condition {
    pub fn name(self) -> &'static str {
        match self {
            Condition::C1 => "C1",
            Condition::C2 => "C2",
            Condition::C3 => "C3",
        }
    }
}

/// Evidence of a failed condition.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    pub condition: Condition,
    /// The first agent of the worst class in this instance, if the class occurs in it.
    pub agent: Option<usize>,
    pub class: Option<AgentClass>,
    /// By how much the condition is violated (>= 0).
    pub amount: f64,
    pub message: String,
}

/// The outcome of a certification.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    Certified,
    NotCertified { failing: Failure },
    Inconclusive { reason: String },
}

/// One condition in the JSON contract: `{ holds, value, worst_agent }`.
#[derive(Clone, Debug, PartialEq)]
pub struct ConditionReport {
    pub holds: bool,
    pub value: f64,
    pub worst_agent: Option<usize>,
    pub worst_class: Option<AgentClass>,
}

/// C2_i and C3_i of one agent class.
#[derive(Clone, Debug, PartialEq)]
pub struct ClassReport {
    pub class: AgentClass,
    /// Agents of this class in the instance (0 for a class only larger instances have).
    pub agents: usize,
    pub first_agent: Option<usize>,
    pub c2: f64,
    pub c3: f64,
}

/// How the transform was found.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchReport {
    pub objective: Objective,
    pub half_width: f64,
    pub grid_points: usize,
    pub local_starts: usize,
    pub boxes: usize,
    pub gap: Option<f64>,
    pub complete: bool,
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
    pub c1: ConditionReport,
    pub c2: ConditionReport,
    pub c3: ConditionReport,
    pub classes: Vec<ClassReport>,
    pub explicit: Option<ExplicitCheck>,
    pub search: Option<SearchReport>,
    pub coupling: String,
    pub topology: String,
    /// The headroom of the delayed coupling, when it was computed (`certify` computes it).
    pub headroom: Option<super::headroom::Headroom>,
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
    pub c1: (bool, f64, bool),
    pub explicit: Option<ExplicitCheck>,
    pub search: Option<SearchOutcome>,
    pub opts: &'a CertifyOptions,
    /// A class that fails C2 for every transform of the search box on its own.
    pub culprit: Option<AgentClass>,
    /// C2 fails at the best transform, but some transform makes C2 alone hold: the delayed
    /// couplings (C3) are what fails.
    pub c2_fixable: bool,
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
    let first_of = |c: &AgentClass| instance.get(c).map(|info| info.first_agent);
    let (c1_holds, c1_value, c1_decided) = inp.c1;
    let c1 = ConditionReport {
        holds: c1_holds,
        value: c1_value,
        worst_agent: None,
        worst_class: None,
    };
    let search = inp.search.as_ref().map(|o| SearchReport {
        objective: inp.opts.objective,
        half_width: inp.opts.search.half_width,
        grid_points: o.grid_points,
        local_starts: o.local_starts,
        boxes: o.boxes,
        gap: o.gap,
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
            ConditionReport {
                holds: sb > 0.0,
                value: e.c2_max(),
                worst_agent: first_of(&cl),
                worst_class: Some(cl),
            }
        });
        let c3 = ev.map(|e| {
            let cl = p.classes[e.c3_worst];
            ConditionReport {
                holds: su < sb,
                value: e.c3_max(),
                worst_agent: first_of(&cl),
                worst_class: Some(cl),
            }
        });
        let empty = ConditionReport {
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
                    .map(|(k, cl)| ClassReport {
                        class: *cl,
                        agents: instance.get(cl).map_or(0, |i| i.count),
                        first_agent: first_of(cl),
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
            local: inp.spec.certificate.coupling_box.is_some(),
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
            headroom: None,
        }
    };
    let ev = match &inp.rigorous {
        Ok(e) => e,
        Err(e) => {
            return base(
                Verdict::Inconclusive {
                    reason: format!("a verified bound could not be computed: {e}"),
                },
                inp.approx.as_ref(),
            )
        }
    };
    let verdict = if !c1_decided {
        Verdict::Inconclusive {
            reason: format!("C1: psi(0) = 0 could not be decided in interval arithmetic (|psi(0)| <= {c1_value:e})"),
        }
    } else if !c1_holds {
        Verdict::NotCertified {
            failing: Failure {
                condition: Condition::C1,
                agent: None,
                class: None,
                amount: c1_value,
                message: format!("C1 fails: psi(0) != 0 (|psi(0)| >= {c1_value:e}), so the desired formation is not an equilibrium of the couplings"),
            },
        }
    } else if !positive(ev.sigma_bar()) && !inp.c2_fixable {
        let k = inp
            .culprit
            .and_then(|c| p.classes.iter().position(|x| *x == c))
            .unwrap_or(ev.c2_worst);
        let cl = p.classes[k];
        let agent = first_of(&cl);
        let value = ev.c2[k].value;
        let why = if inp.culprit.is_some() {
            format!(
                "; no transform in [-{0}, {0}]^q makes it negative for this agent alone (proven)",
                inp.opts.search.half_width
            )
        } else {
            String::new()
        };
        Verdict::NotCertified {
            failing: Failure {
                condition: Condition::C2,
                agent,
                class: Some(cl),
                amount: value,
                message: format!(
                    "C2 fails at {}: mu_{}(T_i A_bar_ii T_i^-1) + sum_j ||T_i A_bar_ij T_j^-1|| = {:.6e} >= 0, so no sigma_bar > 0 exists (exceeds by {:.6e}){why}",
                    agent_text(agent, &cl), p.norm.as_str(), value, value
                ),
            },
        }
    } else if !positive(ev.margin()) {
        let cl = p.classes[ev.c3_worst];
        let agent = first_of(&cl);
        let approx_margin = inp.approx.as_ref().map_or(f64::NAN, |a| a.margin());
        if approx_margin > 0.0 && approx_margin < 1e-12 * ev.sigma_bar().abs().max(1.0) {
            Verdict::Inconclusive {
                reason: format!("the margin sigma_bar - sigma_under ~ {approx_margin:e} is within rounding error of zero"),
            }
        } else {
            Verdict::NotCertified {
                failing: Failure {
                    condition: Condition::C3,
                    agent,
                    class: Some(cl),
                    amount: ev.sigma_under() - ev.sigma_bar(),
                    message: format!(
                        "C3 fails at {}: sum_j ||T_i B_bar_ij T_j^-1||_{} = {:.6e} >= sigma_bar = {:.6e} (exceeds by {:.6e}){}",
                        agent_text(agent, &cl),
                        p.norm.as_str(),
                        ev.sigma_under(),
                        ev.sigma_bar(),
                        ev.sigma_under() - ev.sigma_bar(),
                        if inp.c2_fixable {
                            "; transforms that make C2 hold exist, but none leaves room for the delayed couplings"
                        } else {
                            ""
                        }
                    ),
                },
            }
        }
    } else {
        Verdict::Certified
    };
    let mut cert = base(verdict, Some(ev));
    // The condition's worst agent is the one the verdict names.
    if let Verdict::NotCertified { failing } = &cert.verdict {
        let named = ConditionReport {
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

fn agent_text(agent: Option<usize>, cl: &AgentClass) -> String {
    let lead = if cl.hears_leader {
        "hears the leader"
    } else {
        "no leader link"
    };
    match agent {
        Some(a) => format!("agent {a} (in-degree {}, {lead})", cl.in_degree),
        None => format!(
            "agents of in-degree {} ({lead}) in larger instances of the family",
            cl.in_degree
        ),
    }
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

fn class_json(c: &AgentClass) -> Value {
    json!({ "hears_leader": c.hears_leader, "in_degree": c.in_degree })
}

fn cond_json(c: &ConditionReport) -> Value {
    json!({
        "holds": c.holds,
        "value": num(c.value),
        "worst_agent": c.worst_agent,
        "worst_class": c.worst_class.as_ref().map(class_json),
    })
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
                "class": failing.class.as_ref().map(class_json),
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
            "conditions": {
                "c1": cond_json(&self.c1),
                "c2": cond_json(&self.c2),
                "c3": cond_json(&self.c3),
            },
            "classes": self.classes.iter().map(|c| json!({
                "hears_leader": c.class.hears_leader,
                "in_degree": c.class.in_degree,
                "agents": c.agents,
                "first_agent": c.first_agent,
                "c2": num(c.c2),
                "c3": num(c.c3),
            })).collect::<Vec<_>>(),
            "explicit": self.explicit.as_ref().map(|e| e.to_json()),
            "search": self.search.as_ref().map(|s| json!({
                "objective": objective(s.objective),
                "box": [-s.half_width, s.half_width],
                "grid_points": s.grid_points,
                "local_starts": s.local_starts,
                "boxes": s.boxes,
                "optimality_gap": opt(s.gap),
                "complete": s.complete,
            })),
        });
        self.headroom.iter().for_each(|h| h.add_json(&mut v));
        v
    }

    /// The human summary `certify` prints: a short table and the verdict.
    pub fn render(&self, transform_choice: &TransformChoice) -> String {
        let mut s = String::new();
        let p = self.norm.as_str();
        let _ = writeln!(s, "{}", self.name);
        let _ = writeln!(
            s,
            "  {} agents ({}), q = {} layers, n = {}, tau_max = {} s, norm {}",
            self.agents, self.topology, self.layers, self.dimension, self.tau_max, p
        );
        let domain = match self.coupling_box {
            Some(b) => format!("|argument| <= {b} (local certificate)"),
            None => "all of R (global certificate)".to_string(),
        };
        let _ = writeln!(
            s,
            "  coupling psi(x) = {}, slopes in [{}, {}] over {}",
            self.coupling, self.slopes.0, self.slopes.1, domain
        );
        let alphas = self
            .transform
            .iter()
            .map(|a| format!("{a:.6}"))
            .collect::<Vec<_>>()
            .join(", ");
        let how = match (transform_choice, &self.search) {
            (TransformChoice::Auto, Some(sr)) => {
                let best = match sr.objective {
                    Objective::Margin => self.margin,
                    Objective::Gain => self.gamma.unwrap_or(f64::NAN),
                    Objective::Rate => self.lambda_hat.unwrap_or(f64::NAN),
                };
                let rel = |g: f64| format!("{g:.1e}, {:.1e} relative", g / best.abs());
                let gap = match sr.gap {
                    Some(g) if sr.complete => format!("proven optimal within {}", rel(g)),
                    Some(g) => format!(
                        "best found; optimality gap {} not closed within {} boxes",
                        rel(g),
                        sr.boxes
                    ),
                    None if sr.complete => "proven: no transform in the box certifies".to_string(),
                    None => "no certifying transform found; search budget exhausted".to_string(),
                };
                format!("searched over [-{0}, {0}]^q, {gap}", sr.half_width)
            }
            _ => "fixed".to_string(),
        };
        let _ = writeln!(s, "  transform alpha = ({alphas})  [{how}]");
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "  {:<28} {:>8} {:>14} {:>14}",
            "class", "agents", "C2_i", "C3_i"
        );
        for c in &self.classes {
            let name = format!(
                "in-degree {}, {}",
                c.class.in_degree,
                if c.class.hears_leader {
                    "leader"
                } else {
                    "no leader"
                }
            );
            let _ = writeln!(
                s,
                "  {:<28} {:>8} {:>14.6e} {:>14.6e}",
                name, c.agents, c.c2, c.c3
            );
        }
        let _ = writeln!(s);
        let row = |s: &mut String, k: &str, v: Option<f64>, note: &str| {
            let v = v.map_or("-".to_string(), |v| format!("{v:.9}"));
            let _ = writeln!(s, "  {k:<12} {v:>14}   {note}");
        };
        row(
            &mut s,
            "sigma_bar",
            Some(self.sigma_bar),
            "lower bound of -max_i C2_i",
        );
        row(
            &mut s,
            "sigma_under",
            Some(self.sigma_under),
            "upper bound of max_i C3_i",
        );
        row(
            &mut s,
            "margin",
            Some(self.margin),
            "sigma_bar - sigma_under, lower bound",
        );
        row(
            &mut s,
            "lambda_hat",
            self.lambda_hat,
            "convergence rate, lower bound",
        );
        row(
            &mut s,
            "kappa",
            Some(self.kappa),
            "||T||_G ||T^-1||_G, upper bound",
        );
        row(
            &mut s,
            "gamma",
            self.gamma,
            "kappa / margin: gain on max_i ||w_i||, upper bound",
        );
        if let Some(e) = &self.explicit {
            let _ = writeln!(
                s,
                "  explicit check over all {} agents: max C2_i = {:.6e} (agent {}), max C3_i = {:.6e} (agent {})",
                e.agents, e.c2_max, e.c2_worst_agent, e.c3_max, e.c3_worst_agent
            );
        }
        let _ = writeln!(s);
        match &self.verdict {
            Verdict::Certified => {
                let scope = if self.uniform_in_n {
                    "for every number of agents in the family"
                } else {
                    "for this graph"
                };
                let local = if self.local {
                    " (local: while every argument of psi stays within the coupling box)"
                } else {
                    ""
                };
                let _ = writeln!(
                    s,
                    "CERTIFIED {scope}{local}: C1-C3 hold with sigma_bar > sigma_under."
                );
            }
            Verdict::NotCertified { failing } => {
                let _ = writeln!(s, "NOT CERTIFIED: {}", failing.message);
            }
            Verdict::Inconclusive { reason } => {
                let _ = writeln!(s, "INCONCLUSIVE: {reason}");
            }
        }
        s.extend(self.headroom.as_ref().map(|h| h.render()));
        s
    }
}
