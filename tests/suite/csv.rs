//! Weight matrices and parameter columns read from CSV (`spec::read_matrix`,
//! `spec::read_column`): MATLAB's and the European spreadsheet formats, the decimals enclosed
//! as written (checked against exact rationals), every error with its row and column, and no
//! panic on any bytes.

use crate::util::proptest_config;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Zero};
use proptest::prelude::*;
use proptest::test_runner::TestRunner;
use scalecert::interval::Interval;
use scalecert::spec::{self, CsvMatrix, Entry};

/// The exact value of a decimal as this reader takes it (`-1.5e+02`, `.5`, `0,25`).
fn exact_decimal(text: &str) -> BigRational {
    let text = text.trim().replace(',', ".");
    let (neg, body) = match text.as_bytes()[0] {
        b'-' => (true, &text[1..]),
        b'+' => (false, &text[1..]),
        _ => (false, &text[..]),
    };
    let (mant, e) = match body.split_once(['e', 'E']) {
        Some((m, e)) => (m, e.parse::<i32>().expect("exponent")),
        None => (body, 0),
    };
    let decimals = mant.split_once('.').map_or(0, |(_, f)| f.len()) as i32;
    let digits: String = mant.chars().filter(|c| *c != '.').collect();
    let n: BigInt = digits.parse().expect("digits");
    let k = e - decimals;
    let p = BigRational::from_integer(BigInt::from(10).pow(k.unsigned_abs()));
    let scale = if k >= 0 { p } else { BigRational::one() / p };
    let v = BigRational::from_integer(n) * scale;
    if neg {
        -v
    } else {
        v
    }
}

fn rat(x: f64) -> BigRational {
    BigRational::from_float(x).expect("finite double")
}

/// `e` is the tightest interval of doubles holding `exact`, with `value` (the round to
/// nearest) an endpoint: the point when `exact` is a double, else `value` and its neighbour.
fn is_tight_enclosure(e: Interval, value: f64, exact: &BigRational) -> bool {
    let (lo, hi) = (e.lo(), e.hi());
    let holds = rat(lo) <= *exact && *exact <= rat(hi);
    let tight = if rat(value) == *exact {
        e.is_point()
    } else {
        (lo == value && hi == value.next_up()) || (hi == value && lo == value.next_down())
    };
    holds && tight
}

fn matrix(text: &str, n: usize) -> Result<CsvMatrix, String> {
    spec::parse_matrix(text.as_bytes(), "w.csv", n).map_err(|e| e.to_string())
}

fn column(text: &str, n: usize) -> Result<Vec<f64>, String> {
    spec::parse_column(text.as_bytes(), "u.csv", n)
        .map(|v| v.into_iter().map(|(x, _)| x).collect())
        .map_err(|e| e.to_string())
}

/// (row, col, value) of each entry.
fn triples(m: &CsvMatrix) -> Vec<(usize, usize, f64)> {
    m.entries.iter().map(|e| (e.row, e.col, e.value)).collect()
}

#[test]
fn matlab_writematrix_output_is_read_with_its_nonzeros_in_order() {
    // writematrix([0 0.5 1e-5; 15 0 -3.25; 150 2 0]) writes these lines.
    let m = matrix("0,0.5,1e-05\n15,0,-3.25\n1.5e+02,2,0\n", 3).expect("reads");
    assert_eq!(m.size, 3);
    assert_eq!(
        triples(&m),
        [
            (0, 1, 0.5),
            (0, 2, 1e-5),
            (1, 0, 15.0),
            (1, 2, -3.25),
            (2, 0, 150.0),
            (2, 1, 2.0)
        ]
    );
}

#[test]
fn semicolons_with_decimal_commas_or_points_are_read() {
    let m = matrix("0;0,5;1\n0,25 ; 0 ; 2.5\n-1,5e-1;3;0\n", 3).expect("reads");
    assert_eq!(
        triples(&m),
        [
            (0, 1, 0.5),
            (0, 2, 1.0),
            (1, 0, 0.25),
            (1, 2, 2.5),
            (2, 0, -0.15),
            (2, 1, 3.0)
        ]
    );
}

