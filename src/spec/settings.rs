//! `[agent]`, `[certificate]`, `[simulation]` and `[design]`: small tables with defaults.

use super::custom::{self, CUSTOM_FIELDS};
use super::reader::Ctx;
use super::tree::{Node, Value};
use super::types::{
    AgentModel, CertificateSettings, DesignObjective, DesignSettings, FigureFont, GainKind, Norm,
    NormWeights, Objective, ReportSettings, SimulationSettings, TransformChoice,
    DEFAULT_HAND_OFFSET,
};

/// `[agent]`; absent means hand-position. N (`agents`) sizes per-agent parameters.
pub(crate) fn agent(
    ctx: &mut Ctx<'_>,
    node: Option<&Node>,
    dimension: Option<usize>,
    agents: Option<usize>,
) -> Option<AgentModel> {
    let Some(node) = node else {
        return Some(AgentModel::HandPosition);
    };
    let table = ctx.table("agent", node, "a table ([agent])")?;
    let mut fields = vec!["model", "hand_offset"];
    fields.extend_from_slice(CUSTOM_FIELDS);
    ctx.check_fields("agent", "in [agent]", table, &fields);
    #[derive(Clone, Copy, PartialEq)]
    enum Model {
        Hand,
        Unicycle,
        Custom,
    }
    let model = match table.get("model") {
        Some(n) => ctx.choice(
            "agent.model",
            n,
            &[
                ("hand-position", Model::Hand),
                ("unicycle", Model::Unicycle),
                ("custom", Model::Custom),
            ],
        )?,
        None => Model::Hand,
    };
    let mut misplaced = false;
    for (key, _) in &table.entries {
        let name = key.name.as_str();
        let applies = match name {
            "hand_offset" => model == Model::Unicycle,
            _ if CUSTOM_FIELDS.contains(&name) => model == Model::Custom,
            _ => true,
        };
        if !applies {
            let to = if name == "hand_offset" {
                "model = \"unicycle\""
            } else {
                "model = \"custom\""
            };
            let msg = format!("agent.{name} applies only to {to}");
            ctx.error_key(&format!("agent.{name}"), key, msg, None);
            misplaced = true;
        }
    }
    if misplaced {
        return None;
    }
    match model {
        Model::Hand => Some(AgentModel::HandPosition),
        Model::Custom => custom::read(ctx, table, node, dimension, agents)
            .map(|c| AgentModel::Custom(Box::new(c))),
        Model::Unicycle => {
            if let Some(n) = dimension.filter(|&n| n != 2) {
                let msg = format!(
                    "agent.model = \"unicycle\" moves in the plane and needs dimension = 2, found {n}"
                );
                ctx.error("agent.model", table.get("model")?, msg, None);
                return None;
            }
            let hand_offset = match table.get("hand_offset") {
                Some(n) => {
                    ctx.number_where("agent.hand_offset", n, "> 0 (metres)", |v| v > 0.0, None)?
                }
                None => DEFAULT_HAND_OFFSET,
            };
            Some(AgentModel::Unicycle { hand_offset })
        }
    }
}

/// `[certificate]`; every field has a default.
pub(crate) fn certificate(
    ctx: &mut Ctx<'_>,
    node: Option<&Node>,
    layers: Option<usize>,
    agents: Option<usize>,
) -> Option<CertificateSettings> {
    let defaults = CertificateSettings::default();
    let Some(node) = node else {
        return Some(defaults);
    };
    let table = ctx.table("certificate", node, "a table ([certificate])")?;
    let fields = ["norm", "transform", "objective", "coupling_box", "weights"];
    ctx.check_fields("certificate", "in [certificate]", table, &fields);
    let norm = table
        .get("norm")
        .map_or(Some(defaults.norm), |n| norm(ctx, n));
    let transform = table
        .get("transform")
        .map_or(Some(defaults.transform.clone()), |n| {
            transform(ctx, n, layers)
        });
    let objectives = [
        ("gain", Objective::Gain),
        ("margin", Objective::Margin),
        ("rate", Objective::Rate),
    ];
    let objective = table
        .get("objective")
        .map_or(Some(defaults.objective), |n| {
            ctx.choice("certificate.objective", n, &objectives)
        });
    let coupling_box = match table.get("coupling_box") {
        Some(n) => ctx
            .number_where("certificate.coupling_box", n, "> 0", |v| v > 0.0, None)
            .map(Some),
        None => Some(defaults.coupling_box),
    };
    let weights = match table.get("weights") {
        Some(n) => norm_weights(ctx, n, agents),
        None => Some(defaults.weights),
    };
    Some(CertificateSettings {
        norm: norm?,
        transform: transform?,
        objective: objective?,
        coupling_box: coupling_box?,
        weights: weights?,
    })
}

