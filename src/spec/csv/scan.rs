//! The byte-level scanner of one field and of a run of matrix rows.
//!
//! A dense weight matrix is mostly `0` fields, so the matrix scanner skips them without
//! parsing: four `0<sep>` at once when the next eight bytes are exactly that, one at a time
//! otherwise. Every other field goes through [`parse_field`], which checks the decimal's
//! grammar itself (Rust's `f64` parse also takes `inf`, `NaN` and `infinity`), parses it
//! correctly rounded and encloses the decimal as written ([`float_enclosure`]).

use std::borrow::Cow;

use super::super::decimals::float_enclosure;
use super::FieldProblem;
use crate::interval::Interval;

/// A field's number: `None` when the decimal is zero (any spelling: `0`, `-0.0`, `0e5`),
/// else the correctly rounded double and the enclosure of the decimal as written.
pub(super) type Field = Option<(f64, Interval)>;

/// How many bytes of a field a message repeats.
const SHOWN: usize = 40;

/// Parses one field (`raw` untrimmed, without separator or line end). With `decimal_comma`
/// (files separated by `;`) a single `,` stands for the decimal point, unless the field also
/// has a `.`.
pub(super) fn parse_field(raw: &[u8], decimal_comma: bool) -> Result<Field, FieldProblem> {
    let text = trim(raw);
    if text == b"0" {
        return Ok(None);
    }
    if text.is_empty() {
        return Err(FieldProblem::Empty);
    }
    let text: Cow<'_, [u8]> = if decimal_comma && text.contains(&b',') && !text.contains(&b'.') {
        Cow::Owned(
            text.iter()
                .map(|&b| if b == b',' { b'.' } else { b })
                .collect(),
        )
    } else {
        Cow::Borrowed(text)
    };
    let Some(nonzero) = decimal_grammar(&text) else {
        return Err(if is_non_finite(&text) {
            FieldProblem::NotFinite(shown(raw))
        } else {
            FieldProblem::NotANumber(shown(raw))
        });
    };
    // The grammar admits ASCII only, and only what Rust's parse accepts.
    let Some(value) = std::str::from_utf8(&text)
        .ok()
        .and_then(|s| s.parse::<f64>().ok().map(|v| (s, v)))
    else {
        return Err(FieldProblem::NotANumber(shown(raw)));
    };
    let (literal, value) = value;
    if !value.is_finite() {
        return Err(FieldProblem::TooLarge(shown(raw)));
    }
    if !nonzero {
        return Ok(None);
    }
    Ok(Some((value, float_enclosure(value, literal))))
}

/// `[+-] (digits [. digits] | . digits) [(e|E) [+-] digits]`: `Some(nonzero)` when `text`
/// is such a decimal (`nonzero`: some mantissa digit is not 0), else `None`.
fn decimal_grammar(text: &[u8]) -> Option<bool> {
    let mut i = usize::from(matches!(text.first(), Some(b'+' | b'-')));
    let mut digits = 0;
    let mut nonzero = false;
    let mut mantissa_digits = |i: &mut usize| {
        while let Some(&d) = text.get(*i).filter(|d| d.is_ascii_digit()) {
            digits += 1;
            nonzero |= d != b'0';
            *i += 1;
        }
    };
    mantissa_digits(&mut i);
    if text.get(i) == Some(&b'.') {
        i += 1;
        mantissa_digits(&mut i);
    }
    if digits == 0 {
        return None;
    }
    if matches!(text.get(i), Some(b'e' | b'E')) {
        i += 1;
        i += usize::from(matches!(text.get(i), Some(b'+' | b'-')));
        let start = i;
        while text.get(i).is_some_and(u8::is_ascii_digit) {
            i += 1;
        }
        if i == start {
            return None;
        }
    }
    (i == text.len()).then_some(nonzero)
}

/// `NaN`, `Inf`, `Infinity` in any case and with a sign (MATLAB writes `NaN` and `-Inf`).
pub(super) fn is_non_finite(text: &[u8]) -> bool {
    let body = match text.first() {
        Some(b'+' | b'-') => &text[1..],
        _ => text,
    };
    ["nan", "inf", "infinity"]
        .iter()
        .any(|w| body.eq_ignore_ascii_case(w.as_bytes()))
}

/// Spaces, tabs and a carriage return (CRLF line ends) around a field.
pub(super) fn trim(raw: &[u8]) -> &[u8] {
    let blank = |b: &u8| matches!(b, b' ' | b'\t' | b'\r');
    let start = raw.iter().position(|b| !blank(b)).unwrap_or(raw.len());
    let end = raw.iter().rposition(|b| !blank(b)).map_or(start, |e| e + 1);
    &raw[start..end]
}

/// A field as a message repeats it: trimmed, lossily decoded, cut to [`SHOWN`] bytes.
pub(super) fn shown(raw: &[u8]) -> String {
    let text = trim(raw);
    let cut = &text[..text.len().min(SHOWN)];
    let mut s = String::from_utf8_lossy(cut).into_owned();
    if cut.len() < text.len() {
        s.push('…');
    }
    s
}

/// A nonzero entry of a run of rows, its row counted from the run's first line.
#[derive(Debug)]
pub(super) struct Found {
    pub line: usize,
    pub col: usize,
    pub value: f64,
    pub enclosure: Interval,
}

/// What is wrong with a line of a run of rows.
#[derive(Debug)]
pub(super) enum LineProblem {
    Field {
        col: usize,
        problem: FieldProblem,
    },
    Length {
        found: usize,
        trailing_separator: bool,
    },
    Empty,
}

