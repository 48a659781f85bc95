//! The figures' titles, captions and alt texts, written from the numbers of the run and
//! in the words of the topology: robots for the seed's circles, vehicles for a platoon,
//! agents otherwise.

use super::analysis::Analysis;
use super::context::{final_text, norm_sub, peak, plain, simulated};
use super::document::{Drawn, Skipped};
use super::general::{units, with_unit};
use super::numbers::Quantity;
use crate::network::Sizing;
use crate::sim::{Amplification, Sweep};
use serde::Serialize;

/// One figure as the templates list it.
#[derive(Clone, Debug, Serialize)]
pub struct FigureEntry {
    pub id: String,
    /// The figure's number among the drawn ones (as Typst counts them); 0 when skipped.
    pub number: usize,
    pub title: String,
    pub caption: String,
    pub alt: String,
    /// Empty when drawn; otherwise why the figure is not in this report.
    pub skipped: String,
}

/// How the report names the agents.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Noun {
    pub one: &'static str,
    pub many: &'static str,
    /// `one` with its indefinite article: `a robot`, `an agent`.
    pub a_one: &'static str,
}

/// Robots for the seed's formation of circles, vehicles for a platoon (a path of agents of
/// dimension n = 1), agents for every other network.
pub fn noun(a: &Analysis) -> Noun {
    use crate::spec::TopologyKind as K;
    match a.spec.topology.kind {
        K::Circles { .. } => Noun {
            one: "robot",
            many: "robots",
            a_one: "a robot",
        },
        K::Path { .. } if a.spec.dimension == 1 => Noun {
            one: "vehicle",
            many: "vehicles",
            a_one: "a vehicle",
        },
        _ => Noun {
            one: "agent",
            many: "agents",
            a_one: "an agent",
        },
    }
}

/// The sizes of the family as a sweep counts them, `lo` to `hi`: `1 to 10 circles`,
/// `3 to 50 agents`, `sides 1 to 10`.
fn size_range(a: &Analysis, sizing: Option<Sizing>, lo: usize, hi: usize) -> String {
    match sizing {
        Some(Sizing::Circles) => format!("{lo} to {hi} circles"),
        Some(Sizing::Side) => format!("sides {lo} to {hi}"),
        _ => format!("{lo} to {hi} {}", noun(a).many),
    }
}

/// A list of sizes in words: `3, 5 and 8`.
fn listed(sizes: &[usize]) -> String {
    let words: Vec<String> = sizes.iter().map(|k| k.to_string()).collect();
    match words.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
    }
}

/// The sizes a sweep ran: the whole range (`1 to 10 circles`), or the evenly spread ones
/// of a longer range (`20 of the 48 sizes from 3 to 50 agents, evenly spread: 3, 5, …`).
pub(super) fn sweep_sizes_text(a: &Analysis, sw: &Sweep) -> String {
    let (lo, hi) = (
        sw.sizes.first().copied().unwrap_or(0),
        sw.sizes.last().copied().unwrap_or(0),
    );
    let range = size_range(a, sw.sizing, lo, hi);
    if sw.sizes.len() >= a.family_sizes {
        range
    } else {
        format!(
            "{} of the {} sizes from {range}, evenly spread: {}",
            sw.sizes.len(),
            a.family_sizes,
            listed(&sw.sizes)
        )
    }
}

/// Where the deviation travels: along the string (a path), around the ring, across the
/// grid, along the graph.
fn along(a: &Analysis) -> &'static str {
    use crate::spec::TopologyKind as K;
    match a.spec.topology.kind {
        K::Path { .. } => "along the string",
        K::Ring { .. } => "around the ring",
        K::Grid { .. } => "across the grid",
        _ => "along the graph",
    }
}

/// The figures in report order: the picture of the network (one of the first three, by
/// topology, and the matrix of an explicit formation), the links' own delays when they have
/// them, then the results.
pub const FIGURE_ORDER: [&str; 11] = [
    "formation",
    "string",
    "layout",
    "adjacency",
    "link-delays",
    "per-circle",
    "per-distance",
    "deviations",
    "bound",
    "landscape",
    "delay",
];

