//! The words of a general network's report (DESIGN.md, "General networks: spec version 2
//! additions"): the units of custom states, the dynamics f_i with their parameters, the
//! coupling form, the weights and where they came from, the equilibrium and what its
//! verification proved, and the state box of a local certificate with whether the simulation
//! stayed in it. The formations' reports (hand-position and unicycle agents without weights)
//! do not use this module, so their words stay as they were.

use super::analysis::Analysis;
use super::context::plain;
use super::numbers::{format, Rounding};
use crate::spec::{CouplingForm, CustomAgent, Desired, ParameterValues, Spec};

/// The units the report prints its quantities in: metres for the formations (hand-position
/// and unicycle agents, whose states are positions), none for custom agents, whose states
/// carry whatever units their dynamics mean.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Units {
    /// Of a state or a deviation: `m`, or empty.
    pub length: &'static str,
    /// Of a residual disturbance (a state per second): `m/s`, or `1/s`.
    pub rate: &'static str,
    /// The length unit in words, for alt texts: `metres`, or empty.
    pub words: &'static str,
}

/// The units of `spec`'s states.
pub fn units(spec: &Spec) -> Units {
    if spec.agent.custom().is_some() {
        Units {
            length: "",
            rate: "1/s",
            words: "",
        }
    } else {
        Units {
            length: "m",
            rate: "m/s",
            words: "metres",
        }
    }
}

/// `v` followed by `unit` (a space before it), or `v` alone when there is no unit.
pub fn with_unit(v: &str, unit: &str) -> String {
    if unit.is_empty() {
        v.to_string()
    } else {
        format!("{v} {unit}")
    }
}

/// A number of a custom agent's state, to 4 significant digits.
fn state(x: f64) -> String {
    format(x, 4, Rounding::Nearest)
}

/// `a, b and c`.
fn and_list(items: &[String]) -> String {
    match items.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
    }
}

/// The CSV file a spec field was read from, as the spec's text writes it
/// (`{ csv = "w.csv" }` at `path`), unless the command line overrides the field.
fn csv_of(source: &str, command: &str, path: &[&str]) -> Option<String> {
    let field = path.join(".");
    if command.contains(&format!("--set {field}")) || command.contains(&format!("--set={field}")) {
        return None;
    }
    let table: toml::Table = toml::from_str(source).ok()?;
    let mut at = table.get(path[0])?;
    for key in &path[1..] {
        at = at.get(key)?;
    }
    at.get("csv")?.as_str().map(str::to_string)
}

/// The sentence on custom agents: the dynamics f_i with the values of their parameters
/// (per-agent ones named as such, with their range and source), the coupling form.
pub fn dynamics_words(a: &Analysis, c: &CustomAgent, source: &str, command: &str) -> String {
    let spec = &a.spec;
    let names: Vec<&str> = c.parameters.iter().map(|p| p.name.as_str()).collect();
    let f: Vec<String> = c
        .dynamics
        .iter()
        .map(|e| e.display_in(&names).to_string())
        .collect();
    let n = spec.dimension;
    let state = if n == 1 {
        "Each agent's state x_i is one number, x1 in f_i".to_string()
    } else {
        let listed = if n <= 3 {
            (1..=n)
                .map(|k| format!("x{k}"))
                .collect::<Vec<_>>()
                .join(", ")
        } else {
            format!("x1, …, x{n}")
        };
        format!("Each agent's state x_i = ({listed}) has {n} components")
    };
    let f = if n == 1 {
        format!("f_i = {}", f[0])
    } else {
        format!("f_i = ({})", f.join(", "))
    };
    let (every, per): (Vec<_>, Vec<_>) = c
        .parameters
        .iter()
        .partition(|p| matches!(p.values, ParameterValues::Every(_)));
    let mut params = Vec::new();
    let every: Vec<String> = every
        .iter()
        .filter_map(|p| match &p.values {
            ParameterValues::Every(v) => Some(format!("{} = {}", p.name, plain(*v))),
            ParameterValues::PerAgent(_) => None,
        })
        .collect();
    if !every.is_empty() {
        params.push(format!("{} for every agent", and_list(&every)));
    }
    for p in per {
        let ParameterValues::PerAgent(v) = &p.values else {
            continue;
        };
        let (lo, hi) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                (l.min(x), h.max(x))
            });
        let from = match csv_of(source, command, &["agent", "parameters", &p.name]) {
            Some(file) => format!("from {file}"),
            None => "listed in the spec".to_string(),
        };
        params.push(format!(
            "a parameter {} per agent ({from}, from {} to {})",
            p.name,
            plain(lo),
            plain(hi)
        ));
    }
    let with = if params.is_empty() {
        String::new()
    } else {
        format!(", with {}", params.join("; "))
    };
    format!(
        "{state}; it follows x_i' = f_i(x_i, t) + (its coupling terms) + d_i, where {f}{with}. {}",
        coupling_words(spec)
    )
}

