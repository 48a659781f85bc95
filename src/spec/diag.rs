//! Diagnostics: what went wrong in a spec, where (line and column in the file or in a
//! `--set` override), and what would be valid; rendered like rustc's errors.

use std::fmt;
use std::ops::Range;

/// Where a diagnostic points: the spec file or one `--set KEY=VALUE` override.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Origin {
    /// The spec file; `name` is the `origin` given to [`crate::spec::parse`].
    File { name: String },
    /// The `index`-th override (0-based), whose whole text is `KEY=VALUE`; line and column
    /// count within that text.
    Override { index: usize, text: String },
}

/// One error in a spec: the dotted field it concerns, its position and a hint.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// Dotted path of the field, e.g. `protocol.delay` or `topology.edges[2]`; empty when the
    /// error is not about one field (malformed TOML).
    pub field: String,
    /// 1-based line in the origin's text (always 1 for an override).
    pub line: usize,
    /// 1-based column, counted in characters.
    pub column: usize,
    /// Byte range of the offending text in the origin's text (possibly empty).
    pub span: Range<usize>,
    /// What is wrong.
    pub message: String,
    /// What would be valid, when there is something useful to say.
    pub hint: Option<String>,
    /// The file or the override the position refers to.
    pub origin: Origin,
}

/// All errors found in one pass over a spec, in source order (file first, then overrides).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostics(pub Vec<Diagnostic>);

impl std::error::Error for Diagnostics {}

impl Diagnostic {
    /// `error: ...` header, with the override's text in front when it came from `--set`.
    fn header(&self) -> String {
        match &self.origin {
            Origin::File { .. } => format!("error: {}", self.message),
            Origin::Override { text, .. } => {
                let (text, _) = clip(text, 1);
                format!("error: --set {text}: {}", self.message)
            }
        }
    }

    /// `path:line:column (field)`, naming overrides `--set`.
    fn location(&self, file_name: &str) -> String {
        let name = match &self.origin {
            Origin::File { .. } => file_name,
            Origin::Override { .. } => "--set",
        };
        let mut out = format!("{name}:{}:{}", self.line, self.column);
        if !self.field.is_empty() {
            out.push_str(&format!(" ({})", self.field));
        }
        out
    }

    /// The diagnostic in rustc's layout; `source` is the file's text (`None`: no snippet).
    fn render_one(&self, file_name: &str, source: Option<&str>) -> String {
        let snippet_text = match &self.origin {
            Origin::File { .. } => source,
            Origin::Override { text, .. } => Some(text.as_str()),
        };
        let line_text = snippet_text.and_then(|s| s.split('\n').nth(self.line - 1));
        let gutter = self.line.to_string().len();
        let pad = " ".repeat(gutter);
        let mut out = format!("{}\n{pad}--> {}\n", self.header(), self.location(file_name));
        if let Some(text) = line_text {
            let text = text.strip_suffix('\r').unwrap_or(text);
            let (shown, column) = clip(text, self.column);
            out.push_str(&format!("{pad} |\n{} | {shown}\n", self.line));
            // Keep tabs so the caret lines up with the text above it.
            let lead: String = shown
                .chars()
                .take(column - 1)
                .map(|c| if c == '\t' { '\t' } else { ' ' })
                .collect();
            let room = shown.chars().count().saturating_sub(column - 1).max(1);
            let carets = caret_count(text, &self.span, self.column).min(room);
            out.push_str(&format!("{pad} | {lead}{}\n", "^".repeat(carets)));
        }
        if let Some(hint) = &self.hint {
            out.push_str(&format!("{pad} = help: {hint}\n"));
        }
        out
    }
}

/// Source lines longer than this many characters are shown as a window around the column.
const SHOWN: usize = 100;

/// The part of `line` to show and the column within it: the whole line when it is short,
/// else [`SHOWN`] characters around `column` with `…` where text is cut (a generated spec
/// can have a line of megabytes).
fn clip(line: &str, column: usize) -> (String, usize) {
    let len = line.chars().count();
    if len <= SHOWN + SHOWN / 5 {
        return (line.to_string(), column);
    }
    let start = column.saturating_sub(1 + SHOWN / 3).min(len - SHOWN);
    let mut shown: String = line.chars().skip(start).take(SHOWN).collect();
    let mut column = column - start;
    if start > 0 {
        shown.insert(0, '…');
        column += 1;
    }
    if start + SHOWN < len {
        shown.push('…');
    }
    (shown, column)
}