/// Titles, captions and alt texts of the figures, numbered in report order: every figure
/// drawn or skipped (with its reason) has an entry, none is dropped; one outside
/// [`FIGURE_ORDER`] comes last.
pub fn figure_entries(a: &Analysis, drawn: &[Drawn], skipped: &[Skipped]) -> Vec<FigureEntry> {
    let mut ids: Vec<&'static str> = drawn
        .iter()
        .map(|d| d.id)
        .chain(skipped.iter().map(|s| s.id))
        .collect();
    ids.sort_by_key(|id| {
        FIGURE_ORDER
            .iter()
            .position(|o| o == id)
            .unwrap_or(usize::MAX)
    });
    ids.dedup();
    let mut out = Vec::new();
    for id in ids {
        let reason = skipped
            .iter()
            .find(|s| s.id == id)
            .map(|s| s.reason.clone());
        let (title, caption, alt) = describe(a, id);
        let number = if reason.is_none() {
            out.iter()
                .filter(|e: &&FigureEntry| e.skipped.is_empty())
                .count()
                + 1
        } else {
            0
        };
        out.push(FigureEntry {
            id: id.to_string(),
            number,
            title,
            caption,
            alt,
            skipped: reason.unwrap_or_default(),
        });
    }
    out
}

fn describe(a: &Analysis, id: &str) -> (String, String, String) {
    let n = a.net.agents();
    let u = units(&a.spec);
    match id {
        "formation" | "layout" => network_figure(a, id),
        "adjacency" => adjacency_figure(a),
        "link-delays" => link_delays_figure(a),
        "string" => string_figure(a),
        "per-distance" => per_distance(a),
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
                    "Largest {}deviation on each circle over the simulations with \
                     {} (log scale), from {} on circle 1 to {} on circle {}. \
                     {verdict} Compare Fig. 3 of the seed paper.",
                    if u.length.is_empty() {
                        ""
                    } else {
                        "hand-position "
                    },
                    sw.map(|s| sweep_sizes_text(a, s)).unwrap_or_default(),
                    with_unit(&first, u.length),
                    with_unit(&last, u.length),
                    vals.len()
                ),
                format!(
                    "Line plot on a log scale of the maximum deviation against the circle \
                     index 1 to {}, falling from {}.",
                    vals.len(),
                    with_unit(&format!("{first} to {last}"), u.words),
                ),
            )
        }
        "deviations" => {
            let (who, p) = peak(a);
            let last = final_text(a);
            let w = noun(a);
            let circles = a.net.circle_indices().is_some();
            let coloured = if circles {
                "coloured by circle".to_string()
            } else {
                let disturbed: Vec<usize> = a.spec.disturbances.iter().map(|d| d.agent).collect();
                let reached = crate::network::distances_from(a.net.graph(), &disturbed);
                format!(
                    "coloured by graph distance from the disturbance (dark near, light far{})",
                    if reached.iter().any(Option::is_none) {
                        format!(", grey for the {} no disturbance reaches", w.many)
                    } else {
                        String::new()
                    }
                )
            };
            (
                format!("Deviation of every {} over time", w.one),
                format!(
                    "|xᵢ(t) − xᵢ*(t)| of all {n} {} on a linear axis (top, while the \
                     deviations exceed 1% of the peak) and on a log axis down to the \
                     integrator's resolution (bottom), {coloured}, the disturbed {} \
                     in black. Peak {} on {} {who}; {} at t = {} s.{}",
                    w.many,
                    w.one,
                    with_unit(&simulated(p), u.length),
                    w.one,
                    with_unit(&last, u.length),
                    plain(a.sim.horizon),
                    if circles {
                        " Compare Fig. 4 of the seed paper."
                    } else {
                        ""
                    }
                ),
                format!(
                    "Two stacked time plots of the deviation of each {}: a peak of {}, \
                     {} at the end of the {} second run.",
                    w.one,
                    with_unit(&simulated(p), u.words),
                    with_unit(&last, u.words),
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
                     (seed Remark 5). {}{}",
                    d.caption_for(a.spec_delay()),
                    a.link_delays
                        .as_ref()
                        .map(|l| format!(
                            " The spec's τ_max is the delay of {}.",
                            l.attaining_words()
                        ))
                        .unwrap_or_default()
                ),
                None => String::new(),
            },
            format!(
                "Convergence rate against the delay on a logarithmic delay axis, flat for short \
                 delays and falling for long ones, with the spec's {} marked.",
                match a.spec_delay() {
                    crate::report::delay::SpecDelay::Single => "delay",
                    crate::report::delay::SpecDelay::LargestLink => "largest link delay",
                }
            ),
        ),
        _ => (id.to_string(), String::new(), String::new()),
    }
}

