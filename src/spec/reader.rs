//! Typed reading of tree values: every extractor either returns the value or records a
//! diagnostic naming the field and what was expected, so one pass collects every error.

use std::borrow::Cow;
use std::ops::Range;

use super::decimals::{float_enclosure, int_enclosure, Decimals};
use super::diag::{line_col, Diagnostic, Origin};
use super::expression::num;
use super::overrides::Override;
use super::tree::{join, Key, Node, Src, Table, Value};
use crate::interval::Interval;

/// Most diagnostics kept from one pass; a file with more errors than this (a long edge list
/// full of mistakes) gets a count of the rest instead, so reporting stays linear.
pub(crate) const MAX_DIAGNOSTICS: usize = 100;

/// Collects diagnostics; knows the texts spans refer to.
pub(crate) struct Ctx<'a> {
    pub file_name: &'a str,
    pub file: &'a str,
    pub overrides: &'a [Override],
    pub diags: Vec<(Src, Diagnostic)>,
    /// Errors found beyond [`MAX_DIAGNOSTICS`].
    pub suppressed: usize,
    /// The numbers read so far that are not doubles, by field.
    pub decimals: Decimals,
}

impl<'a> Ctx<'a> {
    pub fn new(file_name: &'a str, file: &'a str, overrides: &'a [Override]) -> Ctx<'a> {
        Ctx {
            file_name,
            file,
            overrides,
            diags: Vec::new(),
            suppressed: 0,
            decimals: Decimals::default(),
        }
    }

    /// The text `src` spans refer to: the file, or the override's `KEY=VALUE`.
    pub fn text(&self, src: Src) -> Cow<'a, str> {
        match src {
            Src::File => Cow::Borrowed(self.file),
            Src::Override(i) => {
                Cow::Owned(self.overrides.get(i).map_or(String::new(), Override::text))
            }
        }
    }

    /// Records an error at `span` of `src`.
    pub fn error_at(
        &mut self,
        field: &str,
        src: Src,
        span: Range<usize>,
        message: impl Into<String>,
        hint: Option<String>,
    ) {
        if self.diags.len() >= MAX_DIAGNOSTICS {
            self.suppressed += 1;
            return;
        }
        let text = self.text(src);
        let (line, column) = line_col(&text, span.start);
        let origin = match src {
            Src::File => Origin::File {
                name: self.file_name.to_string(),
            },
            Src::Override(index) => Origin::Override {
                index,
                text: text.into_owned(),
            },
        };
        let diag = Diagnostic {
            field: field.to_string(),
            line,
            column,
            span,
            message: message.into(),
            hint,
            origin,
        };
        self.diags.push((src, diag));
    }

    /// Records an error about a value.
    pub fn error(
        &mut self,
        field: &str,
        node: &Node,
        message: impl Into<String>,
        hint: Option<String>,
    ) {
        self.error_at(field, node.src, node.span.clone(), message, hint);
    }

    /// Records an error about a key (unknown or misplaced field).
    pub fn error_key(
        &mut self,
        field: &str,
        key: &Key,
        message: impl Into<String>,
        hint: Option<String>,
    ) {
        self.error_at(field, key.src, key.span.clone(), message, hint);
    }

    /// "`field` must be `expected`, found <type>".
    pub fn wrong_type(&mut self, field: &str, node: &Node, expected: &str) {
        let found = node.value.type_name();
        self.error(
            field,
            node,
            format!("{field} must be {expected}, found {found}"),
            None,
        );
    }

