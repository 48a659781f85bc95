//! Numbers as reports print them: [`crate::numfmt`] (the one home of safe-side rounding for
//! every command's text), with typographic minus signs and infinities. A lower bound
//! (sigma_bar, the margin, lambda_hat) is printed rounded down, an upper bound (sigma_under,
//! kappa, gamma) rounded up, decided on the exact decimal value of the double.

pub use crate::numfmt::Rounding;

/// `x` to `digits` significant digits, fixed notation for 1e-3 <= |x| < 1e5, otherwise
/// scientific (`1.234e−5`), rounded as `dir` asks ([`crate::numfmt::format`]), with `−` for
/// minus and `∞` for infinities.
pub fn format(x: f64, digits: usize, dir: Rounding) -> String {
    if x.is_infinite() {
        return if x > 0.0 {
            "∞".into()
        } else {
            "−∞".into()
        };
    }
    crate::numfmt::format(x, digits, dir).replace('-', "−")
}

/// `format` with ASCII minus signs, for JSON-adjacent text such as LaTeX.
pub fn format_ascii(x: f64, digits: usize, dir: Rounding) -> String {
    format(x, digits, dir).replace('−', "-")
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
        assert_eq!(format(f64::NEG_INFINITY, 3, Rounding::Down), "−∞");
    }

    /// The double 0.1 is 0.1000000000000000055511151231257827...: "0.1" is below it, so an
    /// upper bound of 0.1 must print larger (the parse of "0.1" is the double 0.1, which hid
    /// this when the check compared parses).
    #[test]
    fn an_upper_bound_of_the_double_one_tenth_is_above_one_tenth() {
        assert_eq!(format(0.1, 7, Rounding::Up), "0.1000001");
        assert_eq!(format(0.1, 7, Rounding::Down), "0.1");
    }
}
