//! `topology.delays` (DESIGN.md, "General networks: spec version 2 additions"): a delay per
//! link, inline or as an N x N CSV matrix. What the parser keeps (links in order, defaults,
//! enclosures, the all-equal case read as the single delay), what the network makes of it
//! (distinct delays per stored edge), and bad input: the exact message, field, line and
//! column through the parser, and exit 2 with that text through the binary.

use crate::util::{scalecert, spec_cases};
use scalecert::network::Network;
use scalecert::spec::{self, Delay, Spec};

/// Four links of a three-agent path. Lines: 1 name, 2 dimension, 4 [topology], 5 kind,
/// 6 agents, 7 edges, 8 delays, 9 leader, 11 [protocol], 12 layers, 13 delay, 14 leader_gains,
/// 15 delayed_gains, 16 instant_gains.
const BASE: &str = r#"name = "links"
dimension = 1

[topology]
kind = "edges"
agents = 3
edges = [[0, 1], [1, 0], [1, 2], [2, 1]]
delays = [0.1, 0.2, { expr = "0.1 + 0.05*sin(t)", max = 0.15 }, 0.25]
leader = [0]

[protocol]
layers = 1
delay = 0.3
leader_gains = [1.0, 0.5]
delayed_gains = [0.1, 0.05]
instant_gains = [0.5, 0.2]
"#;

/// A ring of 4 (agent i hears i - 1 and i + 1) with its delays from `tau.csv`. Line 7 is
/// `delays`.
const RING: &str = r#"name = "ring"
dimension = 1

[topology]
kind = "ring"
agents = 4
delays = { csv = "tau.csv" }

[protocol]
layers = 1
delay = 0.05
leader_gains = [1.0, 0.5]
delayed_gains = [0.1, 0.05]
"#;

/// `src` with the line starting with `prefix` replaced by `line` (`None`: removed).
fn edit(src: &str, prefix: &str, line: Option<&str>) -> String {
    assert!(
        src.lines().any(|l| l.starts_with(prefix)),
        "no line starting with {prefix}"
    );
    src.lines()
        .filter_map(|l| match (l.starts_with(prefix), line) {
            (true, r) => r.map(|r| format!("{r}\n")),
            (false, _) => Some(format!("{l}\n")),
        })
        .collect()
}

/// The spec `src` written as `links.toml` with `files` beside it in a temporary directory.
struct Case {
    dir: tempfile::TempDir,
}

impl Case {
    fn new(src: &str, files: &[(&str, &str)]) -> Case {
        let dir = tempfile::tempdir().expect("temp dir");
        std::fs::write(dir.path().join("links.toml"), src).expect("write spec");
        for (name, text) in files {
            std::fs::write(dir.path().join(name), text).expect("write file");
        }
        Case { dir }
    }

    fn path(&self) -> std::path::PathBuf {
        self.dir.path().join("links.toml")
    }

    fn parse(&self) -> Result<Spec, spec::Diagnostics> {
        let path = self.path();
        let src = std::fs::read_to_string(&path).expect("read back");
        spec::parse(&src, path.to_str().expect("utf-8 path"), &[])
    }

    fn spec(&self) -> Spec {
        self.parse().unwrap_or_else(|d| panic!("spec refused: {d}"))
    }

    /// The parser's one diagnostic is `message` at `field`, `line`:`column`, and the binary
    /// prints it there and exits 2 with nothing on stdout.
    #[track_caller]
    fn check(&self, field: &str, line: usize, column: usize, message: &str) {
        let diags = match self.parse() {
            Ok(_) => panic!("spec was accepted"),
            Err(d) => d.0,
        };
        assert_eq!(diags.len(), 1, "one diagnostic wanted, got {diags:#?}");
        spec_cases::check(&diags[0], field, line, column, message);
        let out = scalecert()
            .arg("certify")
            .arg(self.path())
            .output()
            .expect("binary runs");
        let err = String::from_utf8(out.stderr).expect("utf-8");
        assert_eq!(out.status.code(), Some(2), "stderr: {err}");
        assert!(out.stdout.is_empty(), "stdout must stay empty on bad input");
        assert!(!err.contains("panicked"), "{err}");
        assert!(err.contains(&format!("error: {message}")), "{err}");
        assert!(
            err.contains(&format!("links.toml:{line}:{column} ({field})")),
            "{err}"
        );
    }
}