#[test]
fn line_ends_crlf_trailing_newline_or_none_and_empty_trailing_lines_read_alike() {
    let expected = [(0, 1, 2.0), (1, 0, 0.5)];
    for text in [
        "0,2\n0.5,0",
        "0,2\n0.5,0\n",
        "0,2\r\n0.5,0\r\n",
        "0,2\r\n0.5,0",
        "0,2\n0.5,0\n\n",
        "0,2\n0.5,0\n  \n\r\n",
        " 0 , 2 \n\t0.5,0 \n",
        "\u{feff}0,2\n0.5,0\n",
    ] {
        let m = matrix(text, 2).unwrap_or_else(|e| panic!("{text:?}: {e}"));
        assert_eq!(triples(&m), expected, "{text:?}");
    }
}

#[test]
fn a_header_of_names_is_skipped_and_rows_keep_their_line_numbers() {
    let m = matrix("Var1,Var2\n0,2\n0.5,0\n", 2).expect("reads");
    assert_eq!(triples(&m), [(0, 1, 2.0), (1, 0, 0.5)]);
    // The header is row 1, as a spreadsheet shows it.
    assert_eq!(
        matrix("Var1,Var2\n0,2\n0.5,x\n", 2).unwrap_err(),
        "w.csv, row 3, column 2: \"x\" is not a number; write a decimal such as 0.5, -3.25 or 1e-05"
    );
    assert_eq!(
        matrix("Var1,Var2\n0,2\n", 2).unwrap_err(),
        "w.csv has 1 rows besides its header, the network has 2 agents"
    );
    // NaN and Inf are numbers gone wrong, not names.
    assert_eq!(
        matrix("NaN,Inf\n0,0\n", 2).unwrap_err(),
        "w.csv, row 1, column 1: \"NaN\" is not allowed; every entry must be a finite number"
    );
}

#[test]
fn every_zero_spelling_is_no_edge_and_an_underflowing_decimal_is_kept() {
    let m = matrix("0,-0,0.000\n0e5,0,+0.0\n-.0,1e-400,0\n", 3).expect("reads");
    // 1e-400 is not zero: the enclosure [0, 5e-324] holds it, the double is 0.
    assert_eq!(m.entries.len(), 1);
    let e = m.entries[0];
    assert_eq!((e.row, e.col, e.value), (2, 1, 0.0));
    assert_eq!((e.enclosure.lo(), e.enclosure.hi()), (0.0, 5e-324));
}

#[test]
fn the_enclosure_of_one_tenth_contains_one_tenth_exactly() {
    let m = matrix("0,0.1\n-0.1,0\n", 2).expect("reads");
    let tenth = BigRational::new(BigInt::from(1), BigInt::from(10));
    let [a, b] = [m.entries[0], m.entries[1]];
    assert_eq!((a.value, b.value), (0.1, -0.1));
    assert!(is_tight_enclosure(a.enclosure, 0.1, &tenth));
    assert!(is_tight_enclosure(b.enclosure, -0.1, &-tenth.clone()));
    // fl(0.1) lies above 1/10, so the enclosure reaches below it.
    assert!(rat(0.1) > tenth && a.enclosure.lo() < 0.1);
}

/// Finite doubles of all magnitudes, and short decimals as a user types them.
fn weight() -> impl Strategy<Value = f64> {
    prop_oneof![
        (1u64..0x7ff0_0000_0000_0000).prop_map(f64::from_bits),
        (-99_999i64..99_999, -8i32..8).prop_map(|(m, e)| m as f64 * 10f64.powi(e)),
        Just(0.1),
        Just(-0.0),
    ]
    .prop_filter("finite", |v| v.is_finite())
}

