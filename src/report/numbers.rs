//! Numbers as reports print them: [`crate::numfmt`] (the one home of safe-side rounding for
//! every command's text), with typographic minus signs and infinities. A lower bound
//! (sigma_bar, the margin, lambda_hat) is printed rounded down, an upper bound (sigma_under,
//! kappa, gamma) rounded up, decided on the exact decimal value of the double.

pub use crate::numfmt::Rounding;

/// Decimals of every certificate bound: one fixed count, so that a column of bounds lines its
/// decimal points up (digits are of equal width in the fonts we use and in TeX's).
pub const DECIMALS: usize = 5;

/// What a report prints, each kind with one precision and one rounding wherever it appears:
/// the tables of the HTML and the PDF, captions, alt texts, figure labels, `certificate.tex`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// A lower bound of the certificate (sigma_bar, the margin, lambda_hat): [`DECIMALS`]
    /// decimals, rounded down.
    Lower,
    /// An upper bound of the certificate (sigma_under, kappa, gamma, the C2 and C3 values,
    /// a search gap): [`DECIMALS`] decimals, rounded up.
    Upper,
    /// A transform parameter alpha: 6 significant digits, nearest (a design choice, not a
    /// bound: the certificate is of the double, which the JSON keeps).
    Transform,
    /// A simulated value (a deviation, the ratio deviation/bound): 3 significant digits,
    /// nearest; the run's allowance says how far it can be trusted.
    Simulated,
    /// An upper bound of a simulated value (an integration allowance, "below v"): 2
    /// significant digits, rounded up.
    SimulatedBound,
    /// A time or delay the report derives (where a ratio peaks, where lambda_hat halves): 4
    /// significant digits, nearest.
    Time,
    /// A spec input (the delay, the horizon, a velocity): as written, the shortest decimal
    /// that reads back as the same double.
    Input,
    /// A link's own delay tau_ij, or the bound of a time-varying one, as written to 15
    /// significant digits, nearest: a bound is raised by the few ulps its enclosure over
    /// t >= 0 needs (0.15 becomes 0.15000000000000002), which the spec did not write.
    LinkDelay,
}

impl Quantity {
    /// `x` as every report prints this kind of quantity, with a typographic minus.
    pub fn text(self, x: f64) -> String {
        match self {
            Quantity::Lower => fixed(x, Rounding::Down).replace('-', "−"),
            Quantity::Upper => fixed(x, Rounding::Up).replace('-', "−"),
            Quantity::Transform => format(x, 6, Rounding::Nearest),
            Quantity::Simulated => format(x, 3, Rounding::Nearest),
            Quantity::SimulatedBound => format(x, 2, Rounding::Up),
            Quantity::Time => format(x, 4, Rounding::Nearest),
            Quantity::Input => std::format!("{x}").replace('-', "−"),
            Quantity::LinkDelay => format(x, 15, Rounding::Nearest),
        }
    }

    /// [`Quantity::text`] with ASCII minus signs, for LaTeX.
    pub fn ascii(self, x: f64) -> String {
        self.text(x).replace('−', "-")
    }
}

/// `x` with exactly [`DECIMALS`] decimals, rounded as `dir` asks; scientific notation (which
/// does not align) only where fixed notation would print no significant digit, and for
/// |x| >= 1e5 (6 significant digits). ASCII.
fn fixed(x: f64, dir: Rounding) -> String {
    if x.is_infinite() {
        return format(x, 1, dir).replace('−', "-");
    }
    if !x.is_finite() || x == 0.0 {
        return std::format!("{:.*}", DECIMALS, 0.0);
    }
    if x.abs() >= 1e5 {
        return crate::numfmt::format(x, 6, dir);
    }
    let int_digits = x.abs().log10().floor() as i64 + 1;
    let digits = (DECIMALS as i64 + int_digits).max(1) as usize;
    let text = crate::numfmt::format(x, digits, dir);
    if text.contains('e') {
        return text;
    }
    let (int, frac) = text.split_once('.').unwrap_or((&text, ""));
    let frac: String = frac
        .chars()
        .chain(std::iter::repeat('0'))
        .take(DECIMALS)
        .collect();
    std::format!("{int}.{frac}")
}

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
    fn bounds_print_with_fixed_decimals_on_their_safe_side() {
        assert_eq!(Quantity::Lower.ascii(0.44286181599076), "0.44286");
        assert_eq!(Quantity::Upper.ascii(0.44286181599076), "0.44287");
        assert_eq!(Quantity::Upper.ascii(4.8311535004990676), "4.83116");
        assert_eq!(Quantity::Upper.ascii(21.781141262051484), "21.78115");
        // The double 0.2 is 0.2000000000000000111...: its upper bound prints above 0.2.
        assert_eq!(Quantity::Upper.ascii(0.2), "0.20001");
        assert_eq!(Quantity::Lower.ascii(0.25), "0.25000");
        assert_eq!(Quantity::Upper.ascii(9.999999), "10.00000");
        assert_eq!(Quantity::Lower.ascii(-0.5), "-0.50000");
        assert_eq!(Quantity::Lower.text(-0.5), "−0.50000");
        assert_eq!(Quantity::Lower.ascii(1.003e-6), "1e-6");
        assert_eq!(Quantity::Upper.ascii(5.0321456e6), "5.03215e6");
        assert_eq!(Quantity::Upper.text(f64::INFINITY), "∞");
        // A spec input prints as written; a link delay too, without the ulps of its
        // enclosure.
        assert_eq!(Quantity::Input.text(0.33), "0.33");
        assert_eq!(Quantity::LinkDelay.text(0.15000000000000002), "0.15");
        assert_eq!(Quantity::LinkDelay.text(0.299873), "0.299873");
        assert_eq!(Quantity::LinkDelay.text(0.043), "0.043");
        assert_eq!(Quantity::Input.ascii(-0.1), "-0.1");
    }

    #[test]
    fn formats_read_as_papers_print_them() {
        assert_eq!(format(0.4428618449, 7, Rounding::Down), "0.4428618");
        assert_eq!(format(0.4428618551, 7, Rounding::Down), "0.4428618");
        assert_eq!(format(0.4428618551, 7, Rounding::Up), "0.4428619");
        assert_eq!(format(21.781141, 7, Rounding::Up), "21.78115");
        assert_eq!(format(1.5e-10, 2, Rounding::Nearest), "1.5e−10");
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