#[test]
fn inline_delays_follow_the_edges_and_the_network_stores_them_per_slot() {
    let spec = Case::new(BASE, &[]).spec();
    let d = spec.topology.delays.as_ref().expect("link delays");
    assert_eq!(d.links, vec![(0, 1), (1, 0), (1, 2), (2, 1)]);
    assert_eq!(d.delays[0], Delay::Constant(0.1));
    // The stored bound is max(0.15, the enclosure's top), a few ulps above 0.15 at most.
    assert!(
        matches!(d.delays[2], Delay::Varying { max, .. } if (0.15..0.15 + 1e-15).contains(&max)),
        "{:?}",
        d.delays[2]
    );
    assert_eq!(d.file, None);
    // tau_max is the largest bound; protocol.delay = 0.3 is only the default, unused here.
    assert_eq!(spec.tau_max(), 0.25);
    // 0.25 is a double; 0.2's and 0.1's enclosures do not reach it.
    assert_eq!(spec.tau_max_upper(), 0.25);
    let net = Network::build(&spec.topology).expect("network");
    let delays = net.delays().expect("per-slot delays");
    // Three constants ascending, then the varying one.
    assert_eq!(delays.distinct.len(), 4);
    assert_eq!(delays.distinct[0], Delay::Constant(0.1));
    assert_eq!(delays.distinct[2], Delay::Constant(0.25));
    assert!(matches!(delays.distinct[3], Delay::Varying { .. }));
    // CSR rows: agent 0 hears 1; agent 1 hears 0 and 2; agent 2 hears 1.
    assert_eq!(delays.of_slot, vec![0, 1, 3, 2]);
    assert_eq!(delays.spec_index, vec![0, 1, 2, 3]);
    assert_eq!(delays.max(), 0.25);
}

#[test]
fn a_decimal_delay_is_certified_as_written() {
    // 0.3 lies above the double 0.3, so the certificate's tau_max is the next double.
    let src = edit(BASE, "delays = ", Some("delays = [0.1, 0.3, 0.2, 0.2]"));
    let spec = Case::new(&src, &[]).spec();
    assert_eq!(spec.tau_max(), 0.3);
    assert_eq!(spec.tau_max_upper(), 0.3f64.next_up());
}

#[test]
fn equal_delays_are_the_single_delay_spec() {
    let equal = edit(BASE, "delays = ", Some("delays = [0.3, 0.3, 0.3, 0.3]"));
    let single = edit(BASE, "delays = ", None);
    let a = Case::new(&equal, &[]).spec();
    let b = Case::new(&single, &[]).spec();
    assert!(a.topology.delays.is_none());
    assert_eq!(a.topology, b.topology);
    assert_eq!(a.protocol.delay, b.protocol.delay);
    // The enclosure of the decimal 0.3 is kept once, as protocol.delay's.
    assert_eq!(a.decimals, b.decimals);
    assert_eq!(a.tau_max_upper(), b.tau_max_upper());
    // Equal links override a different default: the spec is the one with delay = 0.2.
    let other = edit(BASE, "delays = ", Some("delays = [0.2, 0.2, 0.2, 0.2]"));
    let c = Case::new(&other, &[]).spec();
    let d = Case::new(&edit(&single, "delay = ", Some("delay = 0.2")), &[]).spec();
    assert_eq!(c.protocol.delay, Delay::Constant(0.2));
    assert_eq!(c.decimals, d.decimals);
}

#[test]
fn protocol_delay_may_be_omitted_when_every_link_has_one() {
    let src = edit(BASE, "delay = ", None);
    let spec = Case::new(&src, &[]).spec();
    assert!(spec.topology.delays.is_some());
    // The protocol's delay is then the links' tau_max.
    assert_eq!(spec.protocol.delay, Delay::Constant(0.25));
    // Without topology.delays it is required, as before.
    let neither = edit(&src, "delays = ", None);
    Case::new(&neither, &[]).check(
        "protocol.delay",
        10,
        1,
        "missing field `delay` in [protocol]",
    );
}

