//! The HTML report: one self-contained file rendered from `templates/report.html.tera`
//! (compiled into the binary), with the figures inlined as SVG at both widths (the column width on narrow screens, where the
//! wide one would shrink its text below legibility). Tera escapes every string of
//! the context for HTML; only our own SVG is marked safe.

use super::document::{Drawn, RenderError};
use serde_json::Value;
use std::borrow::Cow;
use std::io::Write;

const TEMPLATE: &str = include_str!("../../templates/report.html.tera");

/// Escape text for HTML (`& < > " '`).
fn escape_text(input: &str, out: &mut dyn Write) -> std::io::Result<()> {
    for c in input.chars() {
        match c {
            '&' => out.write_all(b"&amp;")?,
            '<' => out.write_all(b"&lt;")?,
            '>' => out.write_all(b"&gt;")?,
            '"' => out.write_all(b"&quot;")?,
            '\'' => out.write_all(b"&#x27;")?,
            c => write!(out, "{c}")?,
        }
    }
    Ok(())
}

/// Every context string, escaped for HTML and set as prose ([`super::prose`]): numbers bound
/// to their units and relations to their operands, scientific notation as 1.8×10<sup>−5</sup>,
/// `x_i` as <i>x</i><sub>i</sub>.
fn escape_prose(input: &str, out: &mut dyn Write) -> std::io::Result<()> {
    super::prose::write(input, &Html, out)
}

/// Prose in HTML.
struct Html;

impl super::prose::Markup for Html {
    fn text(&self, text: &str, out: &mut dyn Write) -> std::io::Result<()> {
        escape_text(text, out)
    }
    fn power(&self, mantissa: &str, exponent: &str, out: &mut dyn Write) -> std::io::Result<()> {
        write!(out, "{mantissa}×10<sup>{exponent}</sup>")
    }
    fn subscript(
        &self,
        base: &str,
        sub: &str,
        primes: usize,
        out: &mut dyn Write,
    ) -> std::io::Result<()> {
        write!(out, "<i>{base}</i>{}<sub>{sub}</sub>", "′".repeat(primes))
    }
}

/// The `plain` filter: code (the spec, the command, the coupling) and attribute values
/// escaped as they are, not set as prose.
fn plain(val: Cow<'_, str>, _: tera::Kwargs, _: &tera::State) -> tera::Value {
    let mut out = Vec::with_capacity(val.len());
    // Writing to a Vec cannot fail.
    let _ = escape_text(&val, &mut out);
    tera::Value::safe_string(&String::from_utf8_lossy(&out))
}

/// The SVG of a figure, ready to inline: without its XML declaration.
fn inline_svg(svg: &str) -> &str {
    match svg.find("<svg") {
        Some(i) => &svg[i..],
        None => svg,
    }
}

/// Render the page from the report context.
pub fn render(ctx: &Value, drawn: &[Drawn]) -> Result<String, RenderError> {
    let mut tera = tera::Tera::new();
    tera.set_escape_fn(escape_prose);
    tera.autoescape_on([".html"]);
    tera.register_filter("plain", plain);
    tera.add_raw_template("report.html", TEMPLATE)
        .map_err(|e| RenderError::Template(format!("{e:?}")))?;
    let mut context =
        tera::Context::from_serialize(ctx).map_err(|e| RenderError::Template(format!("{e:?}")))?;
    let svgs: serde_json::Map<String, Value> = drawn
        .iter()
        .map(|d| {
            (
                d.id.to_string(),
                Value::String(inline_svg(&d.wide.svg).to_string()),
            )
        })
        .collect();
    context.insert("svgs", &svgs);
    let column: serde_json::Map<String, Value> = drawn
        .iter()
        .map(|d| {
            (
                d.id.to_string(),
                Value::String(inline_svg(&d.column.svg).to_string()),
            )
        })
        .collect();
    context.insert("column_svgs", &column);
    tera.render("report.html", &context)
        .map_err(|e| RenderError::Template(format!("{e:?}")))
}
