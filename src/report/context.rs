//! The template context shared by the HTML and the PDF report: every number already
//! formatted (bounds rounded to their safe side, see `numbers`), captions and alt texts
//! written from the results, and the provenance of the report.

use super::analysis::Analysis;
pub use super::captions::{figure_entries, noun, FigureEntry, Noun};
use super::delay::SpecDelay;
use super::document::Provenance;
use super::numbers::Quantity;
use crate::certify::{SearchClaim, Verdict};
use crate::sim::Amplification;
use serde_json::{json, Value};

pub(super) fn down(x: f64) -> String {
    Quantity::Lower.text(x)
}
pub(super) fn up(x: f64) -> String {
    Quantity::Upper.text(x)
}
pub(super) fn simulated(x: f64) -> String {
    Quantity::Simulated.text(x)
}
/// A spec input as written ([`Quantity::Input`]).
pub(super) fn plain(x: f64) -> String {
    Quantity::Input.text(x)
}

/// The norm's subscript: ₁, ₂ or ∞.
pub(super) fn norm_sub(p: crate::spec::Norm) -> &'static str {
    match p.as_str() {
        "1" => "₁",
        "2" => "₂",
        _ => "∞",
    }
}

/// `k` in superscript digits.
fn superscript(k: usize) -> String {
    k.to_string()
        .chars()
        .map(|c| {
            "⁰¹²³⁴⁵⁶⁷⁸⁹"
                .chars()
                .nth(c.to_digit(10).unwrap_or(0) as usize)
                .unwrap_or(c)
        })
        .collect()
}

/// The deviation at the horizon as the run resolves it: the value when its integration
/// allowance is within 1% of it, else "below v + a" (rounded up).
pub(super) fn final_text(a: &Analysis) -> String {
    let v = a.sim.final_deviation;
    match a.sim.final_allowance {
        Some(al) if al > 0.01 * v => format!(
            "below {}",
            Quantity::SimulatedBound.text(crate::interval::add_up(v, al))
        ),
        _ => simulated(v),
    }
}

pub(super) fn peak(a: &Analysis) -> (usize, f64) {
    a.sim
        .max_deviation
        .iter()
        .enumerate()
        .fold((0, 0.0), |m, (i, &v)| if v > m.1 { (i, v) } else { m })
}

/// The verdict in words: a headline and the reason.
fn verdict(a: &Analysis) -> Value {
    let c = &a.cert;
    let (kind, headline, detail) = match &c.verdict {
        Verdict::Certified => (
            "certified",
            format!(
                "Certified{}: C1–C3 hold with σ̄ = {} > σ̲ = {} ≥ 0{}",
                if c.uniform_in_n {
                    " for every number of agents"
                } else {
                    ""
                },
                down(c.sigma_bar),
                up(c.sigma_under),
                if c.polynomial.rejects {
                    ""
                } else {
                    ", but the polynomial disturbance is not rejected"
                }
            ),
            format!(
                "{}{}{}",
                certified_detail(c),
                local_detail(c),
                eta_detail(c)
            ),
        ),
        Verdict::NotCertified { failing } => (
            "not-certified",
            format!("Not certified: {} fails", failing.condition.name()),
            failing.message.clone(),
        ),
        Verdict::Inconclusive { reason } => {
            ("inconclusive", "Inconclusive".to_string(), reason.clone())
        }
    };
    json!({ "kind": kind, "certified": c.certified(), "headline": headline, "detail": detail })
}

