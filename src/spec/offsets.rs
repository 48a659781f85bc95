//! `[simulation] offsets`: initial deviations x_i(s) - x_i*(s) = offset_i of the history, for
//! tests of the decay term of the bound (5).

use std::collections::HashMap;

use super::reader::Ctx;
use super::tree::Node;

const FIELDS: &[&str] = &["agent", "value"];
const LABEL: &str = "in simulation.offsets";

/// Reads `offsets = [{ agent = i, value = [..] }, ...]`, sorted by agent. `dimension` and
/// `agents` are `None` when they were invalid (then the checks that need them are skipped and
/// the field counts as invalid).
pub(crate) fn read(
    ctx: &mut Ctx<'_>,
    node: &Node,
    dimension: Option<usize>,
    agents: Option<usize>,
) -> Option<Vec<(usize, Vec<f64>)>> {
    let expected = "an array of tables { agent = i, value = [...] }";
    let items = ctx.array("simulation.offsets", node, expected)?;
    let mut out = Vec::with_capacity(items.len());
    let mut ok = true;
    let mut seen: HashMap<usize, usize> = HashMap::new();
    for (k, item) in items.iter().enumerate() {
        let path = format!("simulation.offsets[{k}]");
        let Some(table) = ctx.table(&path, item, "a table { agent = i, value = [...] }") else {
            ok = false;
            continue;
        };
        ctx.check_fields(&path, LABEL, table, FIELDS);
        let agent_field = format!("{path}.agent");
        let agent = ctx
            .require(
                &path,
                LABEL,
                table,
                item,
                "agent",
                "agent = i, the index of the agent that starts off its desired position",
            )
            .and_then(|n| {
                let i = ctx.agent(&agent_field, n, agents)?;
                if let Some(first) = seen.insert(i, k) {
                    let msg =
                        format!("agent {i} already has an offset (simulation.offsets[{first}])");
                    ctx.error(&agent_field, n, msg, None);
                    return None;
                }
                Some(i)
            });
        let value_field = format!("{path}.value");
        let value = ctx
            .require(
                &path,
                LABEL,
                table,
                item,
                "value",
                "value = [..], the offset x_i - x_i*, one number per dimension",
            )
            .and_then(|n| {
                let v = ctx.numbers(&value_field, n)?;
                let dim = dimension?;
                if v.len() == dim {
                    Some(v)
                } else {
                    let msg = format!(
                        "{value_field} must have dimension = {dim} entries, found {}",
                        v.len()
                    );
                    ctx.error(&value_field, n, msg, None);
                    None
                }
            });
        match (agent, value) {
            (Some(agent), Some(value)) => out.push((agent, value)),
            _ => ok = false,
        }
    }
    out.sort_by_key(|(i, _)| *i);
    (ok && agents.is_some()).then_some(out)
}