/// A run of complete lines, scanned: its nonzero entries before its first problem, how many
/// lines it has (all of them, also past the problem), the problem with its line, and how many
/// of its last lines are blank (they are rows only if a line with numbers follows).
#[derive(Debug, Default)]
pub(super) struct Run {
    pub entries: Vec<Found>,
    pub lines: usize,
    pub problem: Option<(usize, LineProblem)>,
    pub trailing_blank: usize,
}

/// Scans `bytes` (whole lines, the last possibly without `\n`) as matrix rows of `expected`
/// fields separated by `sep`. Fields past the `expected`-th are counted, not parsed. A blank
/// line (spaces only) is a problem only when a line of numbers follows it in the run.
pub(super) fn scan_rows(bytes: &[u8], sep: u8, decimal_comma: bool, expected: usize) -> Run {
    let zeros4 = [b'0', sep, b'0', sep, b'0', sep, b'0', sep];
    let n = bytes.len();
    let mut run = Run::default();
    // The first line of the blank lines just scanned.
    let mut blank_from = None;
    let mut p = 0;
    while p < n {
        let line = run.lines;
        let mut col = 0;
        let problem = loop {
            if bytes.get(p..p + 8) == Some(&zeros4[..]) {
                p += 8;
                col += 4;
                continue;
            }
            if bytes.get(p) == Some(&b'0') && bytes.get(p + 1) == Some(&sep) {
                p += 2;
                col += 1;
                continue;
            }
            let start = p;
            while p < n && bytes[p] != sep && bytes[p] != b'\n' {
                p += 1;
            }
            let field = &bytes[start..p];
            let at_line_end = p == n || bytes[p] == b'\n';
            if col == 0 && at_line_end && trim(field).is_empty() {
                break Some(LineProblem::Empty);
            }
            if col < expected {
                match parse_field(field, decimal_comma) {
                    Ok(None) => {}
                    Ok(Some((value, enclosure))) => run.entries.push(Found {
                        line,
                        col,
                        value,
                        enclosure,
                    }),
                    Err(problem) => break Some(LineProblem::Field { col, problem }),
                }
            }
            col += 1;
            if at_line_end {
                break (col != expected).then(|| LineProblem::Length {
                    found: col,
                    trailing_separator: trim(field).is_empty(),
                });
            }
            p += 1;
        };
        // p is at the line's `\n` (or the end), unless a field problem stopped mid-line.
        p += memchr_newline(&bytes[p..]).map_or(n - p, |k| k + 1);
        run.lines += 1;
        let problem = match (problem, blank_from) {
            (Some(LineProblem::Empty), _) => {
                blank_from.get_or_insert(line);
                continue;
            }
            // Numbers after blank lines: the first blank line is the problem.
            (_, Some(first_blank)) => {
                let kept = run.entries.partition_point(|f| f.line < first_blank);
                run.entries.truncate(kept);
                (first_blank, LineProblem::Empty)
            }
            (Some(problem), None) => (line, problem),
            (None, None) => continue,
        };
        run.problem = Some(problem);
        let rest = &bytes[p..];
        run.lines += count_lines(rest);
        run.trailing_blank = trailing_blank_lines(rest);
        return run;
    }
    run.trailing_blank = blank_from.map_or(0, |first| run.lines - first);
    run
}

/// The offset of the first `\n` in `bytes`.
fn memchr_newline(bytes: &[u8]) -> Option<usize> {
    bytes.iter().position(|&b| b == b'\n')
}

/// The number of lines in `bytes`: its `\n`s, plus one for a last line without one.
fn count_lines(bytes: &[u8]) -> usize {
    let newlines = bytes.iter().filter(|&&b| b == b'\n').count();
    newlines + usize::from(bytes.last().is_some_and(|&b| b != b'\n'))
}

/// The number of blank lines (spaces only) that end `bytes` (whole lines).
fn trailing_blank_lines(bytes: &[u8]) -> usize {
    let blank = |b: &u8| matches!(b, b' ' | b'\t' | b'\r' | b'\n');
    match bytes.iter().rposition(|b| !blank(b)) {
        None => count_lines(bytes),
        Some(last) => {
            memchr_newline(&bytes[last..]).map_or(0, |k| count_lines(&bytes[last + k + 1..]))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grammar_is_the_decimals_only() {
        for (text, nonzero) in [
            ("15", true),
            ("-3.25", true),
            ("1e-05", true),
            ("+1.5E+02", true),
            (".5", true),
            ("5.", true),
            ("-0.000e7", false),
        ] {
            assert_eq!(decimal_grammar(text.as_bytes()), Some(nonzero), "{text}");
        }
        for text in [
            "", "-", ".", "e5", "1e", "1e+", "1.2.3", "inf", "NaN", "0x10", "1_000",
        ] {
            assert_eq!(decimal_grammar(text.as_bytes()), None, "{text}");
        }
    }

    #[test]
    fn runs_count_every_line_also_past_a_problem() {
        let run = scan_rows(b"0,1\n0,x\n1,0\n0,0\n \n\n", b',', false, 2);
        assert_eq!((run.lines, run.trailing_blank), (6, 2));
        assert_eq!(run.entries.len(), 1);
        assert!(matches!(
            run.problem,
            Some((1, LineProblem::Field { col: 1, .. }))
        ));
    }

    #[test]
    fn blank_lines_are_a_problem_only_before_numbers() {
        let run = scan_rows(b"0,1\n\r\n \n", b',', false, 2);
        assert!(run.problem.is_none());
        assert_eq!((run.lines, run.trailing_blank), (3, 2));
        let run = scan_rows(b"0,1\n\r\n \n1,0\n2,0", b',', false, 2);
        assert!(matches!(run.problem, Some((1, LineProblem::Empty))));
        assert_eq!((run.lines, run.entries.len()), (5, 1));
    }
}