/// `the disturbed robot` / `the disturbed agents 0 and 5`, or `None` when no agent is.
fn disturbed_words(a: &Analysis) -> Option<String> {
    let w = noun(a);
    let agents: Vec<usize> = a.spec.disturbances.iter().map(|d| d.agent).collect();
    let mut agents = agents;
    agents.sort_unstable();
    agents.dedup();
    match agents.len() {
        0 => None,
        1 => Some(format!("the disturbed {} ({} {})", w.one, w.one, agents[0])),
        _ => Some(format!("the disturbed {} {}", w.many, listed(&agents))),
    }
}

/// The topology in a few words: `ring`, `4 × 6 grid`, `explicit graph`.
fn topology_words(a: &Analysis) -> String {
    use crate::spec::TopologyKind as K;
    match &a.spec.topology.kind {
        K::Circles { circles } => format!("{circles} circles"),
        K::Ring { .. } => "ring".into(),
        K::Path { .. } => "path".into(),
        K::Grid { rows, cols } => format!("{rows} × {cols} grid"),
        K::Edges { .. } => "explicit graph (its agents drawn on a circle)".into(),
    }
}

/// The first figure for circles (`formation`) and for rings, grids and explicit graphs
/// (`layout`): with the reference trajectory when the agents are planar, else the graph alone.
fn network_figure(a: &Analysis, id: &str) -> (String, String, String) {
    let w = noun(a);
    let n = a.net.agents();
    let circles = id == "formation";
    let ringed = disturbed_words(a)
        .map(|d| format!(", {d} ringed"))
        .unwrap_or_default();
    let v = &a.spec.simulation.leader_velocity;
    let custom = a.spec.agent.custom().is_some();
    if v.len() == 2 && !custom {
        let speed = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let trajectory = format!(
            "the leader's reference trajectory over the {} s horizon (speed {} m/s)",
            plain(a.spec.simulation.horizon),
            plain(speed)
        );
        let (title, caption) = if circles {
            (
                "Formation and reference trajectory",
                format!(
                    "The desired formation of the {n} robots around the virtual leader, \
                     coloured by circle, with the links each robot listens to{ringed}, and \
                     {trajectory}. Compare Fig. 2 of the seed paper."
                ),
            )
        } else {
            (
                "Layout and reference trajectory",
                format!(
                    "The desired positions of the {n} {} of the {} relative to the virtual \
                     leader (triangle), with the links each {} listens to{ringed}, and \
                     {trajectory}.",
                    w.many,
                    topology_words(a),
                    w.one
                ),
            )
        };
        return (
            title.into(),
            caption,
            format!(
                "Scatter plot of {n} {} positions in metres around a leader at the origin, \
                 with grey links between neighbours and a straight reference path.",
                w.one
            ),
        );
    }
    let dim = a.spec.dimension;
    (
        if circles {
            "Layout of the formation"
        } else {
            "Layout of the network"
        }
        .into(),
        format!(
            "The {n} {} of the {} as the family lays them out in the plane{}, with the links \
             each {} listens to{ringed}. {}, so the drawing shows who hears whom, not where \
             the {} are, and has no axes.",
            w.many,
            topology_words(a),
            if circles { ", coloured by circle" } else { "" },
            w.one,
            if custom {
                format!(
                    "The states are those of the custom dynamics ({dim}-dimensional), not \
                     positions"
                )
            } else {
                format!("The states are {dim}-dimensional (n = {dim})")
            },
            w.many
        ),
        format!(
            "Drawing of the network of {n} {} as dots with grey links between neighbours.",
            w.many
        ),
    )
}