    /// A number (integer or float). Non-finite floats return `None` silently: the pass
    /// over the whole document has reported them already.
    /// The number's exact value, when it is not a double, is kept in `decimals` (DESIGN.md:
    /// what is certified is the spec as written).
    pub fn number(&mut self, field: &str, node: &Node) -> Option<f64> {
        match node.value {
            // i128 -> f64 rounds to nearest, exact for |i| <= 2^53.
            Value::Int(i) => {
                self.decimals.record(field, int_enclosure(i));
                Some(i as f64)
            }
            Value::Float(f) if f.is_finite() => {
                let text = self.text(node.src);
                let enclosure = match text.get(node.span.clone()) {
                    Some(literal) => float_enclosure(f, literal.trim()),
                    // No literal to compare with: the decimal is within half an ulp.
                    None => Interval::new(f.next_down(), f.next_up()),
                };
                self.decimals.record(field, enclosure);
                Some(f)
            }
            Value::Float(_) => None,
            _ => {
                self.wrong_type(field, node, "a number");
                None
            }
        }
    }

    /// A number checked against a predicate, `rule` saying what is valid ("> 0").
    pub fn number_where(
        &mut self,
        field: &str,
        node: &Node,
        rule: &str,
        ok: impl Fn(f64) -> bool,
        hint: Option<String>,
    ) -> Option<f64> {
        let v = self.number(field, node)?;
        if ok(v) {
            Some(v)
        } else {
            self.error(
                field,
                node,
                format!("{field} must be {rule}, found {}", num(v)),
                hint,
            );
            None
        }
    }

    /// A non-negative integer >= `min`.
    pub fn count(&mut self, field: &str, node: &Node, min: u64) -> Option<u64> {
        match node.value {
            Value::Int(i) if i >= i128::from(min) => Some(u64::try_from(i).unwrap_or(u64::MAX)),
            Value::Int(i) => {
                self.error(
                    field,
                    node,
                    format!("{field} must be >= {min}, found {i}"),
                    None,
                );
                None
            }
            _ => {
                self.wrong_type(field, node, &format!("an integer >= {min}"));
                None
            }
        }
    }

    /// An agent index: a non-negative integer.
    pub fn index(&mut self, field: &str, node: &Node) -> Option<usize> {
        match node.value {
            Value::Int(i) if i >= 0 => Some(usize::try_from(i).unwrap_or(usize::MAX)),
            Value::Int(i) => {
                self.error(
                    field,
                    node,
                    format!("{field} must be an agent index >= 0, found {i}"),
                    None,
                );
                None
            }
            _ => {
                self.wrong_type(field, node, "an agent index (an integer >= 0)");
                None
            }
        }
    }

    /// An agent index that exists: < `agents` when the agent count is known.
    pub fn agent(&mut self, field: &str, node: &Node, agents: Option<usize>) -> Option<usize> {
        let i = self.index(field, node)?;
        if let Some(count) = agents.filter(|&c| i >= c) {
            let msg = format!("agent {i} does not exist; agents are 0..={}", count - 1);
            self.error(field, node, msg, None);
            return None;
        }
        Some(i)
    }

