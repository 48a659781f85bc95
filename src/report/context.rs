//! The template context shared by the HTML and the PDF report: every number already
//! formatted (bounds rounded to their safe side, see `numbers`), captions and alt texts
//! written from the results, and the provenance of the report.

use super::analysis::Analysis;
use super::document::{Drawn, Provenance, Skipped};
use super::numbers::Quantity;
use crate::certify::{SearchClaim, Verdict};
use crate::sim::Amplification;
use serde::Serialize;
use serde_json::{json, Value};

fn down(x: f64) -> String {
    Quantity::Lower.text(x)
}
fn up(x: f64) -> String {
    Quantity::Upper.text(x)
}
fn simulated(x: f64) -> String {
    Quantity::Simulated.text(x)
}
/// A spec input as written ([`Quantity::Input`]).
fn plain(x: f64) -> String {
    Quantity::Input.text(x)
}

/// The norm's subscript: ₁, ₂ or ∞.
fn norm_sub(p: crate::spec::Norm) -> &'static str {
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

/// One figure as the templates list it.
#[derive(Clone, Debug, Serialize)]
pub struct FigureEntry {
    pub id: String,
    pub number: usize,
    pub title: String,
    pub caption: String,
    pub alt: String,
    /// Empty when drawn; otherwise why the figure is not in this report.
    pub skipped: String,
}

/// Titles, captions and alt texts of the figures, numbered in report order.
pub fn figure_entries(a: &Analysis, drawn: &[Drawn], skipped: &[Skipped]) -> Vec<FigureEntry> {
    let order = [
        "formation",
        "per-circle",
        "deviations",
        "bound",
        "landscape",
        "delay",
    ];
    let mut out = Vec::new();
    for id in order {
        let is_drawn = drawn.iter().any(|d| d.id == id);
        let reason = skipped
            .iter()
            .find(|s| s.id == id)
            .map(|s| s.reason.clone());
        if !is_drawn && reason.is_none() {
            continue;
        }
        let (title, caption, alt) = describe(a, id);
        out.push(FigureEntry {
            id: id.to_string(),
            number: out.len() + 1,
            title,
            caption,
            alt,
            skipped: reason.unwrap_or_default(),
        });
    }
    out
}

/// The deviation at the horizon as the run resolves it: the value when its integration
/// allowance is within 1% of it, else "below v + a" (rounded up).
fn final_text(a: &Analysis) -> String {
    let v = a.sim.final_deviation;
    match a.sim.final_allowance {
        Some(al) if al > 0.01 * v => format!(
            "below {}",
            Quantity::SimulatedBound.text(crate::interval::add_up(v, al))
        ),
        _ => simulated(v),
    }
}

fn peak(a: &Analysis) -> (usize, f64) {
    a.sim
        .max_deviation
        .iter()
        .enumerate()
        .fold((0, 0.0), |m, (i, &v)| if v > m.1 { (i, v) } else { m })
}

