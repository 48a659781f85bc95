//! The parsed document as a tree whose every key and value remembers where it came from
//! (the file or an override) and its byte span there, so that later checks can point at it.

use std::ops::Range;

use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// Which text a span refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Src {
    File,
    /// The override with this index.
    Override(usize),
}

/// A key of a table with its position.
#[derive(Clone, Debug)]
pub(crate) struct Key {
    pub name: String,
    pub src: Src,
    pub span: Range<usize>,
}

/// A value with its position.
#[derive(Clone, Debug)]
pub(crate) struct Node {
    pub src: Src,
    pub span: Range<usize>,
    pub value: Value,
}

/// A TOML value. Integers are widened to i128 (saturating) so range checks never wrap.
#[derive(Clone, Debug)]
pub(crate) enum Value {
    Str(String),
    Int(i128),
    Float(f64),
    Bool,
    Datetime,
    Array(Vec<Node>),
    Table(Table),
}

/// A table in source order.
#[derive(Clone, Debug, Default)]
pub(crate) struct Table {
    pub entries: Vec<(Key, Node)>,
}

impl Table {
    /// The value under `name`, if present.
    pub fn get(&self, name: &str) -> Option<&Node> {
        self.entries
            .iter()
            .find(|(k, _)| k.name == name)
            .map(|(_, v)| v)
    }
}

impl Value {
    /// The type as an error message names it: "a string", "an array", ...
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Str(_) => "a string",
            Value::Int(_) => "an integer",
            Value::Float(_) => "a float",
            Value::Bool => "a boolean",
            Value::Datetime => "a date-time",
            Value::Array(_) => "an array",
            Value::Table(_) => "a table",
        }
    }
}

/// Converts a parsed TOML document (or value), shifting every span by `offset` bytes.
pub(crate) fn from_toml_table(doc: &Spanned<DeTable<'_>>, src: Src, offset: usize) -> Node {
    Node {
        src,
        span: shift(doc.span(), offset),
        value: Value::Table(table_from(doc.get_ref(), src, offset)),
    }
}

fn table_from(table: &DeTable<'_>, src: Src, offset: usize) -> Table {
    let entries = table
        .iter()
        .map(|(k, v)| {
            let key = Key {
                name: k.get_ref().to_string(),
                src,
                span: shift(k.span(), offset),
            };
            (key, from_toml_value(v, src, offset))
        })
        .collect();
    Table { entries }
}

/// Converts one TOML value, shifting every span by `offset` bytes.
pub(crate) fn from_toml_value(v: &Spanned<DeValue<'_>>, src: Src, offset: usize) -> Node {
    let value = match v.get_ref() {
        DeValue::String(s) => Value::Str(s.to_string()),
        DeValue::Integer(i) => Value::Int(parse_int(i.as_str(), i.radix())),
        // Rust's parser reads every TOML float form, including inf, +inf, -inf and nan.
        DeValue::Float(f) => Value::Float(f.as_str().parse().unwrap_or(f64::NAN)),
        DeValue::Boolean(_) => Value::Bool,
        DeValue::Datetime(_) => Value::Datetime,
        DeValue::Array(items) => Value::Array(
            items
                .iter()
                .map(|item| from_toml_value(item, src, offset))
                .collect(),
        ),
        DeValue::Table(t) => Value::Table(table_from(t, src, offset)),
    };
    Node {
        src,
        span: shift(v.span(), offset),
        value,
    }
}

/// An integer literal, saturated to the i128 range (far beyond every limit we check).
fn parse_int(digits: &str, radix: u32) -> i128 {
    i128::from_str_radix(digits, radix).unwrap_or(if digits.starts_with('-') {
        i128::MIN
    } else {
        i128::MAX
    })
}

fn shift(span: Range<usize>, offset: usize) -> Range<usize> {
    span.start + offset..span.end + offset
}

/// Every float in the tree that is NaN or infinite, with its dotted path.
pub(crate) fn non_finite<'a>(node: &'a Node, path: &str, out: &mut Vec<(String, &'a Node)>) {
    match &node.value {
        Value::Float(f) if !f.is_finite() => out.push((path.to_string(), node)),
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                non_finite(item, &format!("{path}[{i}]"), out);
            }
        }
        Value::Table(t) => {
            for (k, v) in &t.entries {
                non_finite(v, &join(path, &k.name), out);
            }
        }
        _ => {}
    }
}

/// `parent.name`, or `name` at the top level.
pub(crate) fn join(parent: &str, name: &str) -> String {
    if parent.is_empty() {
        name.to_string()
    } else {
        format!("{parent}.{name}")
    }
}