/// The weight (or adjacency) matrix of an explicit graph.
fn adjacency_figure(a: &Analysis) -> (String, String, String) {
    use crate::spec::LeaderLinks;
    let w = noun(a);
    let n = a.net.agents();
    let links = a.net.graph().edges();
    let weights = a.net.weights().map(|w| w.values.as_slice());
    let (lo, hi) = weights
        .unwrap_or(&[1.0])
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
            (l.min(x), h.max(x))
        });
    let negative = lo < 0.0;
    let (title, colours) = match weights {
        None => (
            "Adjacency matrix of the network",
            "Every link has weight 1 (one colour).".to_string(),
        ),
        Some(_) if hi <= lo => (
            "Weight matrix of the network",
            format!(
                "Every link has the weight w_ij = {} (one colour).",
                plain(lo)
            ),
        ),
        Some(_) if negative => (
            "Weight matrix of the network",
            format!(
                "The colour is the weight w_ij on the scale of the colour bar, from {} to {}: \
                 blue for positive weights, red for negative ones, darker for larger |w_ij|.",
                plain(lo),
                plain(hi)
            ),
        ),
        Some(_) => (
            "Weight matrix of the network",
            format!(
                "The colour is the weight w_ij on the scale of the colour bar, from {} to {}, \
                 darker for larger weights.",
                plain(lo),
                plain(hi)
            ),
        ),
    };
    let leader = match &a.spec.topology.leader {
        LeaderLinks::All => format!("every {} hears it", w.one),
        LeaderLinks::None => format!("no {} hears it", w.one),
        LeaderLinks::Agents(v) if v.len() == 1 => format!("only {} {} hears it", w.one, v[0]),
        LeaderLinks::Agents(v) => format!("{} {} hear it", w.many, listed(v)),
    };
    let marked = disturbed_words(a)
        .map(|d| {
            format!(
                " A triangle above the matrix marks the column of {d}: the {} in it hear the \
                 disturbance first.",
                w.many
            )
        })
        .unwrap_or_default();
    let cells = match super::figures::adjacency_label_step(n) {
        1 => " Every row and column is labelled.".to_string(),
        step => format!(" The axes label every {step}th {}.", w.one),
    };
    (
        title.into(),
        format!(
            "The {n} × {n} matrix of the {links} links: row i is the listening {}, column j the \
             {} it hears; a filled cell is a link (w_ij ≠ 0), a blank one none, and the \
             diagonal (grey line) is empty. {colours} The virtual leader is not in the matrix: \
             {leader}.{marked}{cells}",
            w.one, w.one
        ),
        format!(
            "Heat map of the {n} by {n} matrix with one coloured cell per link, row i listening \
             to column j."
        ),
    )
}

/// The links' own delays: one bar per link, or their cumulative count.
fn link_delays_figure(a: &Analysis) -> (String, String, String) {
    let Some(f) = &a.link_delays else {
        return Default::default();
    };
    let links = f.links.len();
    let plain = |x| Quantity::LinkDelay.text(x);
    let tau_max = plain(f.largest);
    let largest = format!(
        "the largest, τ_max = {tau_max} s, the delay of {}",
        f.attaining_words()
    );
    let rate = "The rate λ̂ of the bound (5) is computed with τ_max (dashed line); C1–C3 do not \
                involve the delays.";
    let varying = |open: &str| match f.varying {
        0 => String::new(),
        1 => {
            let k = f.links.iter().position(|l| l.expr.is_some()).unwrap_or(0);
            let l = &f.links[k];
            format!(
                " The {open} is the time-varying delay τ_ij(t) = {} of link {}, drawn at its \
                 bound {} s.",
                l.expr.as_deref().unwrap_or_default(),
                l.name(),
                plain(l.bound)
            )
        }
        k => format!(" The {open}s are the {k} time-varying delays, each drawn at its bound."),
    };
    if f.few() {
        (
            "Delay of each link".into(),
            format!(
                "The delay τ_ij of each of the {links} links, one bar per link labelled i ← j \
                 (agent i hears agent j), from the largest down, with its value in seconds at \
                 its end. In red {largest}. {rate}{} Table 4 lists the links in the order of \
                 the spec.",
                varying("open bar")
            ),
            format!(
                "Horizontal bar chart of the {links} link delays, from {tau_max} down to {} \
                 seconds, the largest in red.",
                plain(f.smallest)
            ),
        )
    } else {
        (
            "Delays of the links".into(),
            format!(
                "How many of the {links} links have a delay τ_ij of at most τ, against τ: a \
                 step at each link's delay, {} distinct delays from {} s to {tau_max} s. The \
                 dot marks {largest}, where the count reaches all links. {rate}{}",
                f.distinct,
                plain(f.smallest),
                varying("open circle")
            ),
            format!(
                "Step plot of the number of links against the delay, rising from {} to \
                 {tau_max} seconds, where a red dot marks the largest.",
                plain(f.smallest)
            ),
        )
    }
}

