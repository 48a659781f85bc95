//! The HTML report: one self-contained file rendered from `templates/report.html.tera`
//! (compiled into the binary), with the figures inlined as SVG. Tera escapes every string of
//! the context for HTML; only our own SVG is marked safe.

use super::document::{Drawn, RenderError};
use serde_json::Value;

const TEMPLATE: &str = include_str!("../../templates/report.html.tera");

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
    tera.autoescape_on([".html"]);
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
    tera.render("report.html", &context)
        .map_err(|e| RenderError::Template(format!("{e:?}")))
}
