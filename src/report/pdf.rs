//! The PDF report: `templates/report.typ.tera` rendered by Tera into Typst markup (every
//! context string escaped for Typst markup), then typeset in-process (`typeset`), with the
//! figures and the spec handed to Typst as in-memory files.

use super::document::{Drawn, Provenance, RenderError};
use serde_json::Value;
use std::borrow::Cow;
use std::io::Write;

const TEMPLATE: &str = include_str!("../../templates/report.typ.tera");

/// Escape text for Typst markup: every ASCII punctuation character that markup could read
/// as syntax gets a backslash (Typst reads `\` + any non-space character as that character),
/// line breaks become spaces. As prose ([`super::prose`]): numbers bound to their units and
/// relations to their operands, scientific notation as a superscript power of ten, `x_i` and
/// `τ_max` as math.
pub fn escape_markup(input: &str, out: &mut dyn Write) -> std::io::Result<()> {
    super::prose::write(input, &Typst, out)
}

/// Prose in Typst markup.
struct Typst;

impl super::prose::Markup for Typst {
    fn text(&self, text: &str, out: &mut dyn Write) -> std::io::Result<()> {
        escape_text(text, out)
    }
    fn power(&self, mantissa: &str, exponent: &str, out: &mut dyn Write) -> std::io::Result<()> {
        write!(out, "{mantissa}×10#super[{exponent}];")
    }
    fn subscript(
        &self,
        base: &str,
        sub: &str,
        primes: usize,
        out: &mut dyn Write,
    ) -> std::io::Result<()> {
        let primes = "'".repeat(primes);
        if sub.chars().count() == 1 {
            write!(out, "${base}{primes}_{sub}$")
        } else {
            write!(out, "${base}{primes}_\"{sub}\"$")
        }
    }
}

fn escape_text(input: &str, out: &mut dyn Write) -> std::io::Result<()> {
    let mut buf = [0u8; 4];
    for c in input.chars() {
        match c {
            '\n' | '\r' | '\t' => out.write_all(b" ")?,
            c if c.is_ascii_punctuation()
                && !matches!(
                    c,
                    '.' | ',' | '(' | ')' | ';' | '!' | '?' | '%' | '&' | '|' | '^'
                ) =>
            {
                out.write_all(b"\\")?;
                out.write_all(c.encode_utf8(&mut buf).as_bytes())?;
            }
            c => out.write_all(c.encode_utf8(&mut buf).as_bytes())?,
        }
    }
    Ok(())
}

/// The body of a Typst string literal: `\` and `"` escaped, line breaks as `\n`.
pub fn escape_string(input: &str) -> String {
    let mut s = String::with_capacity(input.len());
    for c in input.chars() {
        match c {
            '\\' => s.push_str("\\\\"),
            '"' => s.push_str("\\\""),
            '\n' => s.push_str("\\n"),
            '\r' => {}
            '\t' => s.push_str("\\t"),
            c => s.push(c),
        }
    }
    s
}

fn typst_str(val: Cow<'_, str>, _: tera::Kwargs, _: &tera::State) -> tera::Value {
    tera::Value::safe_string(&escape_string(&val))
}

/// The Typst markup of the report (exposed for tests).
pub fn markup(ctx: &Value) -> Result<String, RenderError> {
    let mut tera = tera::Tera::new();
    tera.set_escape_fn(escape_markup);
    tera.autoescape_on([".typ"]);
    tera.register_filter("typst_str", typst_str);
    tera.add_raw_template("report.typ", TEMPLATE)
        .map_err(|e| RenderError::Template(format!("{e:?}")))?;
    let context =
        tera::Context::from_serialize(ctx).map_err(|e| RenderError::Template(format!("{e:?}")))?;
    tera.render("report.typ", &context)
        .map_err(|e| RenderError::Template(format!("{e:?}")))
}

/// Typeset the report.
pub fn render(ctx: &Value, drawn: &[Drawn], prov: &Provenance) -> Result<Vec<u8>, RenderError> {
    let markup = markup(ctx)?;
    let names: Vec<String> = drawn
        .iter()
        .map(|d| format!("figures/{}-wide.svg", d.id))
        .collect();
    let mut files: Vec<(&str, &[u8])> = drawn
        .iter()
        .zip(&names)
        .map(|(d, n)| (n.as_str(), d.wide.svg.as_bytes()))
        .collect();
    files.push(("spec.toml", prov.spec_source.as_bytes()));
    Ok(super::typeset::typeset(
        &markup,
        &files,
        "scalecert report",
    )?)
}