/// The string diagram of a path.
fn string_figure(a: &Analysis) -> (String, String, String) {
    use crate::spec::LeaderLinks;
    let w = noun(a);
    let n = a.net.agents();
    let each = "its line ends in an arrow at each";
    let leader = match &a.spec.topology.leader {
        LeaderLinks::All => format!("Every {} hears the leader: {each}.", w.one),
        LeaderLinks::None => format!("No {} hears the leader.", w.one),
        LeaderLinks::Agents(v) if v.len() == 1 => {
            format!(
                "Only {} {} hears the leader: its line ends in an arrow there.",
                w.one, v[0]
            )
        }
        LeaderLinks::Agents(v) => {
            format!("{} {} hear the leader: {each}.", capital(w.many), listed(v))
        }
    };
    let black = disturbed_words(a)
        .map(|d| format!(" In black, {d}."))
        .unwrap_or_default();
    let cut = if super::figures::shows_every_agent(n, super::figures::Width::Column) {
        String::new()
    } else {
        format!(
            " Where the row is too long for the figure's width, “…” stands for the {} left \
             out; the first ones, the last two and the disturbed ones with their neighbours \
             are drawn.",
            w.many
        )
    };
    (
        if w.one == "vehicle" {
            "String diagram of the platoon"
        } else {
            "String diagram of the path"
        }
        .into(),
        format!(
            "The {n} {} of the path as boxes in the order of their desired positions, {} m \
             apart (indices below), and the virtual leader (triangle). An arrow runs from \
             each {} to the {} that hear it: each hears the {} before and after it, so every \
             link points both ways. {leader}{black}{cut}",
            w.many,
            plain(a.spec.topology.spacing),
            w.one,
            w.many,
            w.one,
        ),
        format!(
            "Diagram of {n} {} as boxes in a row, with double-headed arrows between neighbours \
             and arrows from the leader's line into the {} that hear it.",
            w.many, w.many
        ),
    )
}

