//! TOML formation spec, version 1 (DESIGN.md, "Spec file"): parsing with spans, `--set`
//! overrides, defaults, validation and diagnostics.
//!
//! [`parse`] turns the text of a spec file into the checked [`Spec`]; nothing downstream
//! interprets strings. Every problem found is reported in one pass as a [`Diagnostic`] naming
//! the dotted field, its line and column (in the file, or in the `--set` override that
//! supplied the value) and what would be valid. The library does no file I/O: the CLI reads
//! the file and renders the diagnostics with [`Diagnostics::render`].
//!
//! Defaults: `name` = the file stem of `origin` ("unnamed" if empty), `dimension` = 2,
//! `topology.spacing` = 1.0 m, `topology.leader` = "all", `agent.model` = "hand-position",
//! `agent.hand_offset` = 0.1 m (unicycle only), `protocol.layers` = 2,
//! `protocol.instant_gains` = zeros, `protocol.coupling` = "x", no disturbance; the tables
//! `[certificate]`, `[simulation]`, `[design]` and `[report]` take their defaults from
//! [`CertificateSettings::default`], [`SimulationSettings::default_for`],
//! [`DesignSettings::default`] and [`ReportSettings::default`].

mod csv;
mod custom;
mod decimals;
mod delays;
mod diag;
mod disturbance;
mod domains;
mod expression;
mod offsets;
mod overrides;
mod protocol;
mod reader;
mod settings;
mod topology;
mod tree;
mod types;

pub use csv::{
    parse_column, parse_matrix, read_column, read_matrix, CsvError, CsvMatrix, Entry, FieldProblem,
};
pub use decimals::Decimals;
pub use diag::{shorten, Diagnostic, Diagnostics, Origin};
pub use overrides::{Override, OverrideSyntaxError};
pub use protocol::DEFAULT_LAYERS;
pub use topology::{DEFAULT_SPACING, MAX_AGENTS};
pub use types::*;

use reader::Ctx;
use tree::{Node, Src, Value};

/// Largest state dimension n a spec may ask for.
pub const MAX_DIMENSION: usize = 1000;

const TOP_FIELDS: &[&str] = &[
    "name",
    "dimension",
    "topology",
    "agent",
    "protocol",
    "disturbance",
    "certificate",
    "simulation",
    "design",
    "report",
];

/// Parses and validates a spec. `source` is the file's text, `origin` its name as the user
/// should see it (used in diagnostics and for the default `name`), `overrides` the `--set`
/// arguments, applied in order before validation.
///
/// # Errors
/// Every problem found, in source order: malformed TOML (then nothing else is checked),
/// bad overrides (then the document is not validated), otherwise all unknown fields, wrong
/// types and invalid values.
///
/// # Examples
/// ```
/// use scalecert::spec::{self, Override, TopologyKind};
///
/// let seed = include_str!("../../examples/seed.toml");
/// let spec = spec::parse(seed, "seed.toml", &[])?;
/// assert_eq!(spec.dimension, 2);
/// assert_eq!(spec.topology.kind, TopologyKind::Circles { circles: 10 });
///
/// // An override is validated like the file, and a diagnostic points at it.
/// let delay: Override = "protocol.delay=-0.3".parse()?;
/// let bad = spec::parse(seed, "seed.toml", &[delay]).unwrap_err();
/// assert!(bad.to_string().starts_with("error: --set protocol.delay=-0.3: protocol.delay must be >= 0"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn parse(source: &str, origin: &str, overrides: &[Override]) -> Result<Spec, Diagnostics> {
    let mut ctx = Ctx::new(origin, source, overrides);
    let doc = match toml::de::DeTable::parse(source) {
        Ok(doc) => doc,
        Err(e) => {
            let span = e.span().unwrap_or(0..0);
            // The TOML reader's own words for its nesting limit do not say what is wrong.
            let (message, hint) = if e.message().contains("recurs") {
                (
                    "arrays or inline tables are nested too deeply".to_string(),
                    Some("a spec nests at most three levels, as in offsets = [{ agent = 5, value = [0.1, 0.0] }]".to_string()),
                )
            } else {
                (e.message().to_string(), None)
            };
            ctx.error_at("", Src::File, span, message, hint);
            return Err(finish(ctx));
        }
    };
    let mut root = tree::from_toml_table(&doc, Src::File, 0);
    overrides::apply(&mut root, overrides, &mut ctx);
    if !ctx.diags.is_empty() {
        return Err(finish(ctx));
    }
    let spec = read(&mut ctx, &root, origin);
    match spec {
        Some(spec) if ctx.diags.is_empty() => Ok(spec),
        Some(_) => Err(finish(ctx)),
        None => {
            if ctx.diags.is_empty() {
                let msg =
                    "internal error, please report: the spec was rejected without a diagnostic";
                ctx.error_at("", Src::File, 0..0, msg, None);
            }
            Err(finish(ctx))
        }
    }
}

