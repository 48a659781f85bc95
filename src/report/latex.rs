//! `certificate.tex`: the certificate as a booktabs table for papers (`\usepackage{booktabs}`),
//! with the bounds rounded to their safe side like every other rendering.

use super::numbers::{format_ascii, Rounding};
use crate::certify::Certificate;
use std::fmt::Write as _;

/// Escape text for LaTeX's text mode.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\textbackslash{}"),
            '&' | '%' | '$' | '#' | '_' | '{' | '}' => {
                out.push('\\');
                out.push(c);
            }
            '~' => out.push_str("\\textasciitilde{}"),
            '^' => out.push_str("\\textasciicircum{}"),
            '\n' | '\r' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// The table, a complete `table` environment with caption and label.
pub fn certificate_table(c: &Certificate) -> String {
    let d = 7;
    let down = |x: f64| format_ascii(x, d, Rounding::Down);
    let up = |x: f64| format_ascii(x, d, Rounding::Up);
    let opt = |x: Option<f64>, f: &dyn Fn(f64) -> String| x.map(f).unwrap_or_else(|| "--".into());
    let alphas = c
        .transform
        .iter()
        .map(|a| format_ascii(*a, 6, Rounding::Nearest))
        .collect::<Vec<_>>()
        .join(", ");
    let verdict = if c.certified() {
        "certified"
    } else {
        "not certified"
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        "% scalecert {}: certificate of \"{}\"",
        env!("CARGO_PKG_VERSION"),
        escape(&c.name)
    );
    let _ = writeln!(
        s,
        "% needs \\usepackage{{booktabs}}; lower bounds rounded down, upper bounds up"
    );
    let _ = writeln!(s, "\\begin{{table}}[t]");
    let _ = writeln!(s, "  \\centering");
    let _ = writeln!(
        s,
        "  \\caption{{Certificate of Proposition~1 ({verdict}): {} agents, $q = {}$, $\\tau_{{\\max}} = {}$\\,s, $p = {}$.}}",
        c.agents,
        c.layers,
        format_ascii(c.tau_max, 6, Rounding::Nearest),
        if c.norm.as_str() == "inf" { "\\infty" } else { c.norm.as_str() }
    );
    let _ = writeln!(s, "  \\label{{tab:certificate}}");
    let _ = writeln!(s, "  \\begin{{tabular}}{{@{{}}lr@{{}}}}");
    let _ = writeln!(s, "    \\toprule");
    let _ = writeln!(s, "    Quantity & Value \\\\");
    let _ = writeln!(s, "    \\midrule");
    let rows: [(&str, String); 7] = [
        ("Transform $\\alpha$", format!("$({alphas})$")),
        ("$\\bar\\sigma$", down(c.sigma_bar)),
        ("$\\underline{\\sigma}$", up(c.sigma_under)),
        ("$\\bar\\sigma - \\underline{\\sigma}$", down(c.margin)),
        ("$\\hat\\lambda$", opt(c.lambda_hat, &down)),
        ("$\\kappa$", up(c.kappa)),
        ("$\\gamma$", opt(c.gamma, &up)),
    ];
    for (k, v) in rows {
        let v = if v.starts_with('$') {
            v
        } else {
            format!("${v}$")
        };
        let _ = writeln!(s, "    {k} & {v} \\\\");
    }
    let _ = writeln!(s, "    \\bottomrule");
    let _ = writeln!(s, "  \\end{{tabular}}");
    let _ = writeln!(s, "\\end{{table}}");
    s
}
