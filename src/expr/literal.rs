//! Decimal literals: how a decimal relates to the double it parses to, and exact printing.
//!
//! A literal such as `0.1` denotes the real number 1/10, not the double nearest to it, so an
//! inexact literal is enclosed by the double and its neighbour on the side where the decimal
//! lies. Doubles have finite decimal expansions, so both sides are compared exactly as
//! digit strings (Rust's `{:.N e}` formatting prints exact digits).

use std::cmp::Ordering;

/// Enough significant digits for the exact decimal expansion of any double (at most 767).
const EXACT_DIGITS: usize = 800;

/// A positive decimal d_1.d_2 d_3 ... x 10^exp with d_1 != 0 and no trailing zeros.
#[derive(Debug, PartialEq, Eq)]
struct Decimal {
    digits: Vec<u8>,
    exp: i64,
}

impl Decimal {
    fn cmp(&self, other: &Decimal) -> Ordering {
        self.exp
            .cmp(&other.exp)
            .then_with(|| self.digits.cmp(&other.digits))
    }
}

/// Normalizes a digit string (ASCII digits) with value int(digits) x 10^exp10; `None` for zero.
fn normalize(digits: &[u8], exp10: i64) -> Option<Decimal> {
    let first = digits.iter().position(|&d| d != b'0')?;
    let last = digits.iter().rposition(|&d| d != b'0')?;
    let trailing = (digits.len() - 1 - last) as i64;
    let kept = &digits[first..=last];
    // int(kept) x 10^(exp10 + trailing) = d_1.d_2... x 10^(exp10 + trailing + len - 1).
    Some(Decimal {
        digits: kept.to_vec(),
        exp: exp10
            .saturating_add(trailing)
            .saturating_add(kept.len() as i64 - 1),
    })
}

/// Parses a nonnegative decimal literal `digits[.digits][(e|E)[+-]digits]` into its exact
/// value (`None` for zero). Exponents beyond i64 saturate; such literals overflow or
/// underflow as doubles anyway.
fn parse_decimal(text: &str) -> Option<Decimal> {
    let (mantissa, exponent) = match text.find(['e', 'E']) {
        Some(i) => (&text[..i], &text[i + 1..]),
        None => (text, ""),
    };
    let mut digits = Vec::with_capacity(mantissa.len());
    let mut frac_len: i64 = 0;
    let mut after_point = false;
    for b in mantissa.bytes() {
        if b == b'.' {
            after_point = true;
        } else {
            digits.push(b);
            if after_point {
                frac_len += 1;
            }
        }
    }
    let exp10 = if exponent.is_empty() {
        0
    } else {
        let (neg, body) = match exponent.as_bytes()[0] {
            b'-' => (true, &exponent[1..]),
            b'+' => (false, &exponent[1..]),
            _ => (false, exponent),
        };
        let magnitude = body.parse::<i64>().unwrap_or(i64::MAX / 4);
        if neg {
            -magnitude
        } else {
            magnitude
        }
    };
    normalize(&digits, exp10.saturating_sub(frac_len))
}

/// The exact decimal value of a finite positive double.
fn exact_decimal(v: f64) -> Option<Decimal> {
    let s = format!("{:.*e}", EXACT_DIGITS, v);
    let (mantissa, exponent) = s.split_once('e').expect("internal: `e` in {:e} output");
    let exp: i64 = exponent
        .parse()
        .expect("internal: integer exponent in {:e} output");
    let digits: Vec<u8> = mantissa.bytes().filter(u8::is_ascii_digit).collect();
    // mantissa = d.ddd, i.e. int(digits) x 10^(exp - (len - 1)).
    normalize(&digits, exp - (digits.len() as i64 - 1))
}

/// How the double `value` (finite, >= 0, the correctly rounded parse of `text`) compares
/// with the exact decimal `text`: `Equal` when the literal is exactly representable.
pub(crate) fn compare_to_literal(value: f64, text: &str) -> Ordering {
    match (exact_decimal(value), parse_decimal(text)) {
        (None, None) => Ordering::Equal,
        (None, Some(_)) => Ordering::Less,
        (Some(_), None) => Ordering::Greater,
        (Some(v), Some(d)) => v.cmp(&d),
    }
}

/// A decimal string for a finite double that parses back to exactly this real number: the
/// shortest round-trip form when that is exact (`0.5`, `3`, `1e300` is not), else the full
/// expansion (`1.00000000000000005551115123125782702118158340454101562e-1` for 0.1).
pub(super) fn exact_text(v: f64) -> String {
    let magnitude = v.abs();
    let short = if magnitude == 0.0 || (1e-5..1e16).contains(&magnitude) {
        format!("{magnitude}")
    } else {
        format!("{magnitude:e}")
    };
    let text = if compare_to_literal(magnitude, &short) == Ordering::Equal {
        short
    } else {
        let s = format!("{:.*e}", EXACT_DIGITS, magnitude);
        let (mantissa, exponent) = s.split_once('e').expect("internal: `e` in {:e} output");
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        format!("{mantissa}e{exponent}")
    };
    if v.is_sign_negative() {
        format!("-{text}")
    } else {
        text
    }
}

