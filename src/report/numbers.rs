//! Numbers as reports print them: a fixed number of significant digits, rounded in the
//! direction that keeps a printed bound on the safe side. A lower bound (sigma_bar, the
//! margin, lambda_hat) is printed rounded down, an upper bound (sigma_under, kappa, gamma)
//! rounded up, so a reader who copies the printed digits never gets a stronger claim than the
//! certificate proves.

/// Which way a printed value may be rounded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rounding {
    /// The value is a lower bound: print a decimal <= it.
    Down,
    /// The value is an upper bound: print a decimal >= it.
    Up,
    /// An estimate: nearest.
    Nearest,
}

/// `x` to `digits` significant digits, fixed notation for 1e-3 <= |x| < 1e5, otherwise
/// scientific (`1.234e-5`), rounded as `dir` asks. Non-finite values print as words.
pub fn format(x: f64, digits: usize, dir: Rounding) -> String {
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 {
            "∞".into()
        } else {
            "−∞".into()
        };
    }
    if x == 0.0 {
        return "0".into();
    }
    let digits = digits.max(1);
    let text = nearest(x, digits);
    let printed: f64 = text.parse().unwrap_or(x);
    let wrong = match dir {
        Rounding::Down => printed > x,
        Rounding::Up => printed < x,
        Rounding::Nearest => false,
    };
    let text = if wrong {
        step(&text, matches!(dir, Rounding::Up))
    } else {
        text
    };
    trim_zeros(&text).replace('-', "−")
}

/// Drop trailing zeros after a decimal point (`0.1000000` reads as `0.1`, `10.0` as `10`),
/// in fixed and in scientific notation.
fn trim_zeros(text: &str) -> String {
    let (mantissa, exponent) = match text.split_once('e') {
        Some((m, e)) => (m, Some(e)),
        None => (text, None),
    };
    let mantissa = if mantissa.contains('.') {
        mantissa.trim_end_matches('0').trim_end_matches('.')
    } else {
        mantissa
    };
    match exponent {
        Some(e) => std::format!("{mantissa}e{e}"),
        None => mantissa.to_string(),
    }
}

/// `format` with ASCII minus signs, for JSON-adjacent text such as LaTeX.
pub fn format_ascii(x: f64, digits: usize, dir: Rounding) -> String {
    format(x, digits, dir).replace('−', "-")
}

/// Round to nearest at `digits` significant digits.
fn nearest(x: f64, digits: usize) -> String {
    let a = x.abs();
    if (1e-3..1e5).contains(&a) {
        let exp10 = a.log10().floor() as i32;
        let decimals = (digits as i32 - 1 - exp10).max(0) as usize;
        let s = std::format!("{x:.decimals$}");
        // Rounding may carry into a new digit (9.9999 -> 10.000): one decimal fewer then.
        let carried = s
            .parse::<f64>()
            .is_ok_and(|v| v.abs() >= 10f64.powi(exp10 + 1));
        if carried && decimals > 0 {
            let d = decimals - 1;
            return std::format!("{x:.d$}");
        }
        s
    } else {
        let p = digits - 1;
        std::format!("{x:.p$e}")
    }
}

/// Move the decimal `text` one unit of its last digit away from zero (`away`) or towards
/// zero, keeping its notation. Used when round-to-nearest went the wrong way.
fn step(text: &str, up: bool) -> String {
    let negative = text.starts_with('-');
    let body = text.trim_start_matches('-');
    let (mantissa, exponent) = match body.split_once('e') {
        Some((m, e)) => (m.to_string(), Some(e.to_string())),
        None => (body.to_string(), None),
    };
    // Up for a positive number and down for a negative one both move away from zero.
    let away = up != negative;
    let decimals = mantissa.split_once('.').map_or(0, |(_, f)| f.len());
    let digits: String = mantissa.chars().filter(|c| *c != '.').collect();
    let mut n: u128 = digits.parse().unwrap_or(0);
    n = if away { n + 1 } else { n.saturating_sub(1) };
    let mut s = n.to_string();
    let width = digits.len();
    if s.len() < width {
        s = std::format!("{s:0>width$}");
    }
    let int_len = s.len() - decimals;
    let mut out = if decimals > 0 {
        std::format!("{}.{}", &s[..int_len], &s[int_len..])
    } else {
        s
    };
    if let Some(e) = exponent {
        // 9.99e-5 stepped away becomes 10.00e-5: renormalise the mantissa.
        if out.split('.').next().map_or(0, str::len) > 1 {
            let v: f64 = std::format!("{out}e{e}").parse().unwrap_or(0.0);
            let p = decimals;
            out = std::format!("{v:.p$e}");
            return if negative {
                std::format!("-{out}")
            } else {
                out
            };
        }
        out = std::format!("{out}e{e}");
    }
    if negative {
        std::format!("-{out}")
    } else {
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn value(s: &str) -> f64 {
        s.replace('−', "-").parse().unwrap()
    }

    #[test]
    fn directed_rounding_brackets_the_value() {
        for &x in &[
            0.4428618449,
            0.2210574001,
            21.781141,
            4.83115351,
            1.5e-10,
            -0.6087531,
            9.99999999,
            123456.7,
            0.00099999,
        ] {
            for digits in [3, 7] {
                let lo = value(&format(x, digits, Rounding::Down));
                let hi = value(&format(x, digits, Rounding::Up));
                assert!(lo <= x && x <= hi, "{x}: {lo} .. {hi}");
                let rel = (hi - lo) / x.abs();
                assert!(
                    rel <= 2.0 * 10f64.powi(1 - digits as i32),
                    "{x} digits {digits}: {lo} .. {hi}"
                );
            }
        }
    }

    #[test]
    fn formats_read_as_papers_print_them() {
        assert_eq!(format(0.4428618449, 7, Rounding::Down), "0.4428618");
        assert_eq!(format(0.4428618551, 7, Rounding::Down), "0.4428618");
        assert_eq!(format(0.4428618551, 7, Rounding::Up), "0.4428619");
        assert_eq!(format(21.781141, 7, Rounding::Up), "21.78115");
        assert_eq!(format(1.5e-10, 2, Rounding::Nearest), "1.5e−10");
        assert_eq!(format_ascii(1.5e-10, 2, Rounding::Nearest), "1.5e-10");
        assert_eq!(format(-0.6087531, 6, Rounding::Nearest), "−0.608753");
        assert_eq!(format(9.99999, 3, Rounding::Up), "10");
        assert_eq!(format(0.1, 7, Rounding::Up), "0.1");
    }
}
