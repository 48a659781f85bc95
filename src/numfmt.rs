//! Numbers as every command prints them: a fixed number of significant digits, rounded in the
//! direction that keeps a printed bound on the safe side. A lower bound (sigma_bar, the margin,
//! lambda_hat, delayed_scale) is printed rounded down, an upper bound (sigma_under, kappa, gamma,
//! the C2 and C3 values) rounded up, so a reader who copies the printed digits never gets a
//! stronger claim than the certificate proves. The human text of `certify`, `design`, `check`
//! and the report all print through [`format()`]; JSON keeps the full double (shortest
//! round-trip, which parses back to the same double).
//!
//! The direction is decided on the *exact* decimal expansion of the double (finite: a double is
//! m 2^e, and m 2^e = m 5^(-e) / 10^(-e) for e < 0), computed with a small base-10^9 integer
//! below. Comparing the *parse* of the printed decimal with the double is not enough: "0.1"
//! parses to the double 0.1 but its decimal value is below it
//! (0.1000000000000000055511151231257827...).

/// Significant digits of a bound in the commands' text output: enough to compare two runs,
/// few enough to read. Rounded up or down as the bound requires, so the last digit may differ
/// from the nearest decimal by one unit.
pub const TEXT_DIGITS: usize = 10;

/// Which way a printed value may be rounded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rounding {
    /// The value is a lower bound: print a decimal <= it.
    Down,
    /// The value is an upper bound: print a decimal >= it.
    Up,
    /// An estimate: nearest (ties to even digit).
    Nearest,
}

/// `x` to `digits` (at least 1) significant digits, rounded as `dir` asks, with trailing zeros
/// dropped. Fixed notation when the printed value v has 1e-3 <= |v| < 1e5, otherwise scientific
/// (`1.234e-5`, `6.02e23`). ASCII only: `-` for minus, `inf` / `-inf`, `NaN`; zero (of either
/// sign) prints as `0`.
pub fn format(x: f64, digits: usize, dir: Rounding) -> String {
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    if x == 0.0 {
        return "0".into();
    }
    let digits = digits.max(1);
    let negative = x < 0.0;
    let (all, scale) = exact_decimal(x.abs());
    // |x| = all * 10^-scale; the first digit has weight 10^exp10.
    let mut exp10 = all.len() as i32 - 1 - scale;
    let mut head: Vec<u8> = all.bytes().take(digits).collect();
    let tail = if all.len() > digits {
        &all.as_bytes()[digits..]
    } else {
        &[][..]
    };
    head.resize(digits, b'0');
    let inexact = tail.iter().any(|&c| c != b'0');
    let away = match dir {
        // Away from zero for a positive upper bound or a negative lower bound.
        Rounding::Up => inexact && !negative,
        Rounding::Down => inexact && negative,
        Rounding::Nearest => match tail.first() {
            None => false,
            Some(&c) if c > b'5' => true,
            Some(&c) if c < b'5' => false,
            Some(_) => {
                let above_half = tail[1..].iter().any(|&c| c != b'0');
                above_half || (head[digits - 1] - b'0') % 2 == 1
            }
        },
    };
    if away && increment(&mut head) {
        // 99..9 + 1 carried into a new leading digit: 10..0, one digit more, drop the last.
        head.insert(0, b'1');
        head.truncate(digits);
        exp10 += 1;
    }
    let body = if (-3..5).contains(&exp10) {
        fixed(&head, exp10)
    } else {
        scientific(&head, exp10)
    };
    if negative {
        format!("-{body}")
    } else {
        body
    }
}

/// A lower bound in the commands' text: [`TEXT_DIGITS`] digits, rounded down.
pub fn lower(x: f64) -> String {
    format(x, TEXT_DIGITS, Rounding::Down)
}

/// An upper bound in the commands' text: [`TEXT_DIGITS`] digits, rounded up.
pub fn upper(x: f64) -> String {
    format(x, TEXT_DIGITS, Rounding::Up)
}