/// Diagnostics in source order: the file's by position, then each override's.
fn finish(ctx: Ctx<'_>) -> Diagnostics {
    let suppressed = ctx.suppressed;
    let file_name = ctx.file_name.to_string();
    let mut diags = ctx.diags;
    diags.sort_by_key(|(src, d)| (*src, d.span.start));
    let mut out: Vec<Diagnostic> = diags.into_iter().map(|(_, d)| d).collect();
    if suppressed > 0 {
        out.push(Diagnostic {
            field: String::new(),
            line: 1,
            column: 1,
            span: 0..0,
            message: format!(
                "{suppressed} more errors not shown; fix the ones above and run again"
            ),
            hint: None,
            origin: Origin::File { name: file_name },
        });
    }
    Diagnostics(out)
}

fn read(ctx: &mut Ctx<'_>, root: &Node, origin: &str) -> Option<Spec> {
    let mut bad_numbers = Vec::new();
    tree::non_finite(root, "", &mut bad_numbers);
    for (field, node) in bad_numbers {
        let Value::Float(v) = node.value else {
            continue;
        };
        let hint = (field == "certificate.norm")
            .then(|| "write norm = \"inf\" (a string) for the infinity norm".to_string());
        ctx.error(
            &field,
            node,
            format!("{field} is {v}; numbers in a spec must be finite"),
            hint,
        );
    }

    let Value::Table(top) = &root.value else {
        return None;
    };
    ctx.check_fields("", "at the top level", top, TOP_FIELDS);

    let name = match top.get("name") {
        Some(n) => ctx.string("name", n, "a string").map(str::to_string),
        None => Some(default_name(origin)),
    };
    let dimension = match top.get("dimension") {
        Some(n) => ctx.count("dimension", n, 1).and_then(|d| {
            if d <= MAX_DIMENSION as u64 {
                usize::try_from(d).ok()
            } else {
                let msg = format!("dimension must be at most {MAX_DIMENSION}, found {d}");
                ctx.error("dimension", n, msg, None);
                None
            }
        }),
        None => Some(2),
    };

    let topology = required_table(
        ctx,
        top,
        root,
        "topology",
        "[topology] with kind = \"circles\" | \"ring\" | \"path\" | \"grid\" | \"edges\"",
    )
    .and_then(|n| topology::read(ctx, n));
    let agents = topology.as_ref().map(|(_, a, _)| *a);
    // With delays per link, protocol.delay is only the default and may be omitted.
    let link_delays = top.get("topology").is_some_and(|n| match &n.value {
        Value::Table(t) => t.get("delays").is_some(),
        _ => false,
    });
    let agent = settings::agent(ctx, top.get("agent"), dimension, agents);
    let protocol = required_table(
        ctx,
        top,
        root,
        "protocol",
        "[protocol] with delay, leader_gains and delayed_gains",
    )
    .and_then(|n| protocol::read(ctx, n, link_delays));
    let layers = protocol.as_ref().map(|p| p.protocol.layers);
    let disturbances = match top.get("disturbance") {
        Some(n) => disturbance::read(ctx, n, dimension, agents),
        None => Some(Vec::new()),
    };
    let certificate = settings::certificate(ctx, top.get("certificate"), layers, agents);
    let simulation = settings::simulation(ctx, top.get("simulation"), dimension, agents);
    let report = settings::report(ctx, top.get("report"));
    let design = match top.get("design") {
        Some(n) => settings::design(ctx, n).map(Some),
        None => Some(None),
    };
    let mut protocol = protocol;
    let mut topology = topology;
    if let (Some(p), Some((t, _, pending))) = (&mut protocol, &mut topology) {
        if let Some(pending) = pending.take() {
            match delays::complete(ctx, pending, &mut p.protocol, p.delay_given) {
                Some(d) => t.delays = d,
                None => protocol = None,
            }
        }
    }
    if let (Some(p), Some((t, _, _)), Some(sim)) = (&protocol, &topology, &simulation) {
        let table_field = |table: &str, field: &str| {
            top.get(table).and_then(|n| match &n.value {
                Value::Table(t) => t.get(field),
                _ => None,
            })
        };
        let delay = match t.delays {
            Some(_) => table_field("topology", "delays"),
            None => table_field("protocol", "delay"),
        };
        let tau_max = match &t.delays {
            Some(d) => d.max(),
            None => p.protocol.delay.max(),
        };
        settings::check_horizon(ctx, top.get("simulation"), delay, sim.horizon, tau_max);
    }
    if let (Some(p), Some(c)) = (&protocol, &certificate) {
        if let Some((psi, node)) = &p.coupling {
            expression::check_coupling(ctx, psi, node, c.coupling_box);
        }
    }

    if let (Some(p), Some(model)) = (&protocol, &agent) {
        check_general(
            ctx,
            top,
            root,
            &p.protocol,
            model,
            agents,
            simulation.as_ref(),
        );
    }

    let (topology, _, _) = topology?;
    Some(Spec {
        name: name?,
        dimension: dimension?,
        topology,
        agent: agent?,
        protocol: protocol?.protocol,
        disturbances: disturbances?,
        certificate: certificate?,
        simulation: simulation?,
        design: design?,
        report: report?,
        decimals: std::mem::take(&mut ctx.decimals),
    })
}