#[test]
fn values_written_by_rust_display_and_exp_formats_read_back_exactly_enclosed() {
    let mut runner = TestRunner::new(proptest_config(200));
    let strategy = (
        prop::collection::vec(weight(), 9),
        any::<bool>(),
        any::<bool>(),
    );
    runner
        .run(&strategy, |(mut w, exp, negate)| {
            let n = 3;
            for i in 0..n {
                w[i * n + i] = 0.0;
            }
            if negate {
                w.iter_mut().for_each(|x| *x = -*x);
            }
            let texts: Vec<String> = w
                .iter()
                .map(|x| {
                    if exp {
                        format!("{x:e}")
                    } else {
                        format!("{x}")
                    }
                })
                .collect();
            let file: String = texts.chunks(n).map(|row| row.join(",") + "\n").collect();
            let m = spec::parse_matrix(file.as_bytes(), "w.csv", n)
                .map_err(|e| TestCaseError::fail(format!("{file:?}: {e}")))?;
            let nonzero: Vec<usize> = (0..n * n).filter(|&k| w[k] != 0.0).collect();
            prop_assert_eq!(m.entries.len(), nonzero.len());
            for (e, &k) in m.entries.iter().zip(&nonzero) {
                prop_assert_eq!((e.row, e.col), (k / n, k % n));
                // Rust prints the shortest decimal that parses back to the double.
                prop_assert_eq!(e.value.to_bits(), w[k].to_bits());
                let exact = exact_decimal(&texts[k]);
                prop_assert!(
                    is_tight_enclosure(e.enclosure, e.value, &exact),
                    "{} gives {:?}",
                    texts[k],
                    e.enclosure
                );
            }
            Ok(())
        })
        .expect("round trip");
}

#[test]
fn matlab_short_decimals_are_enclosed_as_written() {
    // MATLAB prints randn weights to 5 significant digits; none of these is a double.
    let texts = ["0.53767", "-2.2588", "1.8339e-05", "8,6217e+02"];
    let file = format!(
        "0;{};{}\n{};0;{}\n0;0;0\n",
        texts[0], texts[1], texts[2], texts[3]
    );
    let m = matrix(&file, 3).expect("reads");
    for (e, text) in m.entries.iter().zip(texts) {
        let exact = exact_decimal(text);
        assert!(!exact.is_zero() && rat(e.value) != exact, "{text}");
        assert!(is_tight_enclosure(e.enclosure, e.value, &exact), "{text}");
    }
}

#[test]
fn a_matrix_larger_than_one_parallel_piece_reads_in_order_and_names_late_errors_rows() {
    // 900 x 900 is 1.6 MB: read in two pieces or more.
    let n = 900;
    let nonzero = |i: usize, j: usize| (i * 7 + j * 3).is_multiple_of(97) && i != j;
    let mut text = String::new();
    let mut expected: Vec<Entry> = Vec::new();
    for i in 0..n {
        let row: Vec<String> = (0..n)
            .map(|j| {
                if nonzero(i, j) {
                    let v = (i + 2 * j) as f64 / 8.0;
                    expected.push(Entry {
                        row: i,
                        col: j,
                        value: v,
                        enclosure: Interval::point(v),
                    });
                    format!("{v}")
                } else {
                    "0".to_string()
                }
            })
            .collect();
        text += &row.join(",");
        text += "\n";
    }
    assert!(text.len() > 1 << 20);
    let m = matrix(&text, n).expect("reads");
    assert_eq!(m.entries, expected);

    // A diagonal weight in the last row: its line, not its place in a piece.
    let bad = format!(
        "{}7\n",
        text.strip_suffix("0\n").expect("w_nn = 0 ends the file")
    );
    assert_eq!(
        matrix(&bad, n).unwrap_err(),
        "w.csv, row 900, column 900: a weight on the diagonal (agent 899 hearing itself) is not allowed; write 0"
    );
}