/// `text` cut to a window of `SHOWN` characters from its start (`…` where cut), for
/// messages that repeat what the user typed.
pub fn shorten(text: &str) -> String {
    clip(text, 1).0
}

/// Number of carets under a span: its characters on its first line, at least one.
fn caret_count(line: &str, span: &Range<usize>, column: usize) -> usize {
    let rest: String = line.chars().skip(column - 1).collect();
    let span_bytes = span.end.saturating_sub(span.start);
    let mut bytes = 0;
    let mut count = 0;
    for c in rest.chars() {
        if bytes >= span_bytes {
            break;
        }
        bytes += c.len_utf8();
        count += 1;
    }
    count.max(1)
}

impl Diagnostics {
    /// Every diagnostic in rustc's layout, with the offending source line and carets;
    /// `origin` names the file (as the user should see it) and `source` is its text.
    /// Override diagnostics show the override's own text.
    pub fn render(&self, origin: &str, source: &str) -> String {
        let parts: Vec<String> = self
            .0
            .iter()
            .map(|d| d.render_one(origin, Some(source)))
            .collect();
        parts.join("\n")
    }
}

/// Like [`Diagnostics::render`] without source lines for the file (override text is still
/// shown), naming the file as it was given to [`crate::spec::parse`].
impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts: Vec<String> = self
            .0
            .iter()
            .map(|d| {
                let name = match &d.origin {
                    Origin::File { name } => name.as_str(),
                    Origin::Override { .. } => "",
                };
                d.render_one(name, None)
            })
            .collect();
        f.write_str(&parts.join("\n"))
    }
}

/// 1-based (line, column) of byte offset `at` in `text`, the column counted in characters.
/// Offsets past the end or inside a character are clamped.
pub(crate) fn line_col(text: &str, at: usize) -> (usize, usize) {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = text[line_start..at].chars().count() + 1;
    (line, column)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_lines_and_characters_from_one() {
        let text = "ab\ncdé\nf";
        assert_eq!(line_col(text, 0), (1, 1));
        assert_eq!(line_col(text, 2), (1, 3));
        assert_eq!(line_col(text, 3), (2, 1));
        // 'é' is bytes 5..7: byte 7 is the newline after it, 3 characters into line 2.
        assert_eq!(line_col(text, 7), (2, 4));
        // Byte 6 is inside 'é': clamped back to its start.
        assert_eq!(line_col(text, 6), (2, 3));
        assert_eq!(line_col(text, 8), (3, 1));
        assert_eq!(line_col(text, 100), (3, 2));
    }

    #[test]
    fn a_long_line_is_shown_as_a_window_around_the_column() {
        let line = format!("x = \"{}y{}\"", "(".repeat(5000), ")".repeat(5000));
        let col = line.find('y').expect("internal: test line") + 1;
        let (shown, c) = clip(&line, col);
        assert_eq!(shown.chars().nth(c - 1), Some('y'));
        assert!(shown.starts_with('…') && shown.ends_with('…'));
        assert_eq!(shown.chars().count(), SHOWN + 2);
        // Near the start nothing is cut there; a short line is shown whole.
        let (head, c) = clip(&line, 3);
        assert!(head.starts_with("x = ") && head.ends_with('…') && c == 3);
        assert_eq!(clip("delay = -0.3", 9), ("delay = -0.3".to_string(), 9));
    }

    #[test]
    fn render_matches_the_rustc_layout() {
        let source = "a = 1\n".repeat(11) + "delay = -0.3\n";
        let start = source.find("-0.3").expect("internal: test source");
        let diags = Diagnostics(vec![Diagnostic {
            field: "protocol.delay".into(),
            line: 12,
            column: 9,
            span: start..start + 4,
            message: "protocol.delay must be >= 0, found -0.3".into(),
            hint: Some("a delay is a number of seconds >= 0".into()),
            origin: Origin::File {
                name: "seed.toml".into(),
            },
        }]);
        let expected = "error: protocol.delay must be >= 0, found -0.3\n  --> seed.toml:12:9 (protocol.delay)\n   |\n12 | delay = -0.3\n   |         ^^^^\n   = help: a delay is a number of seconds >= 0\n";
        assert_eq!(diags.render("seed.toml", &source), expected);
        let plain = "error: protocol.delay must be >= 0, found -0.3\n  --> seed.toml:12:9 (protocol.delay)\n   = help: a delay is a number of seconds >= 0\n";
        assert_eq!(diags.to_string(), plain);
    }
}