const WEIGHTS_EXPECTED: &str =
    "\"uniform\", \"auto\", a list of N numbers eta_i > 0, or { csv = \"eta.csv\" }";

/// `weights = "uniform" | "auto" | [eta_0, ..., eta_{N-1}] | { csv = "eta.csv" }`.
fn norm_weights(ctx: &mut Ctx<'_>, node: &Node, agents: Option<usize>) -> Option<NormWeights> {
    let field = "certificate.weights";
    let values = match &node.value {
        Value::Str(_) => {
            let auto = ctx.choice(field, node, &[("uniform", false), ("auto", true)])?;
            return Some(if auto {
                NormWeights::Auto
            } else {
                NormWeights::Uniform
            });
        }
        Value::Array(items) => {
            let n = agents?;
            if items.len() != n {
                let msg = format!(
                    "{field} has {} entries but the network has {n} agents; give one eta_i > 0 per agent",
                    items.len()
                );
                ctx.error(field, node, msg, None);
                return None;
            }
            let mut values = Vec::with_capacity(n);
            for (i, item) in items.iter().enumerate() {
                let v = ctx.number_where(
                    &format!("{field}[{i}]"),
                    item,
                    "> 0",
                    |v| v > 0.0,
                    Some("eta_i scales agent i's norm: a positive number".to_string()),
                );
                values.push(v);
            }
            values.into_iter().collect::<Option<Vec<f64>>>()?
        }
        Value::Table(_) => {
            let (path, shown) = ctx.csv_file(field, node)?;
            let n = agents?;
            let column = match super::csv::read_column(&path, &shown, n) {
                Ok(c) => c,
                Err(e) => {
                    let hint = format!("a column of {n} numbers eta_i > 0, one per agent");
                    ctx.error(field, node, e.to_string(), Some(hint));
                    return None;
                }
            };
            if let Some((i, (v, _))) = column.iter().enumerate().find(|(_, (v, _))| *v <= 0.0) {
                let msg = format!("{shown}, row {}: eta_{i} = {v} must be > 0", i + 1);
                ctx.error(field, node, msg, None);
                return None;
            }
            for (i, (_, enclosure)) in column.iter().enumerate() {
                ctx.decimals.record(&format!("{field}[{i}]"), *enclosure);
            }
            column.into_iter().map(|(v, _)| v).collect()
        }
        _ => {
            ctx.wrong_type(field, node, WEIGHTS_EXPECTED);
            return None;
        }
    };
    Some(NormWeights::Given(values))
}

fn norm(ctx: &mut Ctx<'_>, node: &Node) -> Option<Norm> {
    let found = match &node.value {
        Value::Int(1) => return Some(Norm::One),
        Value::Int(2) => return Some(Norm::Two),
        Value::Str(s) if s == "1" => return Some(Norm::One),
        Value::Str(s) if s == "2" => return Some(Norm::Two),
        Value::Str(s) if s == "inf" => return Some(Norm::Inf),
        // An infinite float was reported by the pass over all numbers.
        Value::Float(f) if !f.is_finite() => return None,
        Value::Int(i) => i.to_string(),
        Value::Str(s) => format!("\"{s}\""),
        other => other.type_name().to_string(),
    };
    let msg = format!("certificate.norm must be 1, 2 or \"inf\", found {found}");
    ctx.error("certificate.norm", node, msg, None);
    None
}

fn transform(ctx: &mut Ctx<'_>, node: &Node, layers: Option<usize>) -> Option<TransformChoice> {
    let expected = "\"auto\" or an array [alpha_1, ..., alpha_q]";
    match &node.value {
        Value::Str(s) if s == "auto" => Some(TransformChoice::Auto),
        Value::Str(s) => {
            ctx.error(
                "certificate.transform",
                node,
                format!("certificate.transform must be {expected}, found \"{s}\""),
                None,
            );
            None
        }
        Value::Array(_) => {
            let alphas = ctx.numbers("certificate.transform", node)?;
            let q = layers?;
            if alphas.len() != q {
                let msg = format!("certificate.transform must have q = {q} numbers (alpha_1..alpha_{q}), found {}", alphas.len());
                ctx.error(
                    "certificate.transform",
                    node,
                    msg,
                    Some(format!("protocol.layers = {q} sets q")),
                );
                return None;
            }
            Some(TransformChoice::Fixed(alphas))
        }
        _ => {
            ctx.wrong_type("certificate.transform", node, expected);
            None
        }
    }
}

