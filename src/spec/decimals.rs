//! The real numbers a spec writes, as opposed to the doubles they parse to.
//!
//! `delayed_gains = [0.3]` denotes 3/10, which lies strictly between two doubles; the
//! certifier must certify that system, not the one with fl(0.3). Every number the reader
//! takes is compared exactly with the decimal text it came from (the TOML literal in the file
//! or in a `--set` override), and each one that is not a double is kept here as the tightest
//! interval of doubles holding it. The rigorous computations take their inputs through
//! [`Decimals::enclose`]; floating-point estimates and the simulation use the doubles.

use std::cmp::Ordering;
use std::collections::BTreeMap;

use crate::interval::Interval;

/// Enclosures of the spec's inexact numbers, keyed by field path (`protocol.delayed_gains[1]`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Decimals(BTreeMap<String, Interval>);

impl Decimals {
    /// An interval holding `value` and the number the spec wrote for `field`: the field's
    /// enclosure when it holds `value`, else the point `value` (a spec whose field was later
    /// set to another double, e.g. by `design`, means that double exactly).
    pub fn enclose(&self, field: &str, value: f64) -> Interval {
        self.0
            .get(field)
            .filter(|e| e.contains(value))
            .copied()
            .unwrap_or_else(|| Interval::point(value))
    }

    /// [`Decimals::enclose`] of each entry of the vector `field`.
    pub fn enclose_all(&self, field: &str, values: &[f64]) -> Vec<Interval> {
        values
            .iter()
            .enumerate()
            .map(|(k, &v)| self.enclose(&format!("{field}[{k}]"), v))
            .collect()
    }

    /// The smallest double >= the number written for `field` (`value` its parse).
    pub fn upper(&self, field: &str, value: f64) -> f64 {
        self.enclose(field, value).hi()
    }

    /// Fields whose number is not a double, with their enclosures, in field order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, Interval)> {
        self.0.iter().map(|(k, v)| (k.as_str(), *v))
    }

    pub(super) fn record(&mut self, field: &str, enclosure: Interval) {
        if !enclosure.is_point() {
            self.0.insert(field.to_string(), enclosure);
        }
    }

    /// Forgets the enclosure of `field`.
    pub(super) fn remove(&mut self, field: &str) {
        self.0.remove(field);
    }

    /// Forgets the enclosures of every field whose path starts with `prefix`.
    pub(super) fn remove_prefix(&mut self, prefix: &str) {
        self.0.retain(|k, _| !k.starts_with(prefix));
    }
}

/// The tightest interval of doubles holding the number a TOML float literal denotes;
/// `value` is the literal's correctly rounded parse (finite).
pub(super) fn float_enclosure(value: f64, literal: &str) -> Interval {
    let text: String = literal.chars().filter(|&c| c != '_').collect();
    let (negative, body) = match text.as_bytes().first() {
        Some(b'-') => (true, &text[1..]),
        Some(b'+') => (false, &text[1..]),
        _ => (false, text.as_str()),
    };
    let magnitude = value.abs();
    // How |value| compares with the exact decimal |literal|.
    let bracket = match crate::expr::compare_to_literal(magnitude, body) {
        Ordering::Equal => Interval::point(magnitude),
        Ordering::Less => Interval::new(magnitude, magnitude.next_up()),
        Ordering::Greater => Interval::new(magnitude.next_down().max(0.0), magnitude),
    };
    if negative {
        -bracket
    } else {
        bracket
    }
}

/// The tightest interval of doubles holding an integer: exact below 2^53, from there on the
/// round-to-nearest cast and its two neighbours.
pub(super) fn int_enclosure(i: i128) -> Interval {
    let v = i as f64;
    if v.abs() < 9_007_199_254_740_992.0 {
        Interval::point(v)
    } else {
        Interval::new(v.next_down(), v.next_up())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_that_are_not_doubles_are_bracketed_on_their_side() {
        // 0.3 = fl(0.3) + 1.1e-17: the decimal lies above its double; 0.1 lies below.
        let e = float_enclosure(0.3, "0.3");
        assert_eq!((e.lo(), e.hi()), (0.3, 0.3_f64.next_up()));
        let e = float_enclosure(0.1, "0.1");
        assert_eq!((e.lo(), e.hi()), (0.1_f64.next_down(), 0.1));
        let e = float_enclosure(-0.3, "-0.3");
        assert_eq!((e.lo(), e.hi()), (-(0.3_f64.next_up()), -0.3));
        let e = float_enclosure(1000.5, "1_000.5");
        assert!(e.is_point());
        assert!(float_enclosure(0.5, "+5e-1").is_point());
    }

    #[test]
    fn integers_beyond_two_to_the_53_are_enclosed() {
        assert!(int_enclosure(3).is_point());
        let big = (1_i128 << 53) + 1;
        let e = int_enclosure(big);
        assert!(!e.is_point());
        assert!(e.lo() <= 9_007_199_254_740_992.0 && e.hi() >= 9_007_199_254_740_994.0);
    }

    #[test]
    fn enclose_falls_back_to_the_point_when_the_field_was_changed() {
        let mut d = Decimals::default();
        d.record("protocol.delayed_gains[0]", float_enclosure(0.3, "0.3"));
        let e = d.enclose("protocol.delayed_gains[0]", 0.3);
        assert!(!e.is_point() && e.contains(0.3));
        assert!(d.enclose("protocol.delayed_gains[0]", 0.6).is_point());
        assert!(d.enclose("protocol.leader_gains[0]", 0.3).is_point());
        assert_eq!(d.enclose_all("protocol.delayed_gains", &[0.3, 0.5])[0], e);
    }
}
