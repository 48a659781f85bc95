//! The weight matrix: the file read in blocks, each block's lines scanned in parallel, the
//! runs of lines put back together in file order.
//!
//! A file is read in blocks of [`BLOCK`] bytes into one reused buffer, so a 200 MB file costs
//! no 200 MB allocation (whose page faults took longer than the scan). A block is cut after
//! its last `\n` (the partial line moves to the next block) and into runs of about [`CHUNK`]
//! bytes of whole lines, scanned by rayon; the runs come back in file order, so the result
//! does not depend on the number of threads.

use std::io::Read;

use rayon::prelude::*;

use super::scan::{scan_rows, LineProblem, Run};
use super::{CsvError, CsvMatrix, Entry, FieldProblem, Layout};

/// Bytes read from the file at a time.
const BLOCK: usize = 16 << 20;

/// Lines per parallel task are cut at about this many bytes.
const CHUNK: usize = 1 << 20;

/// The runs of a matrix's rows scanned so far.
pub(super) struct Rows {
    layout: Layout,
    expected: usize,
    runs: Vec<Run>,
}

impl Rows {
    pub(super) fn new(layout: Layout, expected: usize) -> Rows {
        Rows {
            layout,
            expected,
            runs: Vec::new(),
        }
    }

    /// Scans the next whole lines of rows.
    pub(super) fn scan(&mut self, lines: &[u8]) {
        let (sep, comma, expected) = (self.layout.sep, self.layout.decimal_comma(), self.expected);
        let runs: Vec<Run> = chunks(lines, CHUNK)
            .par_iter()
            .map(|c| scan_rows(c, sep, comma, expected))
            .collect();
        self.runs.extend(runs);
    }

    /// The matrix, or the first problem in file order.
    pub(super) fn finish(self, shown: &str) -> Result<CsvMatrix, CsvError> {
        let Rows {
            layout, expected, ..
        } = self;
        let file = || shown.to_string();
        let line = |row: usize| layout.first_line() + row;
        let mut entries = Vec::new();
        // The first problem, with its 0-based row of numbers.
        let mut problem: Option<(usize, CsvError)> = None;
        // The first of the blank lines that end the runs so far.
        let mut blank_from: Option<usize> = None;
        let mut rows = 0;
        for run in &self.runs {
            let all_blank = run.trailing_blank == run.lines;
            if problem.is_none() {
                problem = match blank_from {
                    Some(first) if !all_blank => Some((
                        first,
                        CsvError::EmptyRow {
                            file: file(),
                            row: line(first),
                        },
                    )),
                    _ => first_problem(run, rows, &mut entries, shown, &line, expected),
                };
            }
            if !all_blank {
                blank_from = None;
            }
            if run.trailing_blank > 0 && blank_from.is_none() {
                blank_from = Some(rows + run.lines - run.trailing_blank);
            }
            rows += run.lines;
        }
        // Blank lines at the end are no rows.
        let rows = blank_from.unwrap_or(rows);
        let row_count = || CsvError::RowCount {
            file: file(),
            found: rows,
            agents: expected,
            header: layout.header,
        };
        match problem {
            // A problem in a row past the last agent's is that there are too many rows.
            Some((row, _)) if row >= expected => Err(row_count()),
            Some((_, error)) => Err(error),
            None if rows != expected => Err(row_count()),
            None => Ok(CsvMatrix {
                size: expected,
                entries,
            }),
        }
    }
}

/// Moves `run`'s entries (its first line is row `rows`) into `entries` up to its first
/// problem: a diagonal entry, or the problem the scan found.
fn first_problem(
    run: &Run,
    rows: usize,
    entries: &mut Vec<Entry>,
    shown: &str,
    line: &dyn Fn(usize) -> usize,
    expected: usize,
) -> Option<(usize, CsvError)> {
    let file = || shown.to_string();
    for f in &run.entries {
        let row = rows + f.line;
        if row == f.col {
            let error = CsvError::Field {
                file: file(),
                row: line(row),
                column: f.col + 1,
                problem: FieldProblem::Diagonal { agent: row },
            };
            return Some((row, error));
        }
        entries.push(Entry {
            row,
            col: f.col,
            value: f.value,
            enclosure: f.enclosure,
        });
    }
    let (l, p) = run.problem.as_ref()?;
    let row = rows + l;
    let error = match p {
        LineProblem::Field { col, problem } => CsvError::Field {
            file: file(),
            row: line(row),
            column: col + 1,
            problem: problem.clone(),
        },
        &LineProblem::Length {
            found,
            trailing_separator,
        } => CsvError::MatrixRow {
            file: file(),
            row: line(row),
            found,
            agents: expected,
            trailing_separator,
        },
        LineProblem::Empty => CsvError::EmptyRow {
            file: file(),
            row: line(row),
        },
    };
    Some((row, error))
}

