//! Prose as both reports typeset it: a number stays on its line with its unit and a relation
//! with its operands (non-breaking spaces), and a number in scientific notation reads
//! 1.8×10⁻⁵, never `1.8e−5`. The HTML and the Typst escape functions apply both to every
//! context string they print, so no sentence of either report breaks "80 | s" or prints a
//! code-style exponent; code (the spec, the command, the coupling) is escaped without them.

use std::io::Write;

/// U+00A0: a space no line breaks at, in HTML and in Typst alike.
pub const NBSP: char = '\u{a0}';

/// Units a number may be followed by in report prose.
const UNITS: &[&str] = &["s", "m", "mm", "1/s", "m/s", "s⁻¹", "m/s²"];

/// What a count counts: a number stays on the line of the noun after it ("10 circles",
/// "20 vehicles").
const COUNTS: &[&str] = &["circles", "agents", "robots", "vehicles", "sizes"];

/// Relations and operators that stay on the line of both their operands.
const RELATIONS: &[&str] = &["=", "<", ">", "≤", "≥", "≈", "∈", "×", "−", "+", "←"];

/// Words a number that follows belongs to ("Fig. 2", "circle 10", "agent 0", "vehicle 3",
/// "distance 4").
const COUNTED: &[&str] = &[
    "Fig.",
    "Figs.",
    "Figure",
    "Table",
    "circle",
    "circles",
    "agent",
    "agents",
    "robot",
    "robots",
    "vehicle",
    "vehicles",
    "distance",
    "distances",
    "side",
    "sides",
];

fn is_number(word: &str) -> bool {
    let w = word.trim_start_matches(['(', '[', '−', '-']);
    w.starts_with(|c: char| c.is_ascii_digit()) || w.starts_with('∞')
}

/// The text with the spaces that must not break replaced by [`NBSP`]: between a number and
/// its unit or what it counts, on both sides of a relation, and between "Fig.", "circle"
/// and the like and the number after them.
pub fn bind(text: &str) -> String {
    let words: Vec<&str> = text.split(' ').collect();
    let mut out = String::with_capacity(text.len() + 8);
    for (k, w) in words.iter().enumerate() {
        if k > 0 {
            let prev = words[k - 1];
            let bare = w.trim_end_matches([',', '.', ';', ':', ')']);
            let glue = (is_number(prev) && (UNITS.contains(&bare) || COUNTS.contains(&bare)))
                || RELATIONS.contains(w)
                || RELATIONS.contains(&prev)
                || (COUNTED.contains(&prev) && is_number(w));
            out.push(if glue { NBSP } else { ' ' });
        }
        out.push_str(w);
    }
    out
}

/// A piece of prose: plain text; a number in scientific notation split into its mantissa
/// and its (signed) exponent; or a symbol with a subscript (`τ_max`, `x_i`, `v_l`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Piece<'a> {
    Text(&'a str),
    Power {
        mantissa: &'a str,
        exponent: &'a str,
    },
    /// `primes` counts the `'` that follow (a derivative: `x_i'`).
    Subscript {
        base: &'a str,
        sub: &'a str,
        primes: usize,
    },
}

/// Splits `text` at every number in scientific notation (`1.8e−5`, `6e23`, `−2.5e-3`: digits,
/// an optional fraction, `e`, an optional minus, ASCII or U+2212, and digits) and at every
/// one-letter symbol with a subscript (a letter, `_`, letters or digits), neither inside a
/// word.
pub fn pieces(text: &str) -> Vec<Piece<'_>> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut start = 0;
    let mut prev: Option<char> = None;
    let mut i = 0;
    while i < b.len() {
        let Some(c) = text[i..].chars().next() else {
            break;
        };
        let boundary = prev.is_none_or(|p| !(p.is_alphanumeric() || p == '.' || p == '_'));
        let found = if !boundary {
            None
        } else if c.is_ascii_digit() {
            scientific_at(b, i).map(|(e, end)| {
                (
                    Piece::Power {
                        mantissa: &text[i..e],
                        exponent: &text[e + 1..end],
                    },
                    end,
                )
            })
        } else if c.is_alphabetic() {
            subscript_at(text, i, c.len_utf8()).map(|end| {
                let primes = text[end..].bytes().take_while(|&b| b == b'\'').count();
                (
                    Piece::Subscript {
                        base: &text[i..i + c.len_utf8()],
                        sub: &text[i + c.len_utf8() + 1..end],
                        primes,
                    },
                    end + primes,
                )
            })
        } else {
            None
        };
        if let Some((piece, end)) = found {
            if start < i {
                out.push(Piece::Text(&text[start..i]));
            }
            out.push(piece);
            start = end;
            prev = text[..end].chars().next_back();
            i = end;
            continue;
        }
        prev = Some(c);
        i += c.len_utf8();
    }
    if start < text.len() {
        out.push(Piece::Text(&text[start..]));
    }
    out
}