fn describe(a: &Analysis, id: &str) -> (String, String, String) {
    let n = a.net.agents();
    match id {
        "formation" => {
            let v = &a.spec.simulation.leader_velocity;
            let speed = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            (
                "Formation and reference trajectory".into(),
                format!(
                    "The desired formation of the {n} agents around the virtual leader, \
                     coloured by circle, with the links each agent listens to, and the \
                     leader's reference trajectory over the {} s horizon (speed {} m/s). \
                     Compare Fig. 2 of the seed paper.",
                    plain(a.spec.simulation.horizon),
                    plain(speed)
                ),
                format!(
                    "Scatter plot of {n} agent positions in metres around a leader at the \
                     origin, with grey links between neighbours and a straight reference path."
                ),
            )
        }
        "per-circle" => {
            let sw = a.sweep.as_ref();
            let vals = sw.map(|s| s.per_circle_max.clone()).unwrap_or_default();
            let res = sw
                .map(|s| s.per_circle_resolution.clone())
                .unwrap_or_default();
            // A maximum the integrator does not resolve to 1% is quoted as the upper end of
            // its allowance, "below v".
            let value = |k: usize| match (vals.get(k), res.get(k)) {
                (Some(&v), Some(&a)) if a > 0.01 * v => format!(
                    "below {}",
                    Quantity::SimulatedBound.text(crate::interval::add_up(v, a))
                ),
                (Some(&v), _) => simulated(v),
                _ => simulated(f64::NAN),
            };
            let last_k = vals.len().saturating_sub(1);
            let (first, last) = (value(0), value(last_k));
            let resolved = vals
                .iter()
                .zip(&res)
                .take_while(|(&v, &a)| a <= 0.01 * v)
                .count();
            let verdict = match sw.and_then(|s| s.circle_verdict) {
                Some(Amplification::Amplified { .. }) => "The deviation grows away from the disturbance: amplification.".to_string(),
                Some(Amplification::BelowResolution { .. }) => format!(
                    "The deviation decreases away from the disturbed circle where the integrator \
                     resolves it to 1% ({}) and nowhere grows beyond the integration allowance; \
                     farther out the run cannot tell.",
                    match resolved {
                        0 => "on no circle".to_string(),
                        1 => "circle 1".to_string(),
                        n => format!("circles 1 to {n}"),
                    }
                ),
                _ => "The deviation decreases away from the disturbed circle: the residual disturbance is not amplified.".to_string(),
            };
            (
                "Maximum deviation on each circle".into(),
                format!(
                    "Largest hand-position deviation on each circle over the simulations with \
                     1 to {} circles (log scale), from {} m on circle 1 to {} m on circle {}. \
                     {verdict} Compare Fig. 3 of the seed paper.",
                    vals.len(),
                    first,
                    last,
                    vals.len()
                ),
                format!(
                    "Line plot on a log scale of the maximum deviation against the circle \
                     index 1 to {}, falling from {} to {} metres.",
                    vals.len(),
                    first,
                    last
                ),
            )
        }
        "deviations" => {
            let (who, p) = peak(a);
            let last = final_text(a);
            (
                "Deviation of every robot over time".into(),
                format!(
                    "|xᵢ(t) − xᵢ*(t)| of all {n} agents on a linear axis (top, while the \
                     deviations exceed 1% of the peak) and on a log axis down to the \
                     integrator's resolution (bottom), coloured by circle, the disturbed agent \
                     in black. Peak {} m on agent {who}; {last} m at t = {} s. Compare Fig. 4 \
                     of the seed paper.",
                    simulated(p),
                    plain(a.sim.horizon)
                ),
                format!(
                    "Two stacked time plots of the deviation of each agent: a peak of {} metres, \
                     {last} metres at the end of the {} second run.",
                    simulated(p),
                    plain(a.sim.horizon)
                ),
            )
        }
        "bound" => {
            let tight = a
                .sim
                .eq5
                .as_ref()
                .map(|b| simulated(b.tightness))
                .unwrap_or_else(|_| "—".into());
            (
                "The bound (5) against the simulation".into(),
                format!(
                    "The right-hand side of the bound (5) and the simulated \
                     maxᵢ |xᵢ(t) − xᵢ*(t)|{} (log scale), drawn where it exceeds the \
                     integration allowance (grey, the integrator's resolution) and ended where \
                     it falls below. {}",
                    norm_sub(a.cert.norm),
                    match &a.sim.eq5 {
                        Ok(b) if b.verdict == crate::sim::Eq5Verdict::Holds => format!(
                            "The simulation stays below the bound beyond the integration \
                             allowance; the largest ratio of the two is {tight}."
                        ),
                        Ok(b) if b.verdict == crate::sim::Eq5Verdict::BelowResolution => format!(
                            "The simulation never exceeds the bound by more than the \
                             integration allowance; at t = {} s the two differ by less than \
                             the allowance {} (below the integrator's resolution).",
                            Quantity::Time.text(b.worst.0),
                            Quantity::SimulatedBound.text(b.allowance)
                        ),
                        Ok(b) => format!(
                            "The simulation crosses the bound by more than the integration \
                             allowance {}: the largest ratio of the two is {tight}.",
                            Quantity::SimulatedBound.text(b.allowance)
                        ),
                        Err(_) => String::new(),
                    }
                ),
                "Log-scale time plot of the bound (5) and of the simulated maximum deviation."
                    .into(),
            )
        }
        "landscape" => {
            let alphas = a
                .cert
                .transform
                .iter()
                .map(|x| Quantity::Transform.text(*x))
                .collect::<Vec<_>>()
                .join(", ");
            (
                "Certificate landscape over the transform".into(),
                format!(
                    "The margin σ̄ − σ̲ as a function of the transform parameters α (floating-point \
                     estimates on a grid), the region where it is positive (the transforms that \
                     certify), and the chosen transform α = ({alphas})."
                ),
                "Heat map of the certificate margin over the transform parameters, with the certified region outlined and the chosen transform marked."
                    .into(),
            )
        }
        "delay" => (
            "Delay trade-off".into(),
            match &a.delay {
                Some(d) => format!(
                    "The convergence rate λ̂ of the bound (5) against the delay bound τ_max \
                     (seed Remark 5). {}",
                    d.caption()
                ),
                None => String::new(),
            },
            "Convergence rate against the delay on a logarithmic delay axis, flat for short \
             delays and falling for long ones, with the spec's delay marked."
                .into(),
        ),
        _ => (id.to_string(), String::new(), String::new()),
    }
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
            certified_detail(c),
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
        _ => format!(
            "Polynomial disturbances of degree < {q} are rejected and residual ones are not \
             amplified: the bound (5) holds with {constants}."
        ),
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
fn assumptions(a: &Analysis) -> Vec<String> {
    use crate::spec::{AgentModel, LeaderLinks, TopologyKind};
    let spec = &a.spec;
    let d = plain(spec.topology.spacing);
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
            "A ring of {agents} agents {d} m apart on a circle; each hears the agents before \
             and after it."
        ),
        TopologyKind::Path { agents } => format!(
            "A path of {agents} agents {d} m apart on a line; each hears the agents before and \
             after it."
        ),
        TopologyKind::Grid { rows, cols } => {
            format!("A {rows} × {cols} grid {d} m apart; each agent hears its 4-neighbours.")
        }
        TopologyKind::Edges { agents, edges } => format!(
            "{agents} agents with the spec's {} links (agent i hears agent j for each edge \
             [i, j]); the desired positions of the figures are points {d} m apart on a circle.",
            edges.len()
        ),
    }];
    out.push(match &spec.topology.leader {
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
    out.push(format!(
        "The leader moves at the constant velocity v_l = {} m/s, from the origin.",
        vector(&spec.simulation.leader_velocity)
    ));
    out.push(match spec.agent {
        AgentModel::HandPosition => {
            "Each agent is the hand-position model x_i' = v_l + u_i + d_i (the seed's eq. (10))."
                .to_string()
        }
        AgentModel::Unicycle { hand_offset } => format!(
            "Each agent is a unicycle, feedback-linearised at a hand {} m ahead of its wheel axis.",
            plain(hand_offset)
        ),
    });
    out.push(if spec.simulation.offsets.is_empty() {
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
                "unit": "1/s", "kind": "lower bound", "note": "convergence rate of (5) at the spec's delay bound" }),
        json!({ "key": "kappa", "html": "κ", "typst": "kappa", "value": up(c.kappa),
                "unit": "", "kind": "upper bound", "note": "condition number of the transform T" }),
        json!({ "key": "gamma", "html": "γ", "typst": "gamma", "value": opt(c.gamma, up),
                "unit": "s", "kind": "upper bound", "note": "gain from the residual disturbance to the deviation" }),
    ];
    let classes: Vec<Value> = c
        .classes
        .iter()
        .map(|k| {
            json!({
                "label": class_label(k.class.hears_leader, k.class.in_degree),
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
        })
    });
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
        "per_circle": a.sim.max_deviation_per_circle.as_ref().map(|v| v.iter().map(|x| simulated(*x)).collect::<Vec<_>>()),
    });
    let sweep = a.sweep.as_ref().map(|s| {
        json!({
            "from": s.sizes.first().copied().unwrap_or(0),
            "to": s.sizes.last().copied().unwrap_or(0),
            "amplified": s.amplified,
            "below_resolution": matches!(s.circle_verdict, Some(Amplification::BelowResolution { .. })),
            "bound_holds": s.bound_holds,
            "per_circle": s.per_circle_max.iter().enumerate().map(|(k, x)| json!({ "circle": k + 1, "value": simulated(*x) })).collect::<Vec<_>>(),
        })
    });
    let delay = json!({
        "tau": plain(c.tau_max),
        "largest": if c.certified() { "unbounded: C1–C3 do not involve the delay" } else { "none: not certified" },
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
            "topology": c.topology,
            "layers": c.layers,
            "dimension": c.dimension,
            "norm": c.norm.as_str(),
            "tau": plain(c.tau_max),
            "coupling": c.coupling,
            "slopes": format!("[{}, {}]", down(c.slopes.0), up(c.slopes.1)),
            "domain": match c.coupling_box {
                Some(b) => format!("|argument| ≤ {} (local certificate)", plain(b)),
                None => "all states (global certificate)".into(),
            },
            "uniform": c.uniform_in_n,
            "max_in_degree": c.max_in_degree,
            "transform": alphas,
            "search": search.unwrap_or_else(|| "fixed by the spec".into()),
        },
        "rows": rows,
        "conditions": conditions,
        "classes": classes,
        "explicit": explicit,
        "simulation": sim,
        "sweep": sweep,
        "delay": delay,
        "figures": figures,
        "decimals": super::numbers::DECIMALS,
        "assumptions": assumptions(a),
        "design_unused": a.spec.design.is_some(),
        "digest": digest(&prov.spec_source),
        "spec_path": prov.spec_path,
        "spec_source": prov.spec_source,
        "command": prov.command,
        "versions": versions,
    })
}
