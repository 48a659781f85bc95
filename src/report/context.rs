//! The template context shared by the HTML and the PDF report: every number already
//! formatted (bounds rounded to their safe side, see `numbers`), captions and alt texts
//! written from the results, and the provenance of the report.

use super::analysis::Analysis;
use super::document::{Drawn, Provenance, Skipped};
use super::numbers::{format, Rounding};
use crate::certify::{SearchClaim, Verdict};
use crate::sim::Amplification;
use serde::Serialize;
use serde_json::{json, Value};

const DIGITS: usize = 7;

fn down(x: f64) -> String {
    format(x, DIGITS, Rounding::Down)
}
fn up(x: f64) -> String {
    format(x, DIGITS, Rounding::Up)
}
fn near(x: f64, digits: usize) -> String {
    format(x, digits, Rounding::Nearest)
}
/// A spec input as written: the shortest decimal that reads back as the same number.
fn plain(x: f64) -> String {
    std::format!("{x}").replace('-', "−")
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
fn final_text(a: &Analysis, digits: usize) -> String {
    let v = a.sim.final_deviation;
    match a.sim.final_allowance {
        Some(al) if al > 0.01 * v => format!(
            "below {}",
            format(crate::interval::add_up(v, al), 2, Rounding::Up)
        ),
        _ => near(v, digits),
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
            let value = |k: usize, digits: usize| match (vals.get(k), res.get(k)) {
                (Some(&v), Some(&a)) if a > 0.01 * v => format!(
                    "below {}",
                    format(crate::interval::add_up(v, a), 2, Rounding::Up)
                ),
                (Some(&v), _) => near(v, digits),
                _ => near(f64::NAN, digits),
            };
            let last_k = vals.len().saturating_sub(1);
            let (first, last) = (value(0, 3), value(last_k, 3));
            let (first2, last2) = (value(0, 2), value(last_k, 2));
            let resolved = vals
                .iter()
                .zip(&res)
                .take_while(|(&v, &a)| a <= 0.01 * v)
                .count();
            let verdict = match sw.map(|s| s.verdict) {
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
                    first2,
                    last2
                ),
            )
        }
        "deviations" => {
            let (who, p) = peak(a);
            let last = final_text(a, 2);
            (
                "Deviation of every robot over time".into(),
                format!(
                    "|xᵢ(t) − xᵢ*(t)| of all {n} agents on a linear axis (top, while the \
                     deviations exceed 1% of the peak) and on a log axis down to the \
                     integrator's resolution (bottom), coloured by circle, the disturbed agent \
                     in black. Peak {} m on agent {who}; {last} m at t = {} s. Compare Fig. 4 \
                     of the seed paper.",
                    near(p, 3),
                    plain(a.sim.horizon)
                ),
                format!(
                    "Two stacked time plots of the deviation of each agent: a peak of {} metres, \
                     {last} metres at the end of the {} second run.",
                    near(p, 2),
                    plain(a.sim.horizon)
                ),
            )
        }
        "bound" => {
            let tight = a
                .sim
                .bound
                .as_ref()
                .map(|b| near(b.tightness, 3))
                .unwrap_or_else(|_| "—".into());
            (
                "The bound (5) against the simulation".into(),
                format!(
                    "The right-hand side of the bound (5) and the simulated \
                     maxᵢ |xᵢ(t) − xᵢ*(t)|{} (log scale), drawn where it exceeds the \
                     integration allowance (grey, the integrator's resolution) and ended where \
                     it falls below. {}",
                    norm_sub(a.cert.norm),
                    match &a.sim.bound {
                        Ok(b) if b.verdict == crate::sim::BoundVerdict::Holds => format!(
                            "The simulation stays below the bound beyond the integration \
                             allowance; the largest ratio of the two is {tight}."
                        ),
                        Ok(b) if b.verdict == crate::sim::BoundVerdict::BelowResolution => format!(
                            "The simulation never exceeds the bound by more than the \
                             integration allowance; at t = {} s the two differ by less than \
                             the allowance {} (below the integrator's resolution).",
                            near(b.worst.0, 4),
                            format(b.allowance, 2, Rounding::Up)
                        ),
                        Ok(b) => format!(
                            "The simulation crosses the bound by more than the integration \
                             allowance {}: the largest ratio of the two is {tight}.",
                            format(b.allowance, 2, Rounding::Up)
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
                .map(|x| near(*x, 4))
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
    let rows = vec![
        json!({ "key": "sigma_bar", "html": "σ̄", "typst": "overline(sigma)", "latex": "\\bar\\sigma",
                "value": down(c.sigma_bar), "note": "lower bound of −maxᵢ C2ᵢ (rounded down)" }),
        json!({ "key": "sigma_under", "html": "σ̲", "typst": "underline(sigma)", "latex": "\\underline{\\sigma}",
                "value": up(c.sigma_under), "note": "upper bound of maxᵢ C3ᵢ (rounded up)" }),
        json!({ "key": "margin", "html": "σ̄ − σ̲", "typst": "overline(sigma) - underline(sigma)", "latex": "\\bar\\sigma - \\underline{\\sigma}",
                "value": down(c.margin), "note": "certified when positive (rounded down)" }),
        json!({ "key": "lambda_hat", "html": "λ̂", "typst": "hat(lambda)", "latex": "\\hat\\lambda",
                "value": opt(c.lambda_hat, down), "note": "convergence rate: the positive root of λ − σ̄ + σ̲ exp(λ τmax) = 0 (rounded down)" }),
        json!({ "key": "kappa", "html": "κ", "typst": "kappa", "latex": "\\kappa",
                "value": up(c.kappa), "note": "maxᵢ ‖Tᵢ‖ · maxᵢ ‖Tᵢ⁻¹‖ (rounded up)" }),
        json!({ "key": "gamma", "html": "γ", "typst": "gamma", "latex": "\\gamma",
                "value": opt(c.gamma, up), "note": "gain from the residual disturbance to the deviation, κ/(σ̄ − σ̲) (rounded up)" }),
    ];
    let worst = [&c.c2, &c.c3]
        .iter()
        .filter_map(|r| r.worst_class)
        .collect::<Vec<_>>();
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
                "worst": worst.contains(&k.class),
            })
        })
        .collect();
    let cond = |name: &str, r: &crate::certify::ConditionReport, what: &str| {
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
        .map(|x| near(*x, 6))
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
            plain(s.half_width),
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
    let bound = match &a.sim.bound {
        Ok(b) => json!({ "applicable": true, "holds": b.holds, "verdict": b.verdict.as_str(),
                         "allowance": format(b.allowance, 2, Rounding::Up),
                         "tightness": near(b.tightness, 3),
                         "t": near(b.worst.0, 4), "reason": "" }),
        Err(why) => {
            json!({ "applicable": false, "holds": false, "tightness": "—", "t": "—", "reason": why.to_string() })
        }
    };
    let sim = json!({
        "agents": a.sim.agents,
        "horizon": plain(a.sim.horizon),
        "peak": near(p, 4),
        "peak_agent": who,
        "final": final_text(a, 3),
        "steps": a.sim.steps,
        "rejected": a.sim.rejected_steps,
        "rhs": a.sim.rhs_evaluations,
        "bound": bound,
        "per_circle": a.sim.max_deviation_per_circle.as_ref().map(|v| v.iter().map(|x| near(*x, 3)).collect::<Vec<_>>()),
    });
    let sweep = a.sweep.as_ref().map(|s| {
        json!({
            "from": s.circles.first().copied().unwrap_or(0),
            "to": s.circles.last().copied().unwrap_or(0),
            "amplified": s.amplified,
            "below_resolution": matches!(s.verdict, Amplification::BelowResolution { .. }),
            "bound_holds": s.bound_holds,
            "per_circle": s.per_circle_max.iter().enumerate().map(|(k, x)| json!({ "circle": k + 1, "value": near(*x, 4) })).collect::<Vec<_>>(),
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
            "slopes": format!("[{}, {}]", format(c.slopes.0, DIGITS, Rounding::Down), format(c.slopes.1, DIGITS, Rounding::Up)),
            "domain": match c.coupling_box {
                Some(b) => format!("|argument| ≤ {} (local certificate)", near(b, 6)),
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
        "spec_path": prov.spec_path,
        "spec_source": prov.spec_source,
        "command": prov.command,
        "versions": versions,
    })
}
