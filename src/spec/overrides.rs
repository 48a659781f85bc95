//! `--set KEY=VALUE` overrides: a dotted field path and a TOML value, applied to the parsed
//! document before validation. Values keep the override as their origin, so an error in an
//! overridden value points at the override, not at a file line.

use std::str::FromStr;

use toml::de::DeValue;

use super::reader::Ctx;
use super::tree::{from_toml_value, Key, Node, Src, Table, Value};

/// One `--set KEY=VALUE`: `key` a dotted path (`protocol.delay`, `disturbance.0.agent`,
/// `protocol.leader_gains.1`), `value` a TOML value (`0.5`, `"inf"`, `[0.1, 0.2]`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Override {
    /// Dotted path of the field, e.g. `protocol.delay`.
    pub key: String,
    /// The new value in TOML syntax, e.g. `0.5` or `"inf"`.
    pub value: String,
}

impl Override {
    /// The override as written: `KEY=VALUE`. Override diagnostics count columns in it.
    pub fn text(&self) -> String {
        format!("{}={}", self.key, self.value)
    }
}

/// An override that is not of the form `KEY=VALUE`.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("expected KEY=VALUE (e.g. protocol.delay=0.5), found `{0}`")]
pub struct OverrideSyntaxError(pub String);

impl FromStr for Override {
    type Err = OverrideSyntaxError;

    /// Splits at the first `=` and trims both sides; the key must not be empty.
    fn from_str(s: &str) -> Result<Override, OverrideSyntaxError> {
        match s.split_once('=') {
            Some((key, value)) if !key.trim().is_empty() => Ok(Override {
                key: key.trim().to_string(),
                value: value.trim().to_string(),
            }),
            _ => Err(OverrideSyntaxError(super::diag::shorten(s))),
        }
    }
}

/// Applies every override to `root` in order, recording errors for unparsable values and
/// paths that cannot be followed. Unknown field names are not judged here: validation
/// reports them like any other unknown field, pointing at the override.
pub(crate) fn apply(root: &mut Node, overrides: &[Override], ctx: &mut Ctx<'_>) {
    for (index, ov) in overrides.iter().enumerate() {
        apply_one(root, index, ov, ctx);
    }
}

fn apply_one(root: &mut Node, index: usize, ov: &Override, ctx: &mut Ctx<'_>) {
    let src = Src::Override(index);
    let value_offset = ov.key.len() + 1;
    let value_span = value_offset..value_offset + ov.value.len();

    // Segments of the key with their byte ranges in `KEY=VALUE`.
    let mut segments = Vec::new();
    let mut start = 0;
    for part in ov.key.split('.') {
        segments.push((part, start..start + part.len()));
        start += part.len() + 1;
    }
    if let Some((_, span)) = segments.iter().find(|(p, _)| !is_bare_key(p)) {
        ctx.error_at(
            &ov.key,
            src,
            span.clone(),
            format!("`{}` is not a dotted field path", ov.key),
            Some(
                "write KEY as names joined by dots, e.g. protocol.delay or disturbance.0.agent"
                    .into(),
            ),
        );
        return;
    }

    let value = match DeValue::parse(&ov.value) {
        Ok(v) => from_toml_value(&v, src, value_offset),
        Err(e) => {
            let span = e.span().map_or(value_span.clone(), |s| {
                s.start + value_offset..s.end + value_offset
            });
            let hint = looks_like_bare_word(&ov.value).then(|| {
                format!(
                    "TOML strings need quotes: --set '{}=\"{}\"'",
                    ov.key, ov.value
                )
            });
            ctx.error_at(
                &ov.key,
                src,
                span,
                format!(
                    "cannot read `{}` as a TOML value: {}",
                    ov.value,
                    e.message()
                ),
                hint,
            );
            return;
        }
    };

    let mut node = root;
    let mut path = String::new();
    let last = segments.len() - 1;
    for (i, (name, span)) in segments.iter().enumerate() {
        let is_last = i == last;
        let here = if path.is_empty() {
            name.to_string()
        } else {
            format!("{path}.{name}")
        };
        let kind = node.value.type_name();
        match &mut node.value {
            Value::Table(table) => {
                let key = Key {
                    name: name.to_string(),
                    src,
                    span: span.clone(),
                };
                if is_last {
                    set(table, key, value);
                    return;
                }
                let next = segments[i + 1].0;
                if table.get(name).is_none() && next.chars().all(|c| c.is_ascii_digit()) {
                    ctx.error_at(
                        &here,
                        src,
                        span.clone(),
                        format!("`{here}` is not in the spec, so it has no entry {next}"),
                        Some(format!("add `{here}` to the file first")),
                    );
                    return;
                }
                node = child_table(table, key);
            }
            Value::Array(items) => {
                let count = items.len();
                let Some(item) = name.parse::<usize>().ok().and_then(|k| items.get_mut(k)) else {
                    ctx.error_at(
                        &here,
                        src,
                        span.clone(),
                        format!("`{path}` is an array of {count} entries; `{name}` is not an index into it"),
                        Some(format!("indices are 0..{count}")),
                    );
                    return;
                };
                if is_last {
                    *item = value;
                    return;
                }
                node = item;
            }
            _ => {
                ctx.error_at(
                    &here,
                    src,
                    span.clone(),
                    format!("`{path}` is {kind}, which has no field `{name}`"),
                    None,
                );
                return;
            }
        }
        path = here;
    }
}

/// Sets `key = value` in `table`, replacing an existing entry (and its position).
fn set(table: &mut Table, key: Key, value: Node) {
    match table.entries.iter_mut().find(|(k, _)| k.name == key.name) {
        Some(entry) => *entry = (key, value),
        None => table.entries.push((key, value)),
    }
}

/// The value under `key`, created as an empty table (positioned at the override) if absent.
fn child_table(table: &mut Table, key: Key) -> &mut Node {
    let at = match table.entries.iter().position(|(k, _)| k.name == key.name) {
        Some(at) => at,
        None => {
            let node = Node {
                src: key.src,
                span: key.span.clone(),
                value: Value::Table(Table::default()),
            };
            table.entries.push((key, node));
            table.entries.len() - 1
        }
    };
    &mut table.entries[at].1
}

fn is_bare_key(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

fn looks_like_bare_word(s: &str) -> bool {
    let s = s.trim();
    s.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn from_str_splits_at_the_first_equals_sign() {
        let ov: Override = "protocol.delay={ expr = \"t\", max = 1 }"
            .parse()
            .expect("valid");
        assert_eq!(ov.key, "protocol.delay");
        assert_eq!(ov.value, "{ expr = \"t\", max = 1 }");
        assert_eq!(ov.text(), "protocol.delay={ expr = \"t\", max = 1 }");
    }

    #[test]
    fn from_str_rejects_a_missing_key_or_equals_sign() {
        let err = "protocol.delay".parse::<Override>().unwrap_err();
        assert_eq!(
            err.to_string(),
            "expected KEY=VALUE (e.g. protocol.delay=0.5), found `protocol.delay`"
        );
        assert!("=0.5".parse::<Override>().is_err());
        let spaced: Override = " protocol.delay = 0.5 ".parse().expect("valid");
        assert_eq!(spaced.text(), "protocol.delay=0.5");
    }
}