/// The deviation against graph distance from the disturbance: the sweep's, or the single
/// simulation's when there is no sweep.
fn per_distance(a: &Analysis) -> (String, String, String) {
    let w = noun(a);
    let u = units(&a.spec);
    let sw = a.sweep.as_ref().unwrap_or(&a.single);
    let (vals, res) = (&sw.per_distance_max, &sw.per_distance_resolution);
    let value = |d: usize| match (vals.get(d), res.get(d)) {
        (Some(&v), Some(&r)) if r > 0.01 * v => format!(
            "below {}",
            Quantity::SimulatedBound.text(crate::interval::add_up(v, r))
        ),
        (Some(&v), _) => simulated(v),
        _ => simulated(f64::NAN),
    };
    let far = vals.len().saturating_sub(1);
    let (first, last) = (value(0), value(far));
    let resolved = vals
        .iter()
        .zip(res)
        .take_while(|(&v, &r)| r <= 0.01 * v)
        .count();
    let unresolved = vals.iter().zip(res).any(|(&v, &r)| r > 0.01 * v);
    let along = along(a);
    let (verdict, short) = match sw.distance_verdict {
        Amplification::Amplified { near, far } => (
            format!(
                "The deviation at distance {far} exceeds the one at distance {near} beyond the \
                 integration allowance: the disturbance is amplified {along}."
            ),
            "amplified".to_string(),
        ),
        Amplification::BelowResolution { .. } => (
            format!(
                "The deviation decreases with the distance where the integrator resolves it to \
                 1% ({}) and nowhere grows beyond the integration allowance: it is not \
                 amplified {along}, to the integrator's resolution; farther out the run cannot \
                 tell.",
                match resolved {
                    0 => "at no distance".to_string(),
                    1 => "at distance 0".to_string(),
                    r => format!("distances 0 to {}", r - 1),
                }
            ),
            "not amplified, to the integrator's resolution".to_string(),
        ),
        Amplification::NotAmplified => (
            format!(
                "The deviation decreases with the distance from the disturbance: the residual \
                 disturbance is not amplified {along}."
            ),
            "not amplified".to_string(),
        ),
    };
    let rings = if unresolved {
        format!(
            ", open circles the upper end v + a of what the {} can say where the integrator \
             does not resolve the maximum to 1%",
            if a.sweep.is_some() { "runs" } else { "run" }
        )
    } else {
        String::new()
    };
    let (over, detail, lines_alt) = match &a.sweep {
        Some(s) => {
            let shown: Vec<usize> = super::figures::shown_runs(s)
                .into_iter()
                .map(|r| s.runs[r].size)
                .collect();
            let sizes = match s.sizing {
                Some(Sizing::Circles) => format!("{} circles", listed(&shown)),
                Some(Sizing::Side) => format!("sides {}", listed(&shown)),
                _ => format!("{} {}", listed(&shown), w.many),
            };
            let evenly = if shown.len() < s.runs.len() {
                " (evenly spread over the runs that reach beyond distance 0)"
            } else {
                ""
            };
            let own = if shown.last() == s.sizes.last() && !shown.is_empty() {
                "; the largest is the simulation of the other figures"
            } else {
                ""
            };
            let coincide = match spread_of_lines(s) {
                Some(x) if x < 0.05 => format!(
                    " They lie on one another: where two or more resolve a distance, they \
                     differ by less than {}%.",
                    ((x * 100.0).ceil().max(1.0)) as u32
                ),
                _ => String::new(),
            };
            (
                format!("over the simulations with {}", sweep_sizes_text(a, s)),
                format!(
                    " Dots: the largest over all runs at each distance{rings}; lines: the runs \
                     with {sizes}{evenly}, from dark to light{own}.{coincide}"
                ),
                format!(", one line per size for {sizes}"),
            )
        }
        None => (
            format!(
                "in this report's simulation of the {} {}",
                a.net.agents(),
                w.many
            ),
            format!(
                " Dots: its maxima{rings}. There is no sweep because {}.",
                a.no_sweep.as_deref().unwrap_or("none was run")
            ),
            String::new(),
        ),
    };
    (
        format!("Maximum deviation {along}"),
        format!(
            "Largest deviation |xᵢ − xᵢ*| of the {} at each graph distance from the \
             disturbance (hops along the flow of information: {} is one hop from each {} it \
             hears) {over} (log scale), from {} at distance 0 to {} at distance \
             {far}.{detail} {verdict}",
            w.many,
            w.a_one,
            w.one,
            with_unit(&first, u.length),
            with_unit(&last, u.length),
        ),
        format!(
            "Line plot on a log scale of the maximum deviation against the distance 0 to {far} \
             from the disturbance, from {}{lines_alt}: {short}.",
            with_unit(&format!("{first} to {last}"), u.words),
        ),
    )
}

/// The largest relative difference max/min - 1 between the lines of the per-distance figure
/// ([`super::figures::shown_runs`]) at a distance two or more of them resolve; `None` when no
/// distance has two.
fn spread_of_lines(sw: &Sweep) -> Option<f64> {
    let shown = super::figures::shown_runs(sw);
    let far = sw.per_distance_max.len();
    (0..far)
        .filter_map(|d| {
            let vals: Vec<f64> = shown
                .iter()
                .filter_map(|&r| {
                    let run = &sw.runs[r];
                    let v = *run.max_deviation_per_distance.get(d)?;
                    let ok = v > 0.0 && v.is_finite() && run.resolution.unwrap_or(0.0) <= 0.01 * v;
                    ok.then_some(v)
                })
                .collect();
            (vals.len() >= 2).then(|| {
                let hi = vals.iter().copied().fold(f64::MIN, f64::max);
                let lo = vals.iter().copied().fold(f64::MAX, f64::min);
                hi / lo - 1.0
            })
        })
        .reduce(f64::max)
}

/// `word` with a capital first letter.
fn capital(word: &str) -> String {
    let mut c = word.chars();
    c.next()
        .map(|f| f.to_uppercase().chain(c).collect())
        .unwrap_or_default()
}