/// What custom agents and the neighbour form need of the other tables.
fn check_general(
    ctx: &mut Ctx<'_>,
    top: &tree::Table,
    root: &Node,
    protocol: &Protocol,
    model: &AgentModel,
    agents: Option<usize>,
    simulation: Option<&SimulationSettings>,
) {
    let table_of = |name: &str| match top.get(name).map(|n| &n.value) {
        Some(Value::Table(t)) => Some(t),
        _ => None,
    };
    let custom = model.custom();
    if protocol.coupling_form == CouplingForm::Neighbour && custom.is_none() {
        if let Some(n) = table_of("protocol").and_then(|t| t.get("coupling_form")) {
            let msg = "protocol.coupling_form = \"neighbour\" needs agent.model = \"custom\": psi of a hand position is not a formation protocol";
            ctx.error("protocol.coupling_form", n, msg, None);
        }
    }
    let Some(custom) = custom else {
        return;
    };
    if let Some(sim) = simulation.filter(|s| s.leader_velocity.iter().any(|&v| v != 0.0)) {
        let at = table_of("simulation")
            .and_then(|t| t.get("leader_velocity"))
            .unwrap_or(root);
        let msg = format!(
            "simulation.leader_velocity = {:?} applies to hand-position and unicycle agents; custom agents have no leader velocity",
            sim.leader_velocity
        );
        ctx.error(
            "simulation.leader_velocity",
            at,
            msg,
            Some("remove it".to_string()),
        );
    }
    if let (Some(agent_node), Some(n)) = (top.get("agent"), agents) {
        if let Value::Table(t) = &agent_node.value {
            custom::check_with(ctx, custom, t, agent_node, protocol.layers, n);
        }
    }
}

/// A table the spec must have; a missing one is reported at the top of the file.
fn required_table<'n>(
    ctx: &mut Ctx<'_>,
    top: &'n tree::Table,
    root: &Node,
    name: &str,
    hint: &str,
) -> Option<&'n Node> {
    let found = top.get(name);
    if found.is_none() {
        ctx.error(
            name,
            root,
            format!("missing table [{name}]"),
            Some(format!("add {hint}")),
        );
    }
    found
}

/// The file stem of `origin` ("seed" for "examples/seed.toml"), or "unnamed".
fn default_name(origin: &str) -> String {
    std::path::Path::new(origin)
        .file_stem()
        .and_then(|s| s.to_str())
        .filter(|s| !s.is_empty())
        .map_or_else(|| "unnamed".to_string(), str::to_string)
}
