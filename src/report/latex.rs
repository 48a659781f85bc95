//! `certificate.tex`: the certificate as a booktabs table for papers (`\usepackage{booktabs}`),
//! with the bounds rounded to their safe side like every other rendering; `link-delays.tex`,
//! the links' own delays, when the report lists them.

use super::link_delays::LinkDelayFacts;
use super::numbers::Quantity;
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
    let down = |x: f64| Quantity::Lower.ascii(x);
    let up = |x: f64| Quantity::Upper.ascii(x);
    let opt = |x: Option<f64>, f: &dyn Fn(f64) -> String| x.map(f).unwrap_or_else(|| "--".into());
    let alphas = c
        .transform
        .iter()
        .map(|a| Quantity::Transform.ascii(*a))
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
        Quantity::Input.ascii(c.tau_max),
        if c.norm.as_str() == "inf" { "\\infty" } else { c.norm.as_str() }
    );
    let _ = writeln!(s, "  \\label{{tab:scalecert-certificate}}");
    let _ = writeln!(s, "  \\begin{{tabular}}{{@{{}}llr@{{}}}}");
    let _ = writeln!(s, "    \\toprule");
    let _ = writeln!(s, "    Quantity & & Value \\\\");
    let _ = writeln!(s, "    \\midrule");
    let rows: [(&str, &str, String); 6] = [
        ("$\\bar\\sigma$", "lower bound, s$^{-1}$", down(c.sigma_bar)),
        (
            "$\\underline{\\sigma}$",
            "upper bound, s$^{-1}$",
            up(c.sigma_under),
        ),
        (
            "$\\bar\\sigma - \\underline{\\sigma}$",
            "lower bound, s$^{-1}$",
            down(c.margin),
        ),
        (
            "$\\hat\\lambda$",
            "lower bound, s$^{-1}$",
            opt(c.lambda_hat, &down),
        ),
        ("$\\kappa$", "upper bound", up(c.kappa)),
        ("$\\gamma$", "upper bound, s", opt(c.gamma, &up)),
    ];
    for (k, what, v) in rows {
        let v = if v == "--" { v } else { format!("${v}$") };
        let _ = writeln!(s, "    {k} & {what} & {v} \\\\");
    }
    let _ = writeln!(s, "    \\midrule");
    // Across the three columns: in the value column it made the table 1.2 pt wider than an
    // IEEE column (pdflatex's overfull box, tests/suite/report.rs).
    let _ = writeln!(
        s,
        "    \\multicolumn{{3}}{{@{{}}l@{{}}}}{{Transform $\\alpha = ({alphas})$}} \\\\"
    );
    let _ = writeln!(s, "    \\bottomrule");
    let _ = writeln!(s, "  \\end{{tabular}}");
    let _ = writeln!(s, "\\end{{table}}");
    s
}

/// `link-delays.tex`: the links' own delays as a booktabs table (Table 4 of the report), one
/// row per link in the spec's order, tau_max in bold; a time-varying delay as its
/// expression with its bound.
pub fn link_delays_table(name: &str, f: &LinkDelayFacts) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "% scalecert {}: link delays of \"{}\"",
        env!("CARGO_PKG_VERSION"),
        escape(name)
    );
    let _ = writeln!(s, "% needs \\usepackage{{booktabs}}");
    let _ = writeln!(s, "\\begin{{table}}[t]");
    let _ = writeln!(s, "  \\centering");
    let _ = writeln!(
        s,
        "  \\caption{{Link delays: agent $i$ hears agent $j$ with delay $\\tau_{{ij}}$; in bold the largest, $\\tau_{{\\max}} = {}$\\,s, with which $\\hat\\lambda$ is computed.}}",
        Quantity::LinkDelay.ascii(f.largest)
    );
    let _ = writeln!(s, "  \\label{{tab:scalecert-link-delays}}");
    let _ = writeln!(s, "  \\begin{{tabular}}{{@{{}}lr@{{}}}}");
    let _ = writeln!(s, "    \\toprule");
    let _ = writeln!(s, "    Link $i \\leftarrow j$ & $\\tau_{{ij}}$ (s) \\\\");
    let _ = writeln!(s, "    \\midrule");
    for (k, l) in f.links.iter().enumerate() {
        let bound = Quantity::LinkDelay.ascii(l.bound);
        let value = match &l.expr {
            Some(e) => format!("\\texttt{{{}}} $\\le {bound}$", escape(e)),
            None => format!("${bound}$"),
        };
        let value = if f.attains(k) {
            format!("\\boldmath\\textbf{{{value}}}")
        } else {
            value
        };
        let _ = writeln!(
            s,
            "    ${} \\leftarrow {}$ & {value} \\\\",
            l.listener, l.heard
        );
    }
    let _ = writeln!(s, "    \\bottomrule");
    let _ = writeln!(s, "  \\end{{tabular}}");
    let _ = writeln!(s, "\\end{{table}}");
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::numbers::DECIMALS;

    /// The seed's table: every bound with the same five decimals (so the decimal points line
    /// up in the right-aligned column), its unit or kind named, and a label that names the
    /// tool (a paper's own `tab:certificate` would clash).
    #[test]
    fn the_seed_table_aligns_its_decimals_and_names_its_units() {
        let src = include_str!("../../examples/seed.toml");
        let spec = crate::spec::parse(src, "seed.toml", &[]).expect("seed parses");
        let net = crate::network::Network::build(&spec.topology).expect("network");
        let opts = crate::certify::CertifyOptions::from_spec(&spec);
        let cert = crate::certify::certify(&spec, &net, &opts).expect("certificate");
        let table = certificate_table(&cert);
        assert!(
            table.contains("\\label{tab:scalecert-certificate}"),
            "{table}"
        );
        let values: Vec<&str> = table
            .lines()
            .filter(|l| l.contains("bound") && l.trim_start().starts_with('$'))
            .map(|l| l.split('&').nth(2).expect("three cells").trim())
            .collect();
        assert_eq!(values.len(), 6, "{table}");
        for v in values {
            let number = v.trim_end_matches("\\\\").trim().trim_matches('$');
            let (_, frac) = number.split_once('.').expect("a decimal point");
            assert_eq!(frac.len(), DECIMALS, "{v}");
        }
        assert_eq!(table.matches("s$^{-1}$").count(), 4, "{table}");
    }
}