/// An enclosure `[lo, hi]` in the commands' text: lo rounded down, hi rounded up.
pub fn enclosure(lo: f64, hi: f64) -> String {
    format!("[{}, {}]", lower(lo), upper(hi))
}

/// Adds one unit in the last place of a decimal digit string; true when it carried out of the
/// first digit (the string is then all zeros).
fn increment(digits: &mut [u8]) -> bool {
    for d in digits.iter_mut().rev() {
        if *d == b'9' {
            *d = b'0';
        } else {
            *d += 1;
            return false;
        }
    }
    true
}

/// Digits with the first of weight 10^exp10, -3 <= exp10 < 5, as `123.45` / `0.00123`.
fn fixed(head: &[u8], exp10: i32) -> String {
    let text = |d: &[u8]| String::from_utf8_lossy(d).into_owned();
    let (int, frac) = if exp10 >= 0 {
        let k = exp10 as usize + 1;
        if head.len() <= k {
            (text(head) + &"0".repeat(k - head.len()), String::new())
        } else {
            (text(&head[..k]), text(&head[k..]))
        }
    } else {
        (
            "0".to_string(),
            "0".repeat((-exp10 - 1) as usize) + &text(head),
        )
    };
    let frac = frac.trim_end_matches('0');
    if frac.is_empty() {
        int
    } else {
        format!("{int}.{frac}")
    }
}

/// Digits with the first of weight 10^exp10, as `1.2345e-7`.
fn scientific(head: &[u8], exp10: i32) -> String {
    let first = char::from(head[0]);
    let rest = String::from_utf8_lossy(&head[1..]);
    let rest = rest.trim_end_matches('0');
    if rest.is_empty() {
        format!("{first}e{exp10}")
    } else {
        format!("{first}.{rest}e{exp10}")
    }
}

/// The exact decimal value of a finite positive double: (digits without leading zeros, s) with
/// x = digits * 10^-s, and no trailing zeros after the decimal point.
fn exact_decimal(x: f64) -> (String, i32) {
    let bits = x.to_bits();
    let exp_bits = ((bits >> 52) & 0x7ff) as i32;
    let frac = bits & ((1u64 << 52) - 1);
    // x = m 2^e with an integer m.
    let (m, e) = if exp_bits == 0 {
        (frac, -1074)
    } else {
        (frac | (1u64 << 52), exp_bits - 1075)
    };
    let mut n = Big::from_u64(m);
    if e >= 0 {
        n.mul_pow(2, 31, e as u32);
        (n.to_decimal(), 0)
    } else {
        // m 2^e = m 5^-e / 10^-e, without the trailing zeros an even m leaves.
        n.mul_pow(5, 13, (-e) as u32);
        let mut digits = n.to_decimal();
        let mut scale = -e;
        while scale > 0 && digits.ends_with('0') {
            digits.pop();
            scale -= 1;
        }
        (digits, scale)
    }
}

/// A nonnegative integer in base 10^9, least significant limb first.
struct Big(Vec<u32>);

const LIMB: u64 = 1_000_000_000;

impl Big {
    fn from_u64(v: u64) -> Big {
        let mut limbs = Vec::new();
        let mut v = v;
        while v > 0 {
            limbs.push((v % LIMB) as u32);
            v /= LIMB;
        }
        Big(limbs)
    }

    /// self *= k for k < 2^32.
    fn mul_small(&mut self, k: u64) {
        let mut carry = 0u64;
        for limb in &mut self.0 {
            let t = u64::from(*limb) * k + carry;
            *limb = (t % LIMB) as u32;
            carry = t / LIMB;
        }
        while carry > 0 {
            self.0.push((carry % LIMB) as u32);
            carry /= LIMB;
        }
    }

    /// self *= base^power, in steps of base^chunk (base^chunk < 2^32).
    fn mul_pow(&mut self, base: u64, chunk: u32, power: u32) {
        let mut left = power;
        while left > 0 {
            let step = left.min(chunk);
            self.mul_small(base.pow(step));
            left -= step;
        }
    }