/// `[simulation]`; every field has a default. `agents` is `None` when the topology was
/// invalid (then offsets cannot be checked and count as invalid).
pub(crate) fn simulation(
    ctx: &mut Ctx<'_>,
    node: Option<&Node>,
    dimension: Option<usize>,
    agents: Option<usize>,
) -> Option<SimulationSettings> {
    let empty = super::tree::Table::default();
    let defaults = SimulationSettings::default_for(dimension.unwrap_or(0));
    let table = match node {
        Some(n) => ctx.table("simulation", n, "a table ([simulation])")?,
        None => &empty,
    };
    ctx.check_fields(
        "simulation",
        "in [simulation]",
        table,
        &["horizon", "leader_velocity", "rtol", "offsets"],
    );
    let horizon = match table.get("horizon") {
        Some(n) => ctx.number_where("simulation.horizon", n, "> 0 (seconds)", |v| v > 0.0, None),
        None => Some(defaults.horizon),
    };
    let leader_velocity = match table.get("leader_velocity") {
        Some(n) => ctx.numbers("simulation.leader_velocity", n).and_then(|v| {
            let dim = dimension?;
            if v.len() == dim {
                Some(v)
            } else {
                let msg = format!(
                    "simulation.leader_velocity must have dimension = {dim} entries, found {}",
                    v.len()
                );
                ctx.error("simulation.leader_velocity", n, msg, None);
                None
            }
        }),
        None => dimension.map(|_| defaults.leader_velocity.clone()),
    };
    let rtol = match table.get("rtol") {
        Some(n) => ctx.number_where(
            "simulation.rtol",
            n,
            "in (0, 1)",
            |v| v > 0.0 && v < 1.0,
            None,
        ),
        None => Some(defaults.rtol),
    };
    let offsets = match table.get("offsets") {
        Some(n) => super::offsets::read(ctx, n, dimension, agents),
        None => Some(defaults.offsets.clone()),
    };
    Some(SimulationSettings {
        horizon: horizon?,
        leader_velocity: leader_velocity?,
        rtol: rtol?,
        offsets: offsets?,
    })
}

/// The horizon against the integrator's resolution of time ([`crate::sim::longest_horizon`]):
/// past it the steps and the delay's breakpoints fall below the resolution of t, so such a
/// horizon is refused here rather than by the integrator mid-run. Reported at
/// `simulation.horizon`, or at `protocol.delay` when the delay is too short for any horizon
/// (or the horizon is the default).
pub(crate) fn check_horizon(
    ctx: &mut Ctx<'_>,
    simulation: Option<&Node>,
    delay: Option<&Node>,
    horizon: f64,
    tau_max: f64,
) {
    use crate::numfmt::{format as format_ascii, Rounding};
    let longest = crate::sim::longest_horizon(tau_max);
    if longest.is_some_and(|t| horizon <= t) {
        return;
    }
    let resolution = crate::sim::time_resolution(0.0, horizon);
    let span = crate::sim::DELAY_SPAN;
    let why = format!(
        "the integrator resolves time over [0, {}] s to 16 ulps of the horizon, {} s, and the \
         delay scale ({}) must span at least {span} of those units, else the steps and the \
         delay's breakpoints fall below the resolution of t",
        format_ascii(horizon, 3, Rounding::Nearest),
        format_ascii(resolution, 2, Rounding::Nearest),
        if tau_max > 0.0 {
            format!("tau_max = {} s", super::expression::num(tau_max))
        } else {
            "1 s without a delay".to_string()
        },
    );
    let horizon_node = simulation.and_then(|n| match &n.value {
        Value::Table(t) => t.get("horizon"),
        _ => None,
    });
    match (longest, horizon_node, delay) {
        (Some(t), Some(n), _) => ctx.error(
            "simulation.horizon",
            n,
            format!(
                "simulation.horizon = {} s is beyond what the integrator resolves: {why}",
                format_ascii(horizon, 3, Rounding::Nearest)
            ),
            Some(format!(
                "use a horizon of at most {} s",
                format_ascii(t, 3, Rounding::Down)
            )),
        ),
        (_, _, Some(n)) => ctx.error(
            "protocol.delay",
            n,
            format!(
                "protocol.delay = {} s is too short for the integrator: {why}",
                super::expression::num(tau_max)
            ),
            Some(match longest {
                Some(t) => format!(
                    "use a horizon of at most {} s or a longer delay",
                    format_ascii(t, 3, Rounding::Down)
                ),
                None => format!(
                    "no horizon works with a delay this short; use a delay of at least {} s",
                    format_ascii(span * resolution, 2, Rounding::Up)
                ),
            }),
        ),
        (_, Some(n), None) => ctx.error(
            "simulation.horizon",
            n,
            format!("simulation.horizon is beyond what the integrator resolves: {why}"),
            None,
        ),
        (_, None, None) => {}
    }
}