/// What a certificate implies for this spec's disturbances: Proposition 1's bound (5), and
/// whether the q layers reject the polynomial part the spec gives.
fn certified_detail(c: &crate::certify::Certificate) -> String {
    let constants = format!(
        "κ = {}, λ̂ = {}, γ = {}",
        up(c.kappa),
        c.lambda_hat.map(down).unwrap_or_default(),
        c.gamma.map(up).unwrap_or_default()
    );
    let q = c.layers;
    match (
        c.polynomial.rejects,
        c.polynomial.degree,
        c.polynomial.agent,
    ) {
        (false, Some(m), Some(agent)) => format!(
            "The polynomial part of the disturbance on agent {agent} has degree {m} ≥ q = {q}: \
             it is not rejected ({q} layers reject degrees < {q} only), and the bound (5) does \
             not apply to it. Residual disturbances alone are not amplified: for them the \
             bound (5) holds with {constants}."
        ),
        (_, Some(m), _) => format!(
            "The polynomial part of the disturbances (degree {m} < q = {q}) is rejected and the \
             residual part is not amplified: the bound (5) holds with {constants}."
        ),
        _ if q == 0 => format!(
            "With no integral layers (q = 0) no polynomial disturbance is rejected; residual \
             disturbances are not amplified: the bound (5) holds with {constants}."
        ),
        _ => format!(
            "Polynomial disturbances of degree < {q} are rejected and residual ones are not \
             amplified: the bound (5) holds with {constants}."
        ),
    }
}

/// The caveat of a certificate in a weighted norm (a per-agent eta with max eta / min eta > 1):
/// kappa carries the spread, and the plain norm may grow by up to it.
fn eta_detail(c: &crate::certify::Certificate) -> String {
    match c.eta.as_ref().and_then(|e| e.eta_spread()) {
        Some(spread) => format!(
            " The certificate is in the weighted norm max_i |T x_i| / η_i (certificate.weights,              max η / min η ≤ {}): κ includes that spread, and in the plain norm a deviation may              grow by up to it along the network, so this is not non-amplification in the plain              norm.",
            up(spread)
        ),
        None => String::new(),
    }
}

/// The caveat of a certificate over a state box: it holds while every agent stays inside.
fn local_detail(c: &crate::certify::Certificate) -> String {
    match c.general.as_ref().and_then(|g| g.state_box) {
        Some(b) => format!(
            " The certificate is local: it holds while every agent stays within the state box \
             (every component of x_i − x_i* in [−{0}, {0}]).",
            plain(b)
        ),
        None => String::new(),
    }
}

/// A vector as the reports print spec inputs: `(0.04, 0)`.
fn vector(v: &[f64]) -> String {
    format!(
        "({})",
        v.iter().map(|x| plain(*x)).collect::<Vec<_>>().join(", ")
    )
}