    fn to_decimal(&self) -> String {
        let mut limbs = self.0.iter().rev();
        let mut s = limbs.next().map_or("0".to_string(), u32::to_string);
        for limb in limbs {
            s.push_str(&format!("{limb:09}"));
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_expansions_of_known_doubles() {
        // 0.1 = 3602879701896397 / 2^55 exactly.
        assert_eq!(
            exact_decimal(0.1),
            (
                "1000000000000000055511151231257827021181583404541015625".to_string(),
                55
            )
        );
        assert_eq!(exact_decimal(1.0), ("1".to_string(), 0));
        assert_eq!(exact_decimal(1024.5), ("10245".to_string(), 1));
        // 2^-1074 has 751 significant digits, 1074 decimals.
        let (d, s) = exact_decimal(f64::from_bits(1));
        assert_eq!((d.len(), s), (751, 1074));
        assert!(d.starts_with("494065645841246544176568792868221372365059"));
        let (d, s) = exact_decimal(f64::MAX);
        assert_eq!((d.len(), s), (309, 0));
        assert!(d.starts_with("17976931348623157081452742373170435679807"));
    }

    #[test]
    fn the_printed_decimal_is_compared_not_its_parse() {
        // "0.1" parses to the double 0.1 but is below it.
        assert_eq!(format(0.1, 7, Rounding::Up), "0.1000001");
        assert_eq!(format(0.1, 7, Rounding::Down), "0.1");
        assert_eq!(format(-0.1, 7, Rounding::Down), "-0.1000001");
        assert_eq!(format(-0.1, 7, Rounding::Up), "-0.1");
        assert_eq!(format(0.1, 7, Rounding::Nearest), "0.1");
    }

    #[test]
    fn notation_and_trailing_zeros() {
        assert_eq!(format(0.4428618449, 7, Rounding::Down), "0.4428618");
        assert_eq!(format(0.4428618551, 7, Rounding::Up), "0.4428619");
        assert_eq!(format(21.781141, 7, Rounding::Up), "21.78115");
        assert_eq!(format(1.5e-10, 2, Rounding::Nearest), "1.5e-10");
        assert_eq!(format(-0.6087531, 6, Rounding::Nearest), "-0.608753");
        assert_eq!(format(9.99999, 3, Rounding::Up), "10");
        assert_eq!(format(99999.5, 3, Rounding::Up), "1e5");
        assert_eq!(format(1.0, 10, Rounding::Up), "1");
        assert_eq!(format(-0.0, 10, Rounding::Down), "0");
        assert_eq!(format(12345.0, 3, Rounding::Down), "12300");
        assert_eq!(format(0.00123, 3, Rounding::Nearest), "0.00123");
        assert_eq!(format(0.000999, 3, Rounding::Nearest), "9.99e-4");
        assert_eq!(format(f64::MAX, 3, Rounding::Up), "1.8e308");
        assert_eq!(format(f64::MAX, 3, Rounding::Down), "1.79e308");
        assert_eq!(format(f64::INFINITY, 3, Rounding::Up), "inf");
        assert_eq!(format(f64::NEG_INFINITY, 3, Rounding::Up), "-inf");
        assert_eq!(format(f64::NAN, 3, Rounding::Up), "NaN");
        // Ties go to the even digit only when rounding to nearest.
        assert_eq!(format(0.125, 2, Rounding::Nearest), "0.12");
        assert_eq!(format(0.375, 2, Rounding::Nearest), "0.38");
    }

    #[test]
    fn text_helpers_round_each_end_outward() {
        assert_eq!(lower(0.44286181599076), "0.4428618159");
        assert_eq!(upper(4.8311535004990676), "4.831153501");
        assert_eq!(enclosure(-1.0, -0.0), "[-1, 0]");
        assert_eq!(
            enclosure(1e-300 / 3.0, 2.0 / 3.0),
            "[3.333333333e-301, 0.6666666667]"
        );
    }
}