/// At `i` (a letter of `len` bytes): the end of `letter _ [A-Za-z0-9]+` when no letter or
/// digit follows the base's subscript.
fn subscript_at(text: &str, i: usize, len: usize) -> Option<usize> {
    let b = text.as_bytes();
    let mut j = i + len;
    if j >= b.len() || b[j] != b'_' {
        return None;
    }
    j += 1;
    let s = j;
    while j < b.len() && b[j].is_ascii_alphanumeric() {
        j += 1;
    }
    let more = text[j..]
        .chars()
        .next()
        .is_some_and(|c| c.is_alphanumeric() || c == '_');
    (j > s && !more).then_some(j)
}

/// At `i` (a digit): the index of the `e` and the end of a number in scientific notation.
fn scientific_at(b: &[u8], i: usize) -> Option<(usize, usize)> {
    let digits = |mut j: usize| {
        let s = j;
        while j < b.len() && b[j].is_ascii_digit() {
            j += 1;
        }
        (j > s).then_some(j)
    };
    let mut j = digits(i)?;
    if j < b.len() && b[j] == b'.' {
        j = digits(j + 1)?;
    }
    if j >= b.len() || b[j] != b'e' {
        return None;
    }
    let e = j;
    j += 1;
    if b[j..].starts_with("−".as_bytes()) {
        j += "−".len();
    } else if j < b.len() && b[j] == b'-' {
        j += 1;
    }
    let end = digits(j)?;
    let inside_word = end < b.len()
        && (b[end].is_ascii_alphanumeric()
            || b[end] == b'.' && end + 1 < b.len() && b[end + 1].is_ascii_digit());
    (!inside_word).then_some((e, end))
}

/// How a markup language writes the pieces of prose.
pub trait Markup {
    /// Plain text, escaped.
    fn text(&self, text: &str, out: &mut dyn Write) -> std::io::Result<()>;
    /// mantissa × 10^exponent (the exponent with a typographic minus).
    fn power(&self, mantissa: &str, exponent: &str, out: &mut dyn Write) -> std::io::Result<()>;
    /// A one-letter symbol with a subscript and `primes` primes.
    fn subscript(
        &self,
        base: &str,
        sub: &str,
        primes: usize,
        out: &mut dyn Write,
    ) -> std::io::Result<()>;
}

/// `input` as prose in `markup`: [`bind`], then each of its [`pieces`].
pub fn write(input: &str, markup: &dyn Markup, out: &mut dyn Write) -> std::io::Result<()> {
    let bound = bind(input);
    for piece in pieces(&bound) {
        match piece {
            Piece::Text(t) => markup.text(t, out)?,
            Piece::Power { mantissa, exponent } => {
                markup.power(mantissa, &exponent.replace('-', "−"), out)?
            }
            Piece::Subscript { base, sub, primes } => markup.subscript(base, sub, primes, out)?,
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_their_units_and_relations_their_operands() {
        assert_eq!(
            bind("over the 80 s horizon (speed 0.04 m/s)."),
            "over the 80\u{a0}s horizon (speed 0.04\u{a0}m/s)."
        );
        assert_eq!(
            bind("with σ̄ = 0.44286 > σ̲ = 0.22106 ≥ 0"),
            "with σ̄\u{a0}=\u{a0}0.44286\u{a0}>\u{a0}σ̲\u{a0}=\u{a0}0.22106\u{a0}≥\u{a0}0"
        );
        assert_eq!(bind("Compare Fig. 2 of"), "Compare Fig.\u{a0}2 of");
        assert_eq!(bind("1 to 20 vehicles:"), "1 to 20\u{a0}vehicles:");
        // A unit word without a number before it is prose.
        assert_eq!(bind("the s axis"), "the s axis");
        assert_eq!(bind("below 3.8e−9 m at"), "below 3.8e−9\u{a0}m at");
    }

    #[test]
    fn symbols_with_subscripts_are_split() {
        assert_eq!(
            pieces("on [−τ_max, 0], v_l = (1, 0) and x_i'"),
            vec![
                Piece::Text("on [−"),
                Piece::Subscript {
                    base: "τ",
                    sub: "max",
                    primes: 0
                },
                Piece::Text(", 0], "),
                Piece::Subscript {
                    base: "v",
                    sub: "l",
                    primes: 0
                },
                Piece::Text(" = (1, 0) and "),
                Piece::Subscript {
                    base: "x",
                    sub: "i",
                    primes: 1
                },
            ]
        );
    }

    #[test]
    fn scientific_numbers_split_into_mantissa_and_exponent() {
        assert_eq!(
            pieces("gap 1.8e−5 (absolute), 6e23 and 2.5e-3."),
            vec![
                Piece::Text("gap "),
                Piece::Power {
                    mantissa: "1.8",
                    exponent: "−5"
                },
                Piece::Text(" (absolute), "),
                Piece::Power {
                    mantissa: "6",
                    exponent: "23"
                },
                Piece::Text(" and "),
                Piece::Power {
                    mantissa: "2.5",
                    exponent: "-3"
                },
                Piece::Text("."),
            ]
        );
        // Not numbers: inside words, a version, a bare e.
        for text in [
            "run2e5",
            "1.2e5x",
            "version 0.15.1",
            "e-5",
            "3e",
            "1.2.3e4",
            "my_formation",
            "a_",
            "seed_2.toml",
        ] {
            assert!(
                pieces(text).iter().all(|p| matches!(p, Piece::Text(_))),
                "{text}: {:?}",
                pieces(text)
            );
        }
    }
}