#[test]
fn field_errors_name_row_column_what_was_found_and_what_is_valid() {
    let cases = [
        (
            "0,1,2\n1,0,1.2.3\n",
            "w.csv, row 2, column 3: \"1.2.3\" is not a number; write a decimal such as 0.5, -3.25 or 1e-05",
        ),
        (
            "0,1,2\n1,0,3\n4,NaN,0\n",
            "w.csv, row 3, column 2: \"NaN\" is not allowed; every entry must be a finite number",
        ),
        (
            "0,-Inf,2\n1,0,3\n4,5,0\n",
            "w.csv, row 1, column 2: \"-Inf\" is not allowed; every entry must be a finite number",
        ),
        (
            "0,1e400,2\n1,0,3\n4,5,0\n",
            "w.csv, row 1, column 2: \"1e400\" is beyond the largest double (about 1.8e308)",
        ),
        (
            "0,1,2\n1,,3\n4,5,0\n",
            "w.csv, row 2, column 2: the field is empty; write a number (0 if zero is meant)",
        ),
        (
            "0,1,2\n1,0,3\n4,5,0.5\n",
            "w.csv, row 3, column 3: a weight on the diagonal (agent 2 hearing itself) is not allowed; write 0",
        ),
        (
            "0;1,5.0;2\n1;0;3\n4;5;0\n",
            "w.csv, row 1, column 2: \"1,5.0\" is not a number; write a decimal such as 0.5, -3.25 or 1e-05",
        ),
    ];
    for (text, message) in cases {
        assert_eq!(matrix(text, 3).unwrap_err(), message, "{text:?}");
    }
}

#[test]
fn row_and_field_count_errors_say_what_the_network_needs() {
    let cases = [
        (
            "0,1,1\n1,0,1\n",
            "w.csv has 2 rows, the network has 3 agents",
        ),
        // The first problem in file order: here a row, not the count of rows.
        (
            "0,1\n1,0\n",
            "w.csv, row 1 has 2 fields, the network has 3 agents (one column per agent)",
        ),
        (
            "0,1,1\n1,0,1\n1,1,0\n1,1,1\n",
            "w.csv has 4 rows, the network has 3 agents",
        ),
        (
            "0,1,1\n1,0\n1,1,0\n",
            "w.csv, row 2 has 2 fields, the network has 3 agents (one column per agent)",
        ),
        (
            "0,1,1\n1,0,1,1\n1,1,0\n",
            "w.csv, row 2 has 4 fields, the network has 3 agents (one column per agent)",
        ),
        (
            "0,1,1,\n1,0,1\n1,1,0\n",
            "w.csv, row 1 has 4 fields, the network has 3 agents (one column per agent); the line ends with a separator",
        ),
        (
            "0,1,1\n\n1,0,1\n1,1,0\n",
            "w.csv, row 2 is empty; empty lines may only end the file",
        ),
        ("", "w.csv is empty, the network has 3 agents"),
        ("\n \r\n", "w.csv is empty, the network has 3 agents"),
    ];
    for (text, message) in cases {
        assert_eq!(matrix(text, 3).unwrap_err(), message, "{text:?}");
    }
    // An error in an extra row is that the row is extra; one before it comes first.
    assert_eq!(
        matrix("0,1\n1,0\nx,y\n", 2).unwrap_err(),
        "w.csv has 3 rows, the network has 2 agents"
    );
    assert_eq!(
        matrix("0,x\n1,0\n1,1\n", 2).unwrap_err(),
        "w.csv, row 1, column 2: \"x\" is not a number; write a decimal such as 0.5, -3.25 or 1e-05"
    );
}

#[test]
fn an_unreadable_file_is_named_as_written() {
    let dir = tempfile::tempdir().expect("temp dir");
    let err = spec::read_matrix(&dir.path().join("w.csv"), "nets/w.csv", 3).unwrap_err();
    assert!(
        err.to_string().starts_with("cannot read nets/w.csv: "),
        "{err}"
    );
    let err = spec::read_column(&dir.path().join("u.csv"), "u.csv", 3).unwrap_err();
    assert!(err.to_string().starts_with("cannot read u.csv: "), "{err}");
}

#[test]
fn files_on_disk_are_read() {
    let dir = tempfile::tempdir().expect("temp dir");
    let w = dir.path().join("w.csv");
    std::fs::write(&w, "0,0.5\r\n2,0\r\n").expect("writes");
    let m = spec::read_matrix(&w, "w.csv", 2).expect("reads");
    assert_eq!(triples(&m), [(0, 1, 0.5), (1, 0, 2.0)]);
    let u = dir.path().join("u.csv");
    std::fs::write(&u, "1\n-2.5\n").expect("writes");
    let c = spec::read_column(&u, "u.csv", 2).expect("reads");
    assert_eq!(c, [(1.0, Interval::ONE), (-2.5, Interval::point(-2.5))]);
}