/// What the paper leaves open and this report assumes: the geometry and links of the
/// family (with the tie-break rule of the circles), the leader, the agent model, the initial
/// history and the disturbances.
fn assumptions(a: &Analysis, prov: &Provenance, figures: &[FigureEntry]) -> Vec<String> {
    use crate::spec::{AgentModel, LeaderLinks, TopologyKind};
    let spec = &a.spec;
    let d = plain(spec.topology.spacing);
    let custom = spec.agent.custom();
    // Custom states are no positions: the spacing only places the agents in the figures.
    let apart = |on: &str| {
        if custom.is_some() {
            String::new()
        } else {
            format!(" {d} m apart on {on}")
        }
    };
    let mut out = vec![match &spec.topology.kind {
        TopologyKind::Circles { circles } => {
            let inner = a.net.agents().saturating_sub(4);
            format!(
                "Circles 1 to {circles}: circle k holds 4k robots at radius {d}·k m, robot j at \
                 angle 90° + 90°·j/k. Each robot hears its two neighbours on its circle and, \
                 from circle 2 on, the nearest robot of circle k − 1; where two are equally \
                 near (robot k/2 of each quadrant of an even circle, {} of the {inner} links \
                 to an inner circle), it hears the one at the smaller angle.",
                crate::network::circles_ties(*circles)
            )
        }
        TopologyKind::Ring { agents } => format!(
            "A ring of {agents} agents{}; each hears the agents before and after it.",
            apart("a circle")
        ),
        TopologyKind::Path { agents } if spec.dimension == 1 => format!(
            "A platoon: a path of {agents} vehicles {d} m apart on a line, each vehicle's state \
             its position along it (n = 1); each hears the vehicles before and after it."
        ),
        TopologyKind::Path { agents } => format!(
            "A path of {agents} agents{}; each hears the agents before and after it.",
            apart("a line")
        ),
        TopologyKind::Grid { rows, cols } if custom.is_some() => {
            format!("A {rows} × {cols} grid; each agent hears its 4-neighbours.")
        }
        TopologyKind::Grid { rows, cols } => {
            format!("A {rows} × {cols} grid {d} m apart; each agent hears its 4-neighbours.")
        }
        TopologyKind::Edges { agents, .. } => {
            let positions = if custom.is_some() {
                String::new()
            } else {
                format!("; the desired positions are points {d} m apart on a circle")
            };
            let matrix = figures
                .iter()
                .find(|f| f.id == "adjacency" && f.skipped.is_empty())
                .map(|f| format!("; Fig. {} draws them as a matrix", f.number))
                .unwrap_or_default();
            format!(
                "{agents} agents with {} links (agent i hears agent j for each edge [i, j]{matrix}){positions}.",
                a.net.graph().edges(),
            )
        }
    }];
    if let Some(w) = super::general::weights_words(a, &prov.spec_source, &prov.command) {
        out.push(w);
    }
    if let Some(l) = &a.link_delays {
        let figure = figures
            .iter()
            .find(|f| f.id == "link-delays" && f.skipped.is_empty())
            .map(|f| f.number);
        out.push(l.words(figure));
    }
    let broadcasts = if custom.is_some() {
        ", which broadcasts each agent's desired state x_i* (the leader term −a_k l_i (x_i − x_i*))"
    } else {
        ""
    };
    out.push(match &spec.topology.leader {
        LeaderLinks::All if custom.is_some() => {
            format!("Every agent hears the virtual leader{broadcasts}.")
        }
        LeaderLinks::Agents(v) if custom.is_some() => format!(
            "Agents {} hear the virtual leader{broadcasts}.",
            v.iter()
                .map(|i| i.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
        LeaderLinks::All => "Every agent hears the virtual leader.".to_string(),
        LeaderLinks::None => "No agent hears the virtual leader.".to_string(),
        LeaderLinks::Agents(v) => format!(
            "Agents {} hear the virtual leader.",
            v.iter()
                .map(|i| i.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    });
    if spec.agent.custom().is_none() {
        out.push(format!(
            "The leader moves at the constant velocity v_l = {} m/s, from the origin.",
            vector(&spec.simulation.leader_velocity)
        ));
    }
    out.push(match &spec.agent {
        AgentModel::Custom(c) => {
            super::general::dynamics_words(a, c, &prov.spec_source, &prov.command)
        }
        AgentModel::HandPosition => {
            "Each agent is the hand-position model x_i' = v_l + u_i + d_i (the seed's eq. (10))."
                .to_string()
        }
        AgentModel::Unicycle { hand_offset } => format!(
            "Each agent is a unicycle, feedback-linearised at a hand {} m ahead of its wheel axis.",
            plain(*hand_offset)
        ),
    });
    if let Some(c) = custom {
        out.push(super::general::desired_words(a, c));
        if let Some(b) = super::general::state_box_words(a) {
            out.push(b);
        }
    }
    let layers = if spec.protocol.layers > 0 {
        " with every integral layer at r = 0"
    } else {
        ""
    };
    out.push(if custom.is_some() {
        if spec.simulation.offsets.is_empty() {
            format!("The history on [−τ_max, 0] is the desired solution x* (zero initial error){layers}.")
        } else {
            format!(
                "The history on [−τ_max, 0] is the desired solution x*{layers}, except the \
                 initial errors the spec gives for agents {}.",
                spec.simulation
                    .offsets
                    .iter()
                    .map(|(i, _)| i.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        }
    } else if spec.simulation.offsets.is_empty() {
        "The history on [−τ_max, 0] is the desired formation (zero initial error) with every \
         integral layer at r = 0."
            .to_string()
    } else {
        format!(
            "The history on [−τ_max, 0] is the desired formation with every integral layer at \
             r = 0, except the initial errors the spec gives for agents {}.",
            spec.simulation
                .offsets
                .iter()
                .map(|(i, _)| i.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )
    });
    let disturbed: Vec<String> = spec
        .disturbances
        .iter()
        .map(|d| d.agent.to_string())
        .collect();
    out.push(match disturbed.len() {
        0 => "No agent is disturbed.".to_string(),
        1 => format!(
            "Only agent {} is disturbed, as the spec gives.",
            disturbed[0]
        ),
        _ => format!(
            "Agents {} are disturbed, as the spec gives.",
            disturbed.join(", ")
        ),
    });
    out
}

/// The SHA-256 of the spec's text, in hex: the spec a report was made from, without a
/// timestamp (reports stay byte-identical).
pub fn digest(source: &str) -> String {
    use sha2::{Digest, Sha256};
    Sha256::digest(source.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

fn class_label(hears_leader: bool, in_degree: usize) -> String {
    format!(
        "in-degree {in_degree}, {}",
        if hears_leader {
            "hears the leader"
        } else {
            "no leader link"
        }
    )
}

/// The whole context.
pub fn build(a: &Analysis, prov: &Provenance, figures: &[FigureEntry]) -> Value {
    let c = &a.cert;
    let opt = |v: Option<f64>, f: fn(f64) -> String| v.map(f).unwrap_or_else(|| "—".into());
    // What each constant is; their definitions are typeset by the templates, under (5).
    let rows = vec![
        json!({ "key": "sigma_bar", "html": "σ̄", "typst": "overline(sigma)", "value": down(c.sigma_bar),
                "unit": "1/s", "kind": "lower bound", "note": "rate of C2: how fast each agent's undelayed part contracts" }),
        json!({ "key": "sigma_under", "html": "σ̲", "typst": "underline(sigma)", "value": up(c.sigma_under),
                "unit": "1/s", "kind": "upper bound", "note": "gain of C3: how strongly the delayed couplings act" }),
        json!({ "key": "margin", "html": "σ̄ − σ̲", "typst": "overline(sigma) - underline(sigma)", "value": down(c.margin),
                "unit": "1/s", "kind": "lower bound", "note": "certified when positive" }),
        json!({ "key": "lambda_hat", "html": "λ̂", "typst": "hat(lambda)", "value": opt(c.lambda_hat, down),
                "unit": "1/s", "kind": "lower bound", "note": match a.spec_delay() {
                    SpecDelay::Single => "convergence rate of (5) at the spec's delay bound",
                    SpecDelay::LargestLink => "convergence rate of (5) at τ_max, the largest link delay",
                } }),
        json!({ "key": "kappa", "html": "κ", "typst": "kappa", "value": up(c.kappa),
                "unit": "", "kind": "upper bound", "note": "condition number of the transform T" }),
        json!({ "key": "gamma", "html": "γ", "typst": "gamma", "value": opt(c.gamma, up),
                "unit": "s", "kind": "upper bound", "note": "gain from the residual disturbance to the deviation" }),
    ];
    // A general network's rows are agents' own (their dynamics, weights and slopes), each
    // named by its first agent and standing for the agents whose rows it bounds.
    let agent_rows = c.general.is_some() && !c.uniform_in_n;
    let classes: Vec<Value> = c
        .classes
        .iter()
        .map(|k| {
            let label = match k.first_agent {
                Some(i) if agent_rows => format!(
                    "like agent {i} ({})",
                    class_label(k.class.hears_leader, k.class.in_degree)
                ),
                _ => class_label(k.class.hears_leader, k.class.in_degree),
            };
            json!({
                "label": label,
                "agents": k.agents,
                "first_agent": k.first_agent.map(|i| i.to_string()).unwrap_or_else(|| "—".into()),
                "c2": up(k.c2),
                "c3": up(k.c3),
                "c2_worst": c.c2.worst_class == Some(k.class),
                "c3_worst": c.c3.worst_class == Some(k.class),
            })
        })
        .collect();
    let cond = |name: &str, r: &crate::certify::ConditionValue, what: &str| {
        json!({
            "name": name,
            "holds": r.holds,
            "value": up(r.value),
            "worst_agent": r.worst_agent.map(|i| i.to_string()).unwrap_or_else(|| "—".into()),
            "what": what,
        })
    };
    let conditions = vec![
        cond(
            "C1",
            &c.c1,
            "ψ(0) = 0: the desired formation zeroes every coupling",
        ),
        cond(
            "C2",
            &c.c2,
            "maxᵢ [μₚ(Tᵢ Āᵢᵢ Tᵢ⁻¹) + Σⱼ≠ᵢ ‖Tᵢ Āᵢⱼ Tⱼ⁻¹‖ₚ] = −σ̄",
        ),
        cond("C3", &c.c3, "maxᵢ Σⱼ ‖Tᵢ B̄ᵢⱼ Tⱼ⁻¹‖ₚ = σ̲"),
    ];
    let alphas = c
        .transform
        .iter()
        .map(|x| Quantity::Transform.text(*x))
        .collect::<Vec<_>>()
        .join(", ");
    let search = c.search.as_ref().map(|s| {
        let how = match s.claim() {
            SearchClaim::ProvenOptimal { gap } => {
                format!("proven optimal within {} (absolute)", up(gap))
            }
            SearchClaim::GapOpen { gap } => format!("best found; gap {} not closed", up(gap)),
            SearchClaim::ProvenNone => "proven: no transform in the box certifies".into(),
            SearchClaim::NotFound { exhausted: true } => {
                "no transform proven to certify; search budget exhausted".into()
            }
            SearchClaim::NotFound { exhausted: false } => "no transform proven to certify".into(),
        };
        format!(
            "searched over [−{0}, {0}]{1} ({2} grid points, {3} boxes): {how}",
            plain(s.transform_box),
            superscript(c.layers),
            s.grid_points,
            s.boxes
        )
    });
    let explicit = c.explicit.as_ref().map(|e| {
        json!({
            "agents": e.agents,
            "c2": up(e.c2_max),
            "c2_agent": e.c2_worst_agent,
            "c3": up(e.c3_max),
            "c3_agent": e.c3_worst_agent,
            "certified": e.certified,
            "consistent": e.consistent,
            "general": c.general.is_some(),
        })
    });
    let units = super::general::units(&a.spec);
    let (who, p) = peak(a);
    let bound = match &a.sim.eq5 {
        Ok(b) => json!({ "applicable": true, "holds": b.holds, "verdict": b.verdict.as_str(),
                         "h_x": up(b.terms.h_x), "h_zeta": up(b.terms.h_zeta), "w": up(b.terms.residual),
                         "allowance": Quantity::SimulatedBound.text(b.allowance),
                         "tightness": simulated(b.tightness),
                         "t": Quantity::Time.text(b.worst.0), "reason": "" }),
        Err(why) => {
            json!({ "applicable": false, "holds": false, "tightness": "—", "t": "—", "reason": why.to_string() })
        }
    };
    let sim = json!({
        "agents": a.sim.agents,
        "horizon": plain(a.sim.horizon),
        "peak": simulated(p),
        "peak_agent": who,
        "final": final_text(a),
        "steps": a.sim.steps,
        "rejected": a.sim.rejected_steps,
        "rhs": a.sim.rhs_evaluations,
        "bound": bound,
        "state_box": super::general::state_box_fact(a),
        "per_circle": a.sim.max_deviation_per_circle.as_ref().map(|v| v.iter().map(|x| simulated(*x)).collect::<Vec<_>>()),
    });
    let sweep = a.sweep.as_ref().map(|s| {
        let unresolved = |v: Option<Amplification>| matches!(v, Some(Amplification::BelowResolution { .. }));
        json!({
            "sizes": super::captions::sweep_sizes_text(a, s),
            "rules": if s.circle_verdict.is_some() { "per circle and along the graph" } else { "along the graph" },
            "amplified": s.amplified,
            "below_resolution": !s.amplified && (unresolved(s.circle_verdict) || unresolved(Some(s.distance_verdict))),
            "bound_holds": s.bound_holds,
            "per_circle": s.per_circle_max.iter().enumerate().map(|(k, x)| json!({ "circle": k + 1, "value": simulated(*x) })).collect::<Vec<_>>(),
        })
    });
    let delay = json!({
        "tau": plain(c.tau_max),
        "largest": match (c.certified(), a.spec_delay()) {
            (false, _) => "none: not certified",
            (true, SpecDelay::Single) => "unbounded: C1–C3 do not involve the delay",
            (true, SpecDelay::LargestLink) => "unbounded: C1–C3 do not involve the link delays",
        },
    });
    // The links one by one, when they are few enough to list (Table 4).
    let link_table = a.link_delays.as_ref().filter(|l| l.few()).map(|l| {
        l.links
            .iter()
            .enumerate()
            .map(|(k, d)| {
                json!({
                    "link": d.name(),
                    "value": Quantity::LinkDelay.text(d.bound),
                    "expr": d.expr.clone().unwrap_or_default(),
                    "largest": l.attains(k),
                })
            })
            .collect::<Vec<_>>()
    });
    let versions = super::versions::list()
        .iter()
        .map(|(n, v)| json!({ "name": n, "version": v }))
        .collect::<Vec<_>>();
    json!({
        "title": a.spec.name,
        "verdict": verdict(a),
        "summary": {
            "agents": c.agents,
            "noun": noun(a).many,
            "topology": c.topology,
            "layers": c.layers,
            "dimension": c.dimension,
            "norm": c.norm.as_str(),
            "tau": plain(c.tau_max),
            "coupling": c.coupling,
            "slopes": format!("[{}, {}]", down(c.slopes.0), up(c.slopes.1)),
            "domain": match (c.coupling_box, c.general.as_ref().and_then(|g| g.state_box)) {
                (Some(b), _) => format!("|argument| ≤ {} (local certificate)", plain(b)),
                (None, Some(b)) => format!(
                    "all arguments; the Jacobians of f_i over the state box |x_i − x_i*| ≤ {} in every component (local certificate)",
                    plain(b)
                ),
                (None, None) => "all states (global certificate)".into(),
            },
            "uniform": c.uniform_in_n,
            "max_in_degree": c.max_in_degree,
            "transform": alphas,
            "search": search.unwrap_or_else(|| "fixed by the spec".into()),
        },
        "rows": rows,
        "conditions": conditions,
        "classes": classes,
        "agent_rows": agent_rows,
        "units": { "length": units.length, "rate": units.rate },
        "explicit": explicit,
        "simulation": sim,
        "sweep": sweep,
        "no_sweep": a.no_sweep,
        "delay": delay,
        "link_table": link_table,
        "link_varying": a.link_delays.as_ref().is_some_and(|l| l.varying > 0),
        "figures": figures,
        "decimals": super::numbers::DECIMALS,
        "assumptions": assumptions(a, prov, figures),
        "design_unused": a.spec.design.is_some(),
        "digest": digest(&prov.spec_source),
        "spec_path": prov.spec_path,
        "spec_source": prov.spec_source,
        "command": prov.command,
        "versions": versions,
    })
}