/// Reads `file` in blocks of [`BLOCK`] bytes; `shown` names it in messages.
pub(super) fn stream(file: impl Read, shown: &str, expected: usize) -> Result<CsvMatrix, CsvError> {
    stream_blocks(file, shown, expected, BLOCK)
}

fn stream_blocks(
    mut file: impl Read,
    shown: &str,
    expected: usize,
    block: usize,
) -> Result<CsvMatrix, CsvError> {
    let io = |source: std::io::Error| CsvError::Io {
        file: shown.to_string(),
        source,
    };
    let mut buf: Vec<u8> = Vec::with_capacity(block);
    let mut rows: Option<Rows> = None;
    loop {
        let read = (&mut file)
            .take(block as u64)
            .read_to_end(&mut buf)
            .map_err(io)?;
        if read == 0 {
            break;
        }
        let rows = match &mut rows {
            Some(rows) => rows,
            // The layout waits for the whole first line.
            None if !buf.contains(&b'\n') => continue,
            None => rows.insert(start(&mut buf, expected)),
        };
        if let Some(last) = buf.iter().rposition(|&b| b == b'\n') {
            rows.scan(&buf[..=last]);
            buf.drain(..=last);
        }
    }
    // The file's last line when it has no `\n`, or the whole file when no line has one.
    let mut rows = rows.unwrap_or_else(|| start(&mut buf, expected));
    rows.scan(&buf);
    rows.finish(shown)
}

/// The layout from the first line at the start of `buf`, and `buf` without the byte order
/// mark and header.
fn start(buf: &mut Vec<u8>, expected: usize) -> Rows {
    let bom = buf.len() - super::strip_bom(buf).len();
    buf.drain(..bom);
    let (first, rest) = super::first_line(buf);
    let layout = Layout::detect(first);
    if layout.header {
        let header = buf.len() - rest.len();
        buf.drain(..header);
    }
    Rows::new(layout, expected)
}

/// `bytes` cut into runs of whole lines of about `size` bytes each (the last may be shorter).
fn chunks(bytes: &[u8], size: usize) -> Vec<&[u8]> {
    let mut out = Vec::with_capacity(bytes.len() / size + 1);
    let mut start = 0;
    while start < bytes.len() {
        let cut = (start + size).min(bytes.len());
        let end = bytes[cut..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(bytes.len(), |k| cut + k + 1);
        out.push(&bytes[start..end]);
        start = end;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use proptest::test_runner::{Config, RngSeed, TestRunner};

    fn outcome(r: Result<CsvMatrix, CsvError>) -> Result<CsvMatrix, String> {
        r.map_err(|e| e.to_string())
    }

    #[test]
    fn reading_in_blocks_of_any_size_gives_what_reading_at_once_gives() {
        let config = Config {
            cases: 1000,
            rng_seed: RngSeed::Fixed(0x5ca1_ec27_c5f0),
            failure_persistence: None,
            ..Config::default()
        };
        let alphabet: Vec<u8> = b"0001.5,,;\n\n\r eV\xef\xbb\xbf".to_vec();
        let text = prop::collection::vec(prop::sample::select(alphabet), 0..60);
        let samples = [
            &b"Var1,Var2\r\n0,1.5\r\n2,0\r\n\r\n"[..],
            b"\xef\xbb\xbf0;0,5\n0,25;0",
            b"0,1\n\n1,0\n",
        ];
        let strategy = (
            prop_oneof![
                text,
                prop::sample::select(samples.map(<[u8]>::to_vec).to_vec())
            ],
            1usize..12,
            1usize..4,
        );
        TestRunner::new(config)
            .run(&strategy, |(bytes, block, n)| {
                let at_once = outcome(super::super::parse_matrix(&bytes, "w.csv", n));
                let blocks = outcome(stream_blocks(&bytes[..], "w.csv", n, block));
                prop_assert_eq!(
                    at_once,
                    blocks,
                    "{:?} in blocks of {}",
                    String::from_utf8_lossy(&bytes),
                    block
                );
                Ok(())
            })
            .expect("same result");
    }
}