#[test]
fn a_csv_matrix_gives_a_family_its_delays_and_zero_entries_the_default() {
    // A ring of 4: agent i hears i - 1 and i + 1. Entry (row i, column j) = tau_ij; agent 3
    // hearing agent 0 is left 0 and takes protocol.delay.
    let src = RING;
    let csv = "0,0.11,0,0.14\n0.21,0,0.23,0\n0,0.32,0,0.34\n0,0,0.43,0\n";
    let case = Case::new(src, &[("tau.csv", csv)]);
    let spec = case.spec();
    let d = spec.topology.delays.as_ref().expect("link delays");
    assert_eq!(d.file.as_deref(), Some("tau.csv"));
    let of = |i: usize, j: usize| {
        let k = d.links.iter().position(|&l| l == (i, j)).expect("a link");
        d.delays[k].clone()
    };
    assert_eq!(of(0, 1), Delay::Constant(0.11));
    assert_eq!(of(2, 3), Delay::Constant(0.34));
    assert_eq!(of(3, 0), Delay::Constant(0.05));
    assert_eq!(d.links.len(), 8);
    assert_eq!(spec.tau_max(), 0.43);
    // Without the default, the zero entry on a link is an error naming it.
    let no_default = edit(src, "delay = ", None);
    Case::new(&no_default, &[("tau.csv", csv)]).check(
        "topology.delays",
        7,
        10,
        "the link on which agent 3 hears agent 0 has no delay: its entry (row 4, column 1) is 0 and protocol.delay is not set",
    );
    // An entry on a pair that is no link.
    let off = "0,0.11,0.5,0.14\n0.21,0,0.23,0\n0,0.32,0,0.34\n0.41,0,0.43,0\n";
    Case::new(src, &[("tau.csv", off)]).check(
        "topology.delays",
        7,
        10,
        "tau.csv, row 1, column 3: a delay of 0.5 s on a pair that is no link: agent 0 does not hear agent 2",
    );
    // A negative entry.
    let negative = "0,0.11,0,0.14\n0.21,0,-0.23,0\n0,0.32,0,0.34\n0.41,0,0.43,0\n";
    Case::new(src, &[("tau.csv", negative)]).check(
        "topology.delays",
        7,
        10,
        "tau.csv, row 2, column 3: the delay -0.23 s is negative",
    );
    // A matrix of the wrong size names the row.
    let short = "0,0.11,0\n0.21,0,0.23\n0,0.32,0\n";
    let diags = Case::new(src, &[("tau.csv", short)])
        .parse()
        .expect_err("refused")
        .0;
    assert!(
        diags[0]
            .message
            .starts_with("tau.csv, row 1 has 3 fields, the network has 4 agents"),
        "{}",
        diags[0].message
    );
}

#[test]
fn bad_inline_delays_name_the_entry() {
    Case::new(
        &edit(BASE, "delays = ", Some("delays = [0.1, 0.2]")),
        &[],
    )
    .check(
        "topology.delays",
        8,
        10,
        "topology.delays has 2 entries but the network has 4 edges; give one delay per edge, in the order of topology.edges",
    );
    Case::new(
        &edit(BASE, "delays = ", Some("delays = [0.1, -0.2, 0.1, 0.1]")),
        &[],
    )
    .check(
        "topology.delays[1]",
        8,
        16,
        "topology.delays[1] must be >= 0, found -0.2",
    );
    Case::new(
        &edit(
            BASE,
            "delays = ",
            Some(r#"delays = [0.1, 0.2, { expr = "t", max = 0.3 }, 0.1]"#),
        ),
        &[],
    )
    .check(
        "topology.delays[2].expr",
        8,
        30,
        "delay `t` is not shown to stay in [0, 0.3] for t >= 0: its enclosure over t in [0, inf] is [0, inf]",
    );
    Case::new(
        &edit(BASE, "delays = ", Some(r#"delays = "fast""#)),
        &[],
    )
    .check(
        "topology.delays",
        8,
        10,
        "topology.delays must be an array with one delay per edge, or { csv = \"tau.csv\" }, found a string",
    );
}

#[test]
fn an_inline_list_needs_an_edge_list() {
    let src = r#"name = "ring"
dimension = 1

[topology]
kind = "ring"
agents = 4
delays = [0.1, 0.2, 0.1, 0.2, 0.1, 0.2, 0.1, 0.2]

[protocol]
layers = 1
delay = 0.05
leader_gains = [1.0, 0.5]
delayed_gains = [0.1, 0.05]
"#;
    Case::new(src, &[]).check(
        "topology.delays",
        7,
        10,
        "an inline topology.delays lists one delay per edge of kind = \"edges\"; a family's links have no list order",
    );
}

#[test]
fn sweeps_refuse_other_sizes_of_a_family_with_link_delays() {
    let src = RING;
    let csv = "0,0.11,0,0.14\n0.21,0,0.23,0\n0,0.32,0,0.34\n0.41,0,0.43,0\n";
    let case = Case::new(src, &[("tau.csv", csv)]);
    let out = scalecert()
        .args(["sweep"])
        .arg(case.path())
        .args(["--agents", "3..=5"])
        .output()
        .expect("binary runs");
    let err = String::from_utf8(out.stderr).expect("utf-8");
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("tau.csv gives one delay per link of this spec's network, so only its own size 4 can be simulated"),
        "{err}"
    );
}
