//! Weight matrices and parameter columns in CSV files (DESIGN.md, "General networks: spec
//! version 2 additions"): `weights = { csv = "w.csv" }` and `parameters = { u = { csv =
//! "u.csv" } }`.
//!
//! The formats are documented on [`read_matrix`] and [`read_column`]. [`parse_matrix`] and
//! [`parse_column`] take the file's bytes and do no I/O; `read_*` open the file themselves
//! because a matrix file is read in blocks (a 200 MB file never sits in memory whole).

mod matrix;
mod scan;

use std::path::Path;

use crate::interval::Interval;
use scan::{is_non_finite, parse_field, trim};

/// A weight matrix as read: the nonzero entries only, sorted by row then column.
#[derive(Clone, Debug, PartialEq)]
pub struct CsvMatrix {
    /// N, the number of rows and of columns.
    pub size: usize,
    pub entries: Vec<Entry>,
}

/// A nonzero entry w_ij of a weight matrix: agent `row` hears agent `col` (both 0-based).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Entry {
    pub row: usize,
    pub col: usize,
    /// The correctly rounded double of the decimal in the file.
    pub value: f64,
    /// The tightest interval of doubles holding the decimal as written.
    pub enclosure: Interval,
}

/// What is wrong with a CSV file. Rows and columns are 1-based, rows counted as lines of
/// the file (a header is row 1).
#[derive(Debug, thiserror::Error)]
pub enum CsvError {
    #[error("cannot read {file}: {source}")]
    Io {
        file: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{file}, row {row}, column {column}: {problem}")]
    Field {
        file: String,
        row: usize,
        column: usize,
        problem: FieldProblem,
    },
    #[error(
        "{file}, row {row} has {found} fields, the network has {agents} agents (one column per agent){}",
        if *trailing_separator { "; the line ends with a separator" } else { "" }
    )]
    MatrixRow {
        file: String,
        row: usize,
        found: usize,
        agents: usize,
        trailing_separator: bool,
    },
    #[error(
        "{file}, row {row} has {found} fields; a column has one number per row{}",
        if *decimal_comma { " (a decimal comma is read only in files separated by `;`: write 0.5 for 0,5)" } else { "" }
    )]
    ColumnRow {
        file: String,
        row: usize,
        found: usize,
        decimal_comma: bool,
    },
    #[error("{file}, row {row} is empty; empty lines may only end the file")]
    EmptyRow { file: String, row: usize },
    #[error("{}", row_count(file, *found, *agents, *header))]
    RowCount {
        file: String,
        /// Rows of numbers, a header not counted.
        found: usize,
        agents: usize,
        header: bool,
    },
    #[error("{file} has one row of {found} numbers, the network has {agents} agents")]
    RowVector {
        file: String,
        found: usize,
        agents: usize,
    },
}

/// What is wrong with one field.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FieldProblem {
    #[error("{0:?} is not a number; write a decimal such as 0.5, -3.25 or 1e-05")]
    NotANumber(String),
    #[error("the field is empty; write a number (0 if zero is meant)")]
    Empty,
    #[error("{0:?} is not allowed; every entry must be a finite number")]
    NotFinite(String),
    #[error("{0:?} is beyond the largest double (about 1.8e308)")]
    TooLarge(String),
    #[error("a weight on the diagonal (agent {agent} hearing itself) is not allowed; write 0")]
    Diagonal { agent: usize },
}

fn row_count(file: &str, found: usize, agents: usize, header: bool) -> String {
    if found == 0 && !header {
        format!("{file} is empty, the network has {agents} agents")
    } else {
        let besides = if header { " besides its header" } else { "" };
        format!("{file} has {found} rows{besides}, the network has {agents} agents")
    }
}

