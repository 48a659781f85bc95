//! No input makes the library panic: random edits of the seed spec (values replaced by
//! extreme or ill-typed ones, lines dropped or repeated) go through parse, network build and
//! certify; each stage may refuse the input, none may panic.

use crate::util::check_cases;
use proptest::prelude::*;
use scalecert::certify::{certify, CertifyOptions};
use scalecert::network::Network;
use scalecert::spec;

const NASTY: &[&str] = &[
    "-1",
    "0",
    "1",
    "1e308",
    "-1e308",
    "1e-320",
    "5e-324",
    "nan",
    "inf",
    "\"x\"",
    "[]",
    "[0]",
    "[1e308, 1e308, 1e308]",
    "[-1e308, 0, 1e308]",
    "[1, 2, 3, 4, 5, 6, 7, 8]",
    "{}",
    "\"tanh(\"",
    "\"x^x^x^x\"",
    "\"1/x\"",
    "\"sqrt(x)\"",
    "\"abs(x)\"",
    "\"sin(x)\"",
    "\"exp(x)\"",
    "99999999999",
    "true",
    "\"inf\"",
    "[[0, 0]]",
    "{ expr = \"t\", max = 1 }",
    "{ expr = \"sin(t)\", max = 1 }",
    "[0.0, 1e308]",
    "\"tan(x)\"",
    "\"x*1e308\"",
    "[1e300, -1e300, 1e300]",
];

#[derive(Debug, Clone)]
enum Edit {
    Replace(usize, usize),
    Drop(usize),
    Repeat(usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        6 => (0usize..64, 0usize..NASTY.len()).prop_map(|(l, v)| Edit::Replace(l, v)),
        1 => (0usize..64).prop_map(Edit::Drop),
        1 => (0usize..64).prop_map(Edit::Repeat),
    ]
}

fn apply(src: &str, edits: &[Edit]) -> String {
    let mut lines: Vec<String> = src.lines().map(str::to_string).collect();
    for e in edits {
        let n = lines.len().max(1);
        match *e {
            Edit::Replace(l, v) => {
                let l = l % n;
                if let Some(eq) = lines[l].find('=') {
                    let key = lines[l][..eq].to_string();
                    lines[l] = format!("{key}= {}", NASTY[v]);
                }
            }
            Edit::Drop(l) => {
                if !lines.is_empty() {
                    lines.remove(l % n);
                }
            }
            Edit::Repeat(l) => {
                if !lines.is_empty() {
                    let x = lines[l % n].clone();
                    lines.insert(l % n, x);
                }
            }
        }
    }
    lines.join("\n")
}

/// Random edits of the seed never panic the parser, the network builder or the certifier.
/// An edit that makes the spec invalid stops at the parser (that it returns an error and does
/// not panic is the check); at least a quarter of the edited specs must still parse, build and
/// reach the certifier, or the certifier would never see a corrupted spec.
#[test]
fn edited_specs_never_panic() {
    let base = std::fs::read_to_string("examples/seed.toml")
        .unwrap()
        .replace("circles = 10", "circles = 2");
    check_cases(
        "edited_specs_never_panic",
        200,
        &[("parse", 200), ("certify", 50)],
        prop::collection::vec(edit(), 1..4),
        |tally, edits| {
            let src = apply(&base, &edits);
            tally.checked("parse");
            let Ok(spec) = spec::parse(&src, "fuzz.toml", &[]) else {
                tally.outside("certify");
                return Ok(());
            };
            let Ok(net) = Network::build(&spec.topology) else {
                tally.outside("certify");
                return Ok(());
            };
            let mut opts = CertifyOptions::from_spec(&spec);
            opts.search.max_boxes = 500;
            let _ = certify(&spec, &net, &opts);
            tally.checked("certify");
            Ok(())
        },
    );
}