#[test]
fn a_column_is_one_number_per_line_or_one_row() {
    assert_eq!(column("1\n0.5\n-3.25\n", 3), Ok(vec![1.0, 0.5, -3.25]));
    assert_eq!(column("1\r\n0\r\n1e-05", 3), Ok(vec![1.0, 0.0, 1e-5]));
    assert_eq!(column("u\n1\n2\n3\n\n", 3), Ok(vec![1.0, 2.0, 3.0]));
    assert_eq!(column("1,0.5,-3.25\n", 3), Ok(vec![1.0, 0.5, -3.25]));
    assert_eq!(column("1;0,5;-3,25\n", 3), Ok(vec![1.0, 0.5, -3.25]));
    assert_eq!(column("Var1,Var2\n1,2\n", 2), Ok(vec![1.0, 2.0]));
    // A zero is +0 and its enclosure the point 0, however written.
    let c = spec::parse_column(b"-0\n0.1\n", "u.csv", 2).expect("reads");
    assert_eq!(c[0], (0.0, Interval::ZERO));
    assert!(c[0].0.is_sign_positive());
    let tenth = BigRational::new(BigInt::from(1), BigInt::from(10));
    assert!(is_tight_enclosure(c[1].1, 0.1, &tenth));
}

#[test]
fn column_errors_name_row_column_and_what_is_valid() {
    let cases = [
        ("1\n2\n", 3, "u.csv has 2 rows, the network has 3 agents"),
        ("1\n2\n3\n4\n", 3, "u.csv has 4 rows, the network has 3 agents"),
        ("1,2\n", 3, "u.csv has one row of 2 numbers, the network has 3 agents"),
        ("", 3, "u.csv is empty, the network has 3 agents"),
        (
            "1\n2,5\n3\n",
            3,
            "u.csv, row 2 has 2 fields; a column has one number per row (a decimal comma is read only in files separated by `;`: write 0.5 for 0,5)",
        ),
        (
            "1\n2,x\n3\n",
            3,
            "u.csv, row 2 has 2 fields; a column has one number per row",
        ),
        (
            "1\n\n3\n",
            3,
            "u.csv, row 2 is empty; empty lines may only end the file",
        ),
        (
            "1\n2\nInf\n",
            3,
            "u.csv, row 3, column 1: \"Inf\" is not allowed; every entry must be a finite number",
        ),
        (
            "1,zwei,3\n",
            3,
            "u.csv, row 1, column 2: \"zwei\" is not a number; write a decimal such as 0.5, -3.25 or 1e-05",
        ),
    ];
    for (text, n, message) in cases {
        assert_eq!(column(text, n).unwrap_err(), message, "{text:?}");
    }
}

#[test]
fn no_bytes_make_the_reader_panic() {
    let mut runner = TestRunner::new(proptest_config(2000));
    // Arbitrary bytes, and bytes from the alphabet of numbers and separators, which reach
    // deeper than noise.
    let alphabet: Vec<u8> = b"0123456789.,;eE+-\n\r \tNaIf\xef\xbb\xbf".to_vec();
    let strategy = (
        prop_oneof![
            prop::collection::vec(any::<u8>(), 0..200),
            prop::collection::vec(prop::sample::select(alphabet), 0..200),
        ],
        0usize..5,
    );
    runner
        .run(&strategy, |(bytes, n)| {
            if let Ok(m) = spec::parse_matrix(&bytes, "w.csv", n) {
                prop_assert!(m
                    .entries
                    .windows(2)
                    .all(|w| (w[0].row, w[0].col) < (w[1].row, w[1].col)));
                prop_assert!(m
                    .entries
                    .iter()
                    .all(|e| e.row < n && e.col < n && e.row != e.col));
                prop_assert!(m.entries.iter().all(|e| e.enclosure.contains(e.value)));
            }
            if let Ok(c) = spec::parse_column(&bytes, "u.csv", n) {
                prop_assert_eq!(c.len(), n);
            }
            Ok(())
        })
        .expect("no panic");
}