    pub fn string<'n>(&mut self, field: &str, node: &'n Node, expected: &str) -> Option<&'n str> {
        match &node.value {
            Value::Str(s) => Some(s),
            _ => {
                self.wrong_type(field, node, expected);
                None
            }
        }
    }

    pub fn array<'n>(&mut self, field: &str, node: &'n Node, expected: &str) -> Option<&'n [Node]> {
        match &node.value {
            Value::Array(items) => Some(items),
            _ => {
                self.wrong_type(field, node, expected);
                None
            }
        }
    }

    pub fn table<'n>(&mut self, field: &str, node: &'n Node, expected: &str) -> Option<&'n Table> {
        match &node.value {
            Value::Table(t) => Some(t),
            _ => {
                self.wrong_type(field, node, expected);
                None
            }
        }
    }

    /// An array of numbers; every bad element is reported.
    pub fn numbers(&mut self, field: &str, node: &Node) -> Option<Vec<f64>> {
        let items = self.array(field, node, "an array of numbers")?;
        let mut out = Vec::with_capacity(items.len());
        let mut ok = true;
        for (i, item) in items.iter().enumerate() {
            match self.number(&format!("{field}[{i}]"), item) {
                Some(v) => out.push(v),
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    /// `{ csv = "file.csv" }`: the file's path resolved against the spec's directory, and
    /// the path as written (for messages). `None` with a diagnostic for anything else.
    pub fn csv_file(&mut self, field: &str, node: &Node) -> Option<(std::path::PathBuf, String)> {
        let table = self.table(field, node, "{ csv = \"file.csv\" }")?;
        self.check_fields(field, &format!("in {field}"), table, &["csv"]);
        let name_node = self.require(
            field,
            &format!("in {field}"),
            table,
            node,
            "csv",
            "{ csv = \"file.csv\" }, a path relative to the spec file",
        )?;
        let shown = self.string(&format!("{field}.csv"), name_node, "a file name")?;
        let base = std::path::Path::new(self.file_name)
            .parent()
            .unwrap_or(std::path::Path::new(""));
        Some((base.join(shown), shown.to_string()))
    }

    /// One of `choices` (a string), reporting the valid ones and the nearest.
    pub fn choice<T: Copy>(
        &mut self,
        field: &str,
        node: &Node,
        choices: &[(&str, T)],
    ) -> Option<T> {
        let names: Vec<String> = choices.iter().map(|(n, _)| format!("\"{n}\"")).collect();
        let expected = format!("one of {}", names.join(", "));
        let s = self.string(field, node, &expected)?;
        if let Some((_, v)) = choices.iter().find(|(n, _)| *n == s) {
            return Some(*v);
        }
        let options: Vec<&str> = choices.iter().map(|(n, _)| *n).collect();
        let hint = nearest(s, &options).map(|n| format!("did you mean \"{n}\"?"));
        self.error(
            field,
            node,
            format!("{field} must be {expected}, found \"{s}\""),
            hint,
        );
        None
    }

    /// Reports every key of `table` not in `valid`; `label` names the table in messages
    /// ("[protocol]", "[[disturbance]]", "the top level").
    pub fn check_fields(&mut self, path: &str, label: &str, table: &Table, valid: &[&str]) {
        for (key, _) in &table.entries {
            if valid.contains(&key.name.as_str()) {
                continue;
            }
            let mut message = format!("unknown field `{}` {label}", key.name);
            if let Some(near) = nearest(&key.name, valid) {
                message.push_str(&format!("; did you mean `{near}`?"));
            }
            let hint = format!("valid fields: {}", valid.join(", "));
            self.error_key(&join(path, &key.name), key, message, Some(hint));
        }
    }

    /// A required field; when missing, an error pointing at the table's header.
    pub fn require<'n>(
        &mut self,
        path: &str,
        label: &str,
        table: &'n Table,
        at: &Node,
        name: &str,
        hint: &str,
    ) -> Option<&'n Node> {
        let found = table.get(name);
        if found.is_none() {
            let field = join(path, name);
            self.error(
                &field,
                at,
                format!("missing field `{name}` {label}"),
                Some(hint.to_string()),
            );
        }
        found
    }
}

/// The valid name closest to `name` in edit distance, if close enough to be a typo:
/// distance <= max(1, len/3) (so `dealy` finds `delay`, `xyz` finds nothing).
pub(crate) fn nearest<'v>(name: &str, valid: &[&'v str]) -> Option<&'v str> {
    let limit = (name.chars().count() / 3).max(1);
    valid
        .iter()
        .map(|v| (edit_distance(name, v), *v))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, v)| v)
}

/// Optimal string alignment distance: insertions, deletions, substitutions and swaps of
/// adjacent characters each cost 1.
pub(crate) fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = best;
        }
    }
    d[a.len()][b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_distance_counts_swaps_as_one() {
        assert_eq!(edit_distance("dealy", "delay"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("delayed_gain", "delayed_gains"), 1);
    }

    #[test]
    fn nearest_suggests_only_plausible_typos() {
        let valid = ["layers", "delay", "leader_gains", "delayed_gains"];
        assert_eq!(nearest("dealy", &valid), Some("delay"));
        assert_eq!(nearest("delayed_gain", &valid), Some("delayed_gains"));
        assert_eq!(nearest("xyz", &valid), None);
    }
}