/// How agent i hears its neighbours: the coupling form, the weights, psi and the gains.
fn coupling_words(spec: &Spec) -> String {
    let w = if spec.topology.weights.is_some() {
        "w_ij "
    } else {
        ""
    };
    let psi = &spec.protocol.coupling;
    // Each link's own delay, or the one delay of every link.
    let tau = if spec.topology.delays.is_some() {
        "τ_ij(t)"
    } else {
        "τ(t)"
    };
    match spec.protocol.coupling_form {
        CouplingForm::Neighbour => format!(
            "The coupling acts on the neighbours' states (coupling_form = \"neighbour\"): agent \
             i receives c_k Σ_j {w}ψ(x_j) evaluated at t − {tau} and b_k Σ_j {w}ψ(x_j) without \
             delay, ψ(x) = {psi}."
        ),
        CouplingForm::Difference => format!(
            "The coupling acts on the differences to the neighbours' states: agent i receives \
             c_k Σ_j {w}ψ(x_j − x_i) evaluated at t − {tau} and b_k Σ_j {w}ψ(x_j − x_i) without \
             delay, ψ(x) = {psi}."
        ),
    }
}

/// The weights w_ij and where they came from; `None` for an unweighted network.
pub fn weights_words(a: &Analysis, source: &str, command: &str) -> Option<String> {
    let w = a.net.weights()?;
    let (lo, hi) = w
        .values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
            (l.min(x), h.max(x))
        });
    let negative = w.values.iter().filter(|&&x| x < 0.0).count();
    let from = match csv_of(source, command, &["topology", "weights"]) {
        Some(file) => format!(
            "from the N × N matrix in {file} (row i, column j: the weight with which agent i \
             hears agent j; 0 for no link)"
        ),
        None => "given per edge in topology.weights, in the order of the edges".to_string(),
    };
    let range = if hi <= lo {
        format!("every weight {}", plain(lo))
    } else {
        format!("weights from {} to {}", plain(lo), plain(hi))
    };
    let negative = match negative {
        0 => String::new(),
        1 => ", one of them negative".to_string(),
        k => format!(", {k} of them negative"),
    };
    Some(format!(
        "Each link carries a weight w_ij {from}: {} links, {range}{negative}.",
        w.values.len()
    ))
}

/// What the deviations are measured from, for custom agents: x* = 0, or the equilibrium with
/// what its Krawczyk test proved (or that it proved nothing, and then nothing is certified).
pub fn desired_words(a: &Analysis, c: &CustomAgent) -> String {
    match c.desired {
        Desired::Zero => "Deviations are measured from x* = 0 (desired = \"zero\").".to_string(),
        Desired::Equilibrium => {
            let Some(e) = a
                .sim
                .equilibrium
                .as_ref()
                .or_else(|| a.cert.general.as_ref().and_then(|g| g.equilibrium.as_ref()))
            else {
                return "Deviations are measured from the network's equilibrium x*.".to_string();
            };
            let at = equilibrium_values(&e.x, a.spec.dimension);
            let how = computed_by(e);
            if e.verified {
                format!(
                    "Deviations are measured from the network's equilibrium x* (desired = \
                     \"equilibrium\"), computed by {how} and verified by \
                     the Krawczyk test: exactly one equilibrium lies within {} (inf-norm) of \
                     the computed x*, and it lies within {} of it. {at}",
                    format(e.radius, 3, Rounding::Down),
                    format(e.error, 2, Rounding::Up),
                )
            } else {
                format!(
                    "The network's equilibrium x* was computed by {how} but NOT \
                     verified ({}): nothing is certified on top of it, and the deviations are \
                     measured from the computed point. {at}",
                    e.failure.as_deref().unwrap_or("the Krawczyk test failed")
                )
            }
        }
    }
}

