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

/// Decimals of every bound in the table: one fixed count, so that the right-aligned column
/// lines the decimal points up (digits are of equal width in TeX's fonts).
const DECIMALS: usize = 5;

/// `x` with exactly [`DECIMALS`] decimals, rounded as `dir` asks (scientific notation, which
/// does not align, only where fixed notation would print no significant digit).
fn fixed(x: f64, dir: Rounding) -> String {
    if !x.is_finite() || x == 0.0 {
        return format!("{:.*}", DECIMALS, 0.0);
    }
    let int_digits = x.abs().log10().floor() as i64 + 1;
    let digits = (DECIMALS as i64 + int_digits).max(1) as usize;
    let text = format_ascii(x, digits, dir);
    if text.contains('e') {
        return text;
    }
    let (int, frac) = text.split_once('.').unwrap_or((&text, ""));
    let frac: String = frac
        .chars()
        .chain(std::iter::repeat('0'))
        .take(DECIMALS)
        .collect();
    format!("{int}.{frac}")
}

/// The table, a complete `table` environment with caption and label.
pub fn certificate_table(c: &Certificate) -> String {
    let down = |x: f64| fixed(x, Rounding::Down);
    let up = |x: f64| fixed(x, Rounding::Up);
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
        ("$\\gamma$", "upper bound", opt(c.gamma, &up)),
    ];
    for (k, what, v) in rows {
        let v = if v == "--" { v } else { format!("${v}$") };
        let _ = writeln!(s, "    {k} & {what} & {v} \\\\");
    }
    let _ = writeln!(s, "    \\midrule");
    let _ = writeln!(s, "    Transform $\\alpha$ & & $({alphas})$ \\\\");
    let _ = writeln!(s, "    \\bottomrule");
    let _ = writeln!(s, "  \\end{{tabular}}");
    let _ = writeln!(s, "\\end{{table}}");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_decimals_round_to_the_safe_side_and_keep_trailing_zeros() {
        assert_eq!(fixed(0.44286181599076, Rounding::Down), "0.44286");
        assert_eq!(fixed(0.44286181599076, Rounding::Up), "0.44287");
        assert_eq!(fixed(4.8311535004990676, Rounding::Up), "4.83116");
        assert_eq!(fixed(21.781141262051484, Rounding::Up), "21.78115");
        // 0.2 is the double above 1/5: rounded up it is not "0.20000".
        assert_eq!(fixed(0.2, Rounding::Up), "0.20001");
        assert_eq!(fixed(0.25, Rounding::Down), "0.25000");
        assert_eq!(fixed(9.999999, Rounding::Up), "10.00000");
        assert_eq!(fixed(-0.5, Rounding::Down), "-0.50000");
    }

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