/// Reads the N x N weight matrix in the file `path` (`shown`: the path as the spec wrote it,
/// for messages), N = `expected`: its nonzero entries, sorted by row then column.
///
/// # Formats
/// - MATLAB's `writematrix(W, "w.csv")`: fields separated by `,`, one row per line, numbers
///   as MATLAB prints them (`15`, `0.5`, `-3.25`, `1e-05`, `1.5e+02`).
/// - The European spreadsheet export: fields separated by `;`, where a decimal comma (`0,5`)
///   may stand for the decimal point (`0.5` is read too). A file is `;`-separated when its
///   first line has a `;`, else `,`-separated; a decimal comma is read only in `;`-separated
///   files (`1,5` in a `,`-separated file is two fields, never silently 1.5).
/// - A number is `[+-] digits [. digits] [(e|E) [+-] digits]` (also `.5` and `5.`), with
///   spaces or tabs around it. `NaN`, `Inf` and numbers beyond the doubles are refused.
/// - Lines end with `\n` or `\r\n`; empty lines (or lines of spaces) are allowed at the end of
///   the file only. A UTF-8 byte order mark (spreadsheets write one) is skipped.
/// - Header: the first line is a header and skipped when every field of it starts with a
///   letter, `_` or `"` and none spells `NaN` or `Inf` (writetable's `Var1,Var2,...`, or
///   names `x1,x2,...`). Rows are numbered as lines of the file, so with a header the first
///   number is in row 2, as a spreadsheet shows it.
///
/// A matrix has `expected` rows of `expected` fields; entry (row i, column j) is w_ij, agent
/// i hears agent j, 0 = no edge. A column has `expected` lines of one field, or one line of
/// `expected` fields (a row vector, as writematrix writes one).
///
/// # Numbers as written
/// Each number comes with its correctly rounded double and the enclosure of the decimal as
/// written: the point when the decimal is a double, else the double and its neighbour on the
/// decimal's side (`0.1` gives [pred(fl(0.1)), fl(0.1)]), as the spec's own literals
/// ([`Decimals`](super::Decimals)). A decimal that is not zero but underflows (`1e-400`) is
/// kept, with value 0 and enclosure [0, 5e-324].
///
/// # Errors
/// The file cannot be read, or [`parse_matrix`]'s errors: the first problem in file order,
/// naming the file as written, the 1-based row (line) and column (field), what was found and
/// what would be valid.
pub fn read_matrix(path: &Path, shown: &str, expected: usize) -> Result<CsvMatrix, CsvError> {
    let file = std::fs::File::open(path).map_err(|source| CsvError::Io {
        file: shown.to_string(),
        source,
    })?;
    matrix::stream(file, shown, expected)
}

/// Reads the column of N = `expected` numbers in the file `path` (`shown` as for
/// [`read_matrix`]), each as its double and the enclosure of its decimal; a zero is
/// `(0.0, [0, 0])` however written. The formats are [`read_matrix`]'s; the numbers are
/// `expected` lines of one field each, or one line of `expected` fields (a row vector, as
/// writematrix writes one).
///
/// # Errors
/// The file cannot be read, or [`parse_column`]'s errors.
pub fn read_column(
    path: &Path,
    shown: &str,
    expected: usize,
) -> Result<Vec<(f64, Interval)>, CsvError> {
    let bytes = read(path, shown)?;
    parse_column(&bytes, shown, expected)
}

fn read(path: &Path, shown: &str) -> Result<Vec<u8>, CsvError> {
    std::fs::read(path).map_err(|source| CsvError::Io {
        file: shown.to_string(),
        source,
    })
}

/// [`read_matrix`] of a file's contents (read_matrix reads the file in blocks). Rows are
/// scanned in parallel; the result does not depend on the number of threads.
///
/// # Errors
/// The first problem in file order: a field that is not a finite number, a nonzero diagonal
/// entry, a row without `expected` fields, an empty row, a number of rows other than
/// `expected`.
pub fn parse_matrix(bytes: &[u8], shown: &str, expected: usize) -> Result<CsvMatrix, CsvError> {
    let bytes = strip_bom(bytes);
    let (first, rest) = first_line(bytes);
    let layout = Layout::detect(first);
    let mut rows = matrix::Rows::new(layout, expected);
    rows.scan(if layout.header { rest } else { bytes });
    rows.finish(shown)
}