/// `[report]`, optional: `font = "sans"` (the default) or `"serif"` for the figures.
pub(crate) fn report(ctx: &mut Ctx<'_>, node: Option<&Node>) -> Option<ReportSettings> {
    let Some(node) = node else {
        return Some(ReportSettings::default());
    };
    let table = ctx.table("report", node, "a table ([report])")?;
    ctx.check_fields("report", "in [report]", table, &["font"]);
    let fonts = [("sans", FigureFont::Sans), ("serif", FigureFont::Serif)];
    let font = table.get("font").map_or(Some(FigureFont::default()), |n| {
        ctx.choice("report.font", n, &fonts)
    });
    Some(ReportSettings { font: font? })
}

/// `[design]`, optional; its fields have defaults.
pub(crate) fn design(ctx: &mut Ctx<'_>, node: &Node) -> Option<DesignSettings> {
    let table = ctx.table("design", node, "a table ([design])")?;
    let fields = ["free", "bounds", "min_margin", "transform_box", "objective"];
    ctx.check_fields("design", "in [design]", table, &fields);
    let defaults = DesignSettings::default();
    let free = match table.get("free") {
        Some(n) => free(ctx, n),
        None => Some(defaults.free.clone()),
    };
    let bounds = match table.get("bounds") {
        Some(n) => bounds(ctx, n),
        None => Some(defaults.bounds),
    };
    let min_margin = match table.get("min_margin") {
        Some(n) => ctx.number_where("design.min_margin", n, "> 0", |v| v > 0.0, None),
        None => Some(defaults.min_margin),
    };
    let transform_box = match table.get("transform_box") {
        Some(n) => ctx.number_where("design.transform_box", n, "> 0", |v| v > 0.0, None),
        None => Some(defaults.transform_box),
    };
    let objectives = [
        ("coupling", DesignObjective::Coupling),
        ("margin", DesignObjective::Margin),
        ("gain", DesignObjective::Gain),
    ];
    let objective = match table.get("objective") {
        Some(n) => ctx.choice("design.objective", n, &objectives),
        None => Some(defaults.objective),
    };
    Some(DesignSettings {
        free: free?,
        bounds: bounds?,
        min_margin: min_margin?,
        transform_box: transform_box?,
        objective: objective?,
    })
}

fn free(ctx: &mut Ctx<'_>, node: &Node) -> Option<Vec<GainKind>> {
    let items = ctx.array(
        "design.free",
        node,
        "an array of \"leader\", \"delayed\", \"instant\"",
    )?;
    let kinds = [
        ("leader", GainKind::Leader),
        ("delayed", GainKind::Delayed),
        ("instant", GainKind::Instant),
    ];
    let mut out = Vec::new();
    let mut ok = true;
    for (k, item) in items.iter().enumerate() {
        let field = format!("design.free[{k}]");
        match ctx.choice(&field, item, &kinds) {
            Some(g) if out.contains(&g) => {
                ctx.error(
                    &field,
                    item,
                    "design.free lists the same gain vector twice",
                    None,
                );
                ok = false;
            }
            Some(g) => out.push(g),
            None => ok = false,
        }
    }
    if ok && out.is_empty() {
        let hint = "e.g. free = [\"leader\", \"delayed\"]".to_string();
        ctx.error(
            "design.free",
            node,
            "design.free is empty; name at least one gain vector to design",
            Some(hint),
        );
        return None;
    }
    out.sort();
    ok.then_some(out)
}

fn bounds(ctx: &mut Ctx<'_>, node: &Node) -> Option<(f64, f64)> {
    let v = ctx.numbers("design.bounds", node)?;
    match v[..] {
        [lo, hi] if lo <= hi => Some((lo, hi)),
        [lo, hi] => {
            ctx.error(
                "design.bounds",
                node,
                format!("design.bounds [{lo}, {hi}] has lo > hi"),
                None,
            );
            None
        }
        _ => {
            let msg = format!(
                "design.bounds must be [lo, hi], two numbers, found {} entries",
                v.len()
            );
            ctx.error("design.bounds", node, msg, None);
            None
        }
    }
}