/// How the equilibrium was found: the fixed-point sweeps and Newton steps it took.
fn computed_by(e: &crate::equilibrium::Equilibrium) -> String {
    let plural = |k: usize, one: &str| format!("{k} {one}{}", if k == 1 { "" } else { "s" });
    match (e.fixed_point_sweeps, e.newton_steps) {
        (s, 0) => format!(
            "fixed-point sweeps x ← x − F(x)/diag J(x) ({})",
            plural(s, "sweep")
        ),
        (0, n) => format!("Newton's method ({})", plural(n, "step")),
        (s, n) => format!(
            "fixed-point sweeps ({}) and then Newton's method ({})",
            plural(s, "sweep"),
            plural(n, "step")
        ),
    }
}

/// x* in words: one value for every agent, or each component's range over the agents.
fn equilibrium_values(x: &[f64], n: usize) -> String {
    let agents = x.len() / n.max(1);
    if agents == 0 {
        return String::new();
    }
    let component = |k: usize| x.iter().skip(k).step_by(n).copied();
    let ranges: Vec<(String, String)> = (0..n)
        .map(|k| {
            let (lo, hi) = component(k).fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                (l.min(v), h.max(v))
            });
            (state(lo), state(hi))
        })
        .collect();
    if ranges.iter().all(|(lo, hi)| lo == hi) {
        let v: Vec<&str> = ranges.iter().map(|(lo, _)| lo.as_str()).collect();
        return if n == 1 {
            format!("Every agent's x_i* is {} (to 4 digits).", v[0])
        } else {
            format!("Every agent's x_i* is ({}) (to 4 digits).", v.join(", "))
        };
    }
    let parts: Vec<String> = ranges
        .iter()
        .enumerate()
        .map(|(k, (lo, hi))| {
            let what = if n == 1 {
                "x_i*".to_string()
            } else {
                format!("component {} of x_i*", k + 1)
            };
            if lo == hi {
                format!("{what} is {lo}")
            } else {
                format!("{what} ranges from {lo} to {hi}")
            }
        })
        .collect();
    format!(
        "Over the {agents} agents, {} (to 4 digits).",
        and_list(&parts)
    )
}

/// The state box of a local certificate in words, with the simulation's verdict on it;
/// `None` without a state box.
pub fn state_box_words(a: &Analysis) -> Option<String> {
    let b = a.spec.agent.custom()?.state_box?;
    let b = plain(b);
    let stayed = match a.sim.stayed_in_state_box {
        Some(true) => " The simulation stayed inside the box at every sample.".to_string(),
        Some(false) => " The simulation LEFT the box: the certificate does not cover this run \
                        from the time it left."
            .to_string(),
        None => String::new(),
    };
    Some(format!(
        "The certificate is local (state_box = {b}): the Jacobians of f_i are enclosed only \
         where every component of x_i − x_i* lies in [−{b}, {b}], so it holds while every \
         agent stays there.{stayed}"
    ))
}

/// The simulation's verdict on the state box, for the Simulation facts; `None` without one.
pub fn state_box_fact(a: &Analysis) -> Option<String> {
    let b = plain(a.spec.agent.custom()?.state_box?);
    Some(match a.sim.stayed_in_state_box {
        Some(true) => format!(
            "stayed inside: every component of x_i − x_i* within [−{b}, {b}] at every sample, \
             where the local certificate holds"
        ),
        Some(false) => format!(
            "LEFT the box [−{b}, {b}]: the local certificate does not cover the run from there"
        ),
        None => format!("[−{b}, {b}] in every component of x_i − x_i* (not checked)"),
    })
}