/// The shortest decimal text that parses to the double `m` (finite, >= 0) and denotes a
/// number strictly above `m` (`above`) or strictly below it, so that the parser encloses it
/// by `m` and its neighbour on that side. `None` when there is none (below 0).
pub(super) fn text_beside(m: f64, above: bool) -> Option<String> {
    if !m.is_finite() || m < 0.0 {
        return None;
    }
    if m == 0.0 {
        // 10^-400 is above 0 and rounds to it; nothing below 0 is >= 0.
        return above.then(|| "1e-400".to_string());
    }
    let s = format!("{:.*e}", EXACT_DIGITS, m);
    let (mantissa, exponent) = s.split_once('e')?;
    let exp: i64 = exponent.parse().ok()?;
    let digits: Vec<u8> = mantissa.bytes().filter(u8::is_ascii_digit).collect();
    let wanted = if above {
        Ordering::Less
    } else {
        Ordering::Greater
    };
    // m = int(digits[..n]) x 10^(exp - n + 1) + (the digits after n); the candidates with n
    // significant digits are the truncation moved one unit to the wanted side (or the
    // truncation itself when it is already below m).
    for n in 1..=digits.len() {
        let (head, rest) = digits.split_at(n);
        let exact = rest.iter().all(|&d| d == b'0');
        let candidate = match (above, exact) {
            (true, _) => step(head, 1),
            (false, false) => Some(head.to_vec()),
            (false, true) => step(head, -1),
        };
        let Some(candidate) = candidate else { continue };
        let text = decimal_text(&candidate, exp - n as i64 + 1);
        let parses = text
            .parse::<f64>()
            .is_ok_and(|v| v.to_bits() == m.to_bits());
        if parses && compare_to_literal(m, &text) == wanted {
            return Some(text);
        }
    }
    None
}

/// The digit string int(digits) + delta (delta = +-1), with a carry digit in front when
/// needed; `None` when the result would be 0.
fn step(digits: &[u8], delta: i8) -> Option<Vec<u8>> {
    let mut out = digits.to_vec();
    let mut i = out.len();
    loop {
        if i == 0 {
            // Carried out of the front (only when adding): 999 + 1 = 1000.
            out.insert(0, b'1');
            break;
        }
        i -= 1;
        match (delta > 0, out[i]) {
            (true, b'9') => out[i] = b'0',
            (false, b'0') => out[i] = b'9',
            (true, d) => {
                out[i] = d + 1;
                break;
            }
            (false, d) => {
                out[i] = d - 1;
                break;
            }
        }
    }
    let first = out.iter().position(|&d| d != b'0')?;
    Some(out[first..].to_vec())
}

/// int(digits) x 10^q as a literal of the grammar: plain when short, else `d.ddde-q`.
fn decimal_text(digits: &[u8], q: i64) -> String {
    let last = digits.iter().rposition(|&d| d != b'0').unwrap_or(0);
    let q = q + (digits.len() - 1 - last) as i64;
    let body = std::str::from_utf8(&digits[..=last]).unwrap_or("0");
    let len = body.len() as i64;
    if (0..=6).contains(&q) {
        return format!("{body}{}", "0".repeat(q as usize));
    }
    if q < 0 && -q <= 20 {
        let point = len + q;
        return if point > 0 {
            format!("{}.{}", &body[..point as usize], &body[point as usize..])
        } else {
            format!("0.{}{body}", "0".repeat((-point) as usize))
        };
    }
    // d.ddd x 10^(q + len - 1).
    let (first, tail) = body.split_at(1);
    let e = q + len - 1;
    if tail.is_empty() {
        format!("{first}e{e}")
    } else {
        format!("{first}.{tail}e{e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_literals_compare_equal() {
        for text in [
            "0",
            "0.5",
            "3",
            "0.375",
            "1e20",
            "2.5e-1",
            "00012.500",
            "0e999",
        ] {
            let v: f64 = text.parse().expect("valid");
            assert_eq!(compare_to_literal(v, text), Ordering::Equal, "{text}");
        }
    }

    #[test]
    fn inexact_literals_compare_by_side() {
        // 0.1 parses to 0.1000000000000000055511151231257827..., above 1/10.
        assert_eq!(compare_to_literal(0.1, "0.1"), Ordering::Greater);
        // 0.3 parses to 0.2999999999999999888977697537484345..., below 3/10.
        assert_eq!(compare_to_literal(0.3, "0.3"), Ordering::Less);
        // 1e23 parses to 99999999999999991611392, below 10^23.
        assert_eq!(compare_to_literal(1e23, "1e23"), Ordering::Less);
        // 1e-400 underflows to 0 < 10^-400.
        assert_eq!(compare_to_literal(0.0, "1e-400"), Ordering::Less);
    }

    #[test]
    fn exact_text_round_trips_exactly() {
        assert_eq!(exact_text(0.5), "0.5");
        assert_eq!(exact_text(-3.0), "-3");
        assert_eq!(
            exact_text(0.1),
            "1.000000000000000055511151231257827021181583404541015625e-1"
        );
        for v in [0.1, 1e300, 1.0 / 3.0, 5e-324, -2.5e-7] {
            let text = exact_text(v);
            let back: f64 = text.parse().expect("valid");
            assert_eq!(back, v);
            assert_eq!(
                compare_to_literal(v.abs(), text.trim_start_matches('-')),
                Ordering::Equal
            );
        }
    }
}
