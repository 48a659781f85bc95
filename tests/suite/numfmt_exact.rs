//! Safe-side decimals against exact rational arithmetic: the printed decimal of an upper bound
//! is >= the double, of a lower bound <=, compared as exact rationals (the printed string is
//! parsed digit by digit, never through f64), and within one unit of the last printed digit.

use crate::util::proptest_config;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use proptest::prelude::*;
use scalecert::numfmt::{format, Rounding};

fn rat(x: f64) -> BigRational {
    BigRational::from_float(x).expect("finite double")
}

fn pow10(k: i32) -> BigRational {
    let p = BigRational::from_integer(BigInt::from(10).pow(k.unsigned_abs()));
    if k >= 0 {
        p
    } else {
        BigRational::one() / p
    }
}

/// The exact value of a printed decimal `-d.ddde-E` / `ddd.ddd`, and its count of significant
/// digits (leading zeros excluded).
fn exact(text: &str) -> (BigRational, usize) {
    let (neg, body) = match text.strip_prefix('-') {
        Some(b) => (true, b),
        None => (false, text),
    };
    let (mant, e) = match body.split_once('e') {
        Some((m, e)) => (m, e.parse::<i32>().expect("integer exponent")),
        None => (body, 0),
    };
    let decimals = mant.split_once('.').map_or(0, |(_, f)| f.len()) as i32;
    let digits: String = mant.chars().filter(|c| *c != '.').collect();
    assert!(
        digits.chars().all(|c| c.is_ascii_digit()) && !digits.is_empty(),
        "{text}"
    );
    // Trailing zeros of an integer part are place holders, not significant digits.
    let significant = digits.trim_start_matches('0').trim_end_matches('0').len();
    let n: BigInt = digits.parse().expect("digits");
    let v = BigRational::from_integer(n) * pow10(e - decimals);
    (if neg { -v } else { v }, significant)
}

fn double() -> impl Strategy<Value = f64> {
    let magnitude = prop_oneof![
        (1u64..0x7ff0_0000_0000_0000).prop_map(f64::from_bits),
        (1u64..0x0010_0000_0000_0000).prop_map(f64::from_bits),
        (0u64..4096).prop_map(|k| f64::from_bits(f64::MAX.to_bits() - k)),
        // Short decimals, whose nearest double is just above or below the decimal.
        (1u32..100_000, -12i32..12).prop_map(|(m, e)| f64::from(m) * 10f64.powi(e)),
    ];
    (any::<bool>(), magnitude).prop_map(|(s, m)| if s { -m } else { m })
}

proptest! {
    #![proptest_config(proptest_config(4000))]

    #[test]
    fn printed_bounds_are_on_the_safe_side_and_one_digit_tight(x in double(), digits in 1usize..=20) {
        let xr = rat(x);
        // One unit of the last digit is at most |x| 10^(1 - digits).
        let unit = xr.abs() * pow10(1 - digits as i32);
        for dir in [Rounding::Down, Rounding::Up, Rounding::Nearest] {
            let text = format(x, digits, dir);
            let (v, significant) = exact(&text);
            prop_assert!(significant <= digits, "{x:e} {dir:?} {digits}: {text} has too many digits");
            let err = (&v - &xr).abs();
            match dir {
                Rounding::Down => prop_assert!(v <= xr, "{x:e} Down: {text} is above the double"),
                Rounding::Up => prop_assert!(v >= xr, "{x:e} Up: {text} is below the double"),
                Rounding::Nearest => {
                    let half = &unit / BigRational::from_integer(BigInt::from(2));
                    prop_assert!(err <= half, "{x:e} Nearest: {text} is not the nearest");
                }
            }
            prop_assert!(err < unit, "{x:e} {dir:?} {digits}: {text} is more than one digit off");
            // An exact decimal is printed as itself in every direction.
            if err.is_zero() {
                prop_assert!(v == xr);
            }
        }
    }

}

/// The report's certificate bounds (five fixed decimals): a lower bound prints a decimal
/// <= the double, an upper bound one >= it; in fixed notation (the values a report meets,
/// counted: about a tenth of the cases, from the short decimals of [`double`]) with exactly five
/// decimals and within one unit of the last printed digit.
#[cfg(feature = "report")]
#[test]
fn the_report_bounds_round_to_their_safe_side() {
    use scalecert::report::numbers::{Quantity, DECIMALS};
    crate::util::check_cases(
        "the_report_bounds_round_to_their_safe_side",
        4000,
        &[("safe side", 4000), ("five fixed decimals", 300)],
        double(),
        |tally, x| {
            let (lo, hi) = (Quantity::Lower.ascii(x), Quantity::Upper.ascii(x));
            let ((l, _), (h, _)) = (exact(&lo), exact(&hi));
            prop_assert!(l <= rat(x) && rat(x) <= h, "{x:e}: {lo} .. {hi}");
            tally.checked("safe side");
            let fixed = !lo.contains('e') && !hi.contains('e');
            if fixed {
                for t in [&lo, &hi] {
                    prop_assert_eq!(
                        t.split_once('.').map_or(0, |(_, f)| f.len()),
                        DECIMALS,
                        "{}",
                        t
                    );
                }
                prop_assert!(&h - &l <= pow10(-(DECIMALS as i32)), "{x:e}: {lo} .. {hi}");
            }
            tally.record("five fixed decimals", fixed);
            Ok(())
        },
    );
}

/// The case: an upper bound of the double 0.1 printed with 7 digits.
#[test]
fn upper_bound_of_one_tenth_is_not_printed_as_one_tenth() {
    let text = format(0.1, 7, Rounding::Up);
    let (v, _) = exact(&text);
    assert!(v >= rat(0.1), "{text} is below the double 0.1");
    assert_ne!(text, "0.1");
}

/// Long numbers print compactly: a value near f64::MAX is a handful of characters, not the
/// 309-digit integer `{}` prints.
#[test]
fn huge_values_print_in_scientific_notation() {
    assert_eq!(format(1.0e300, 10, Rounding::Up), "1.000000001e300");
    assert_eq!(format(1.0e300, 10, Rounding::Down), "1e300");
    assert!(format(f64::MAX, 10, Rounding::Up).len() <= 16);
}

proptest! {
    #![proptest_config(proptest_config(4000))]

    /// The bound (5)'s enclosure of a spec number holds the decimal as written, compared as
    /// exact rationals: mantissas of up to 17 digits and exponents across the whole range,
    /// underflow to 0 included.
    #[test]
    fn written_holds_the_decimal_it_was_read_from(
        mantissa in 1u64..=99_999_999_999_999_999,
        exponent in -420i32..=290,
        negative: bool,
    ) {
        let text = format!("{}{mantissa}e{exponent}", if negative { "-" } else { "" });
        let v: f64 = text.parse().expect("a decimal");
        prop_assume!(v.is_finite());
        let (decimal, _) = exact(&text);
        let e = scalecert::sim::eq5::written(v);
        prop_assert!(rat(e.lo()) <= decimal && decimal <= rat(e.hi()), "{text}: {e:?}");
    }
}