/// [`read_column`] of a file's contents.
///
/// # Errors
/// The first problem in file order: a field that is not a finite number, a line with more
/// than one field (unless the file is one row of `expected` fields), an empty row, a number
/// of rows other than `expected`.
pub fn parse_column(
    bytes: &[u8],
    shown: &str,
    expected: usize,
) -> Result<Vec<(f64, Interval)>, CsvError> {
    let bytes = strip_bom(bytes);
    let end = bytes
        .iter()
        .rposition(|b| !matches!(b, b' ' | b'\t' | b'\r' | b'\n'))
        .map_or(0, |e| e + 1);
    let (first, rest) = first_line(&bytes[..end]);
    let layout = Layout::detect(first);
    let body = if layout.header { rest } else { &bytes[..end] };
    let file = || shown.to_string();
    let lines: Vec<&[u8]> = if body.is_empty() {
        Vec::new()
    } else {
        body.split(|&b| b == b'\n').collect()
    };
    let fields = |line| split(line, layout.sep);
    let number = |raw: &[u8], row: usize, column: usize| {
        let value =
            parse_field(raw, layout.decimal_comma()).map_err(|problem| CsvError::Field {
                file: file(),
                row: layout.first_line() + row,
                column,
                problem,
            })?;
        Ok(value.unwrap_or((0.0, Interval::ZERO)))
    };
    // A row vector, as writematrix writes one.
    if let [line] = lines[..] {
        let row = fields(line);
        if row.len() > 1 {
            if row.len() != expected {
                return Err(CsvError::RowVector {
                    file: file(),
                    found: row.len(),
                    agents: expected,
                });
            }
            return row
                .iter()
                .enumerate()
                .map(|(k, f)| number(f, 0, k + 1))
                .collect();
        }
    }
    let mut values = Vec::new();
    for (row, line) in lines.iter().enumerate() {
        if row >= expected {
            break;
        }
        if trim(line).is_empty() {
            return Err(CsvError::EmptyRow {
                file: file(),
                row: layout.first_line() + row,
            });
        }
        let row_fields = fields(line);
        if let [field] = row_fields[..] {
            values.push(number(field, row, 1)?);
        } else {
            let digits = |f: &[u8]| {
                let f = trim(f);
                !f.is_empty() && f.iter().all(|b| b.is_ascii_digit() || *b == b'-')
            };
            return Err(CsvError::ColumnRow {
                file: file(),
                row: layout.first_line() + row,
                found: row_fields.len(),
                decimal_comma: layout.sep == b','
                    && row_fields.len() == 2
                    && row_fields.iter().all(|f| digits(f)),
            });
        }
    }
    if lines.len() != expected {
        return Err(CsvError::RowCount {
            file: file(),
            found: lines.len(),
            agents: expected,
            header: layout.header,
        });
    }
    Ok(values)
}

/// A file's separator and header, from its first line.
#[derive(Clone, Copy, Debug)]
struct Layout {
    sep: u8,
    header: bool,
}

impl Layout {
    fn detect(first: &[u8]) -> Layout {
        let sep = if first.contains(&b';') { b';' } else { b',' };
        let header = !trim(first).is_empty() && first.split(|&b| b == sep).all(is_name);
        Layout { sep, header }
    }

    /// The 1-based line of the first row of numbers.
    fn first_line(&self) -> usize {
        1 + usize::from(self.header)
    }

    fn decimal_comma(&self) -> bool {
        self.sep == b';'
    }
}

/// `bytes` without a UTF-8 byte order mark.
fn strip_bom(bytes: &[u8]) -> &[u8] {
    bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes)
}

/// The first line of `bytes` (without its `\n`) and the rest.
fn first_line(bytes: &[u8]) -> (&[u8], &[u8]) {
    match bytes.iter().position(|&b| b == b'\n') {
        Some(k) => (&bytes[..k], &bytes[k + 1..]),
        None => (bytes, &bytes[bytes.len()..]),
    }
}

/// A header field: starts with a letter, `_` or `"`, and is not `NaN` or `Inf`.
fn is_name(field: &[u8]) -> bool {
    let field = trim(field);
    let starts = field
        .first()
        .is_some_and(|&b| b.is_ascii_alphabetic() || b == b'_' || b == b'"');
    starts && !is_non_finite(field)
}

/// The fields of a line.
fn split(line: &[u8], sep: u8) -> Vec<&[u8]> {
    line.split(|&b| b == sep).collect()
}
