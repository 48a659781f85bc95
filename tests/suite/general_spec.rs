//! Bad input to the general-network additions (custom dynamics, weights, the neighbour form;
//! DESIGN.md, "General networks: spec version 2 additions"), each case twice: through the
//! parser, whose one diagnostic must carry the exact message, field, line and column, and
//! through the real binary, which must exit 2 with that message and position on stderr,
//! nothing on stdout and no panic.

use crate::util::scalecert;
use scalecert::spec;

/// A valid general spec: three Hopfield neurons on a weighted path, neighbour form. Lines:
/// 1 name, 2 dimension, 4 [topology], 5 kind, 6 agents, 7 edges, 8 weights, 9 leader,
/// 11 [agent], 12 model, 13 dynamics, 14 parameters, 15 desired, 17 [protocol], 18 layers,
/// 19 delay, 20 leader_gains, 21 delayed_gains, 22 coupling, 23 coupling_form.
const BASE: &str = r#"name = "g"
dimension = 1

[topology]
kind = "edges"
agents = 3
edges = [[1, 0], [2, 1]]
weights = [1.5, 2.0]
leader = "none"

[agent]
model = "custom"
dynamics = ["-c*x1 + u"]
parameters = { c = 4.0, u = 0.5 }
desired = "equilibrium"

[protocol]
layers = 0
delay = 0.2
leader_gains = [0.0]
delayed_gains = [1.0]
coupling = "tanh(x)"
coupling_form = "neighbour"
"#;

/// BASE with each line starting with `prefix` replaced by `line` (`None`: removed).
fn edit(src: &str, prefix: &str, line: Option<&str>) -> String {
    assert!(
        src.lines().any(|l| l.starts_with(prefix)),
        "no line starting with {prefix}"
    );
    src.lines()
        .filter_map(|l| {
            if l.starts_with(prefix) {
                line.map(|r| format!("{r}\n"))
            } else {
                Some(format!("{l}\n"))
            }
        })
        .collect()
}

fn edits(changes: &[(&str, Option<&str>)]) -> String {
    changes
        .iter()
        .fold(BASE.to_string(), |s, (p, l)| edit(&s, p, *l))
}

/// The case written as `bad.toml` (with `files`, e.g. CSV matrices, beside it) in a fresh
/// temporary directory.
struct Case {
    dir: tempfile::TempDir,
}

impl Case {
    fn new(src: &str, files: &[(&str, &str)]) -> Case {
        let dir = tempfile::tempdir().expect("temp dir");
        std::fs::write(dir.path().join("bad.toml"), src).expect("write spec");
        for (name, text) in files {
            std::fs::write(dir.path().join(name), text).expect("write file");
        }
        Case { dir }
    }

    fn path(&self) -> std::path::PathBuf {
        self.dir.path().join("bad.toml")
    }

    /// `certify` through the binary: exit 2, empty stdout, no panic; returns stderr.
    fn cli(&self) -> String {
        let out = scalecert()
            .arg("certify")
            .arg(self.path())
            .output()
            .expect("binary runs");
        let err = String::from_utf8(out.stderr).expect("utf-8");
        assert_eq!(out.status.code(), Some(2), "stderr: {err}");
        assert!(out.stdout.is_empty(), "stdout must stay empty on bad input");
        assert!(
            !err.contains("panicked") && !err.contains("internal error"),
            "{err}"
        );
        err
    }

    /// The parser's one diagnostic must be `message` at `field`, `line`:`column`, and the
    /// binary must print it there.
    #[track_caller]
    fn check(&self, field: &str, line: usize, column: usize, message: &str) {
        let path = self.path();
        let origin = path.to_str().expect("utf-8 path");
        let src = std::fs::read_to_string(&path).expect("read back");
        let diags = match spec::parse(&src, origin, &[]) {
            Ok(_) => panic!("spec was accepted:\n{src}"),
            Err(d) => d.0,
        };
        assert_eq!(diags.len(), 1, "one diagnostic wanted, got {diags:#?}");
        let d = &diags[0];
        assert_eq!(d.message, message);
        assert_eq!(d.field, field, "field of `{message}`");
        assert_eq!(
            (d.line, d.column),
            (line, column),
            "position of `{message}`"
        );
        let err = self.cli();
        assert!(err.contains(&format!("error: {message}")), "{err}");
        assert!(
            err.contains(&format!("bad.toml:{line}:{column} ({field})")),
            "{err}"
        );
    }
}

#[test]
fn the_base_spec_is_valid() {
    // Every case below is one edit of BASE, so BASE itself must parse and certify.
    let case = Case::new(BASE, &[]);
    let out = scalecert()
        .arg("certify")
        .arg(case.path())
        .output()
        .expect("binary runs");
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn an_unknown_model_suggests_custom() {
    let src = edit(BASE, "model", Some("model = \"customm\""));
    Case::new(&src, &[]).check(
        "agent.model",
        12,
        9,
        "agent.model must be one of \"hand-position\", \"unicycle\", \"custom\", found \"customm\"",
    );
    let err = Case::new(&src, &[]).cli();
    assert!(err.contains("did you mean \"custom\"?"), "{err}");
}

#[test]
fn dynamics_must_have_one_expression_per_component() {
    let src = edit(BASE, "dynamics", Some("dynamics = [\"-c*x1 + u\", \"x1\"]"));
    Case::new(&src, &[]).check(
        "agent.dynamics",
        13,
        12,
        "agent.dynamics has 2 expressions but dimension = 1; give one per component of the state",
    );
}

#[test]
fn a_state_beyond_the_dimension_is_named() {
    let src = edits(&[
        ("dimension", Some("dimension = 2")),
        ("dynamics", Some("dynamics = [\"x3 - c*x1\", \"-x2\"]")),
    ]);
    Case::new(&src, &[]).check(
        "agent.dynamics[0]",
        13,
        14,
        "agent.dynamics[0] is not a valid expression: `x3` is not a state of this model: the dynamics use x1, x2",
    );
}

#[test]
fn an_unknown_parameter_in_the_dynamics_lists_the_known_names() {
    let src = edit(BASE, "dynamics", Some("dynamics = [\"-c*x1 + k\"]"));
    Case::new(&src, &[]).check(
        "agent.dynamics[0]",
        13,
        22,
        "agent.dynamics[0] is not a valid expression: unknown name `k`; expected t, x1, the parameters c, u, the constant pi or a function call",
    );
}

#[test]
fn reserved_names_cannot_name_parameters() {
    let src = edit(
        BASE,
        "parameters",
        Some("parameters = { c = 4.0, u = 0.5, pi = 3.0 }"),
    );
    Case::new(&src, &[]).check(
        "agent.parameters.pi",
        14,
        34,
        "`pi` cannot name a parameter",
    );
    let src = edit(
        BASE,
        "parameters",
        Some("parameters = { x1 = 1.0, c = 4.0, u = 0.5 }"),
    );
    Case::new(&src, &[]).check(
        "agent.parameters.x1",
        14,
        16,
        "`x1` cannot name a parameter",
    );
}

#[test]
fn a_parameter_list_needs_one_value_per_agent() {
    let src = edit(
        BASE,
        "parameters",
        Some("parameters = { c = [4.0, 5.0], u = 0.5 }"),
    );
    Case::new(&src, &[]).check(
        "agent.parameters.c",
        14,
        20,
        "agent.parameters.c has 2 values but the network has 3 agents; give one number (every agent) or one per agent",
    );
}

#[test]
fn an_equilibrium_needs_a_protocol_without_layers() {
    let src = edits(&[
        ("layers", Some("layers = 1")),
        ("leader_gains", Some("leader_gains = [0.0, 0.0]")),
        ("delayed_gains", Some("delayed_gains = [1.0, 0.5]")),
    ]);
    Case::new(&src, &[]).check(
        "agent.desired",
        15,
        11,
        "agent.desired = \"equilibrium\" needs protocol.layers = 0, found 1",
    );
}

#[test]
fn desired_zero_names_the_component_and_agent_where_f_of_zero_is_not_zero() {
    // u differs by agent: agents 0 and 1 vanish at 0, agent 2 does not.
    let src = edits(&[
        ("desired", Some("desired = \"zero\"")),
        (
            "parameters",
            Some("parameters = { c = 4.0, u = [0.0, 0.0, 0.25] }"),
        ),
    ]);
    Case::new(&src, &[]).check(
        "agent.desired",
        15,
        11,
        "agent.desired = \"zero\" needs f_i(0, t) = 0 for every t, but component 1 of agent 2's dynamics is [0.25, 0.25] at x = 0",
    );
    // Component 2 of a two-dimensional agent.
    let src = edits(&[
        ("dimension", Some("dimension = 2")),
        ("desired", Some("desired = \"zero\"")),
        ("dynamics", Some("dynamics = [\"-c*x1\", \"u - x2\"]")),
    ]);
    Case::new(&src, &[]).check(
        "agent.desired",
        15,
        11,
        "agent.desired = \"zero\" needs f_i(0, t) = 0 for every t, but component 2 of agent 0's dynamics is [0.5, 0.5] at x = 0",
    );
}

#[test]
fn the_neighbour_form_needs_custom_agents() {
    let src = edits(&[
        ("model", Some("model = \"hand-position\"")),
        ("dynamics", None),
        ("parameters", None),
        ("desired", None),
    ]);
    // Three lines fewer: coupling_form moves from line 23 to 20.
    Case::new(&src, &[]).check(
        "protocol.coupling_form",
        20,
        17,
        "protocol.coupling_form = \"neighbour\" needs agent.model = \"custom\": psi of a hand position is not a formation protocol",
    );
}

#[test]
fn inline_weights_one_per_edge_and_nonzero() {
    let src = edit(BASE, "weights", Some("weights = [1.5, 2.0, 3.0]"));
    Case::new(&src, &[]).check(
        "topology.weights",
        8,
        11,
        "topology.weights has 3 entries but topology.edges lists 2 edges; give one weight per edge",
    );
    let src = edit(BASE, "weights", Some("weights = [1.5, 0.0]"));
    Case::new(&src, &[]).check(
        "topology.weights[1]",
        8,
        17,
        "topology.weights[1] is 0; a weight of 0 means no edge",
    );
}

#[test]
fn csv_weight_errors_name_the_file_row_and_column() {
    // Without `edges` the matrix's nonzeros are the edges; weights moves to line 7.
    let src = edits(&[
        ("edges", None),
        ("weights", Some("weights = { csv = \"w.csv\" }")),
    ]);
    let cases = [
        (
            "0,0,0\n1.5,0,0\n0,2x,0\n",
            "w.csv, row 3, column 2: \"2x\" is not a number; write a decimal such as 0.5, -3.25 or 1e-05",
        ),
        ("0,0,0\n1.5,0,0\n", "w.csv has 2 rows, the network has 3 agents"),
        (
            "0,0,0\n1.5,0,0\n0,2,3\n",
            "w.csv, row 3, column 3: a weight on the diagonal (agent 2 hearing itself) is not allowed; write 0",
        ),
    ];
    for (csv, message) in cases {
        Case::new(&src, &[("w.csv", csv)]).check("topology.weights", 7, 11, message);
    }
    // The same matrix without errors certifies: the errors above are the CSV's alone.
    let ok = Case::new(&src, &[("w.csv", "0,0,0\n1.5,0,0\n0,2,0\n")]);
    let out = scalecert()
        .arg("certify")
        .arg(ok.path())
        .output()
        .expect("binary runs");
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_weight_matrix_needs_the_agent_count() {
    let src = edits(&[
        ("agents", None),
        ("edges", None),
        ("weights", Some("weights = { csv = \"w.csv\" }")),
    ]);
    Case::new(&src, &[("w.csv", "0,0,0\n1.5,0,0\n0,2,0\n")]).check(
        "topology.agents",
        4,
        1,
        "topology.weights = { csv = ... } needs topology.agents = N: the matrix is N x N",
    );
}

#[test]
fn a_jacobian_unbounded_over_r_n_is_refused_naming_its_entry() {
    // Van der Pol: d f_2/d x1 = -2 mu x1 x2 - 1 and d f_2/d x2 = mu (1 - x1^2) are unbounded
    // on R^2; the first one met is named, and the hint says what makes it bounded.
    let src = edits(&[
        ("dimension", Some("dimension = 2")),
        (
            "dynamics",
            Some("dynamics = [\"x2\", \"mu*(1-x1^2)*x2 - x1\"]"),
        ),
        ("parameters", Some("parameters = { mu = 1.0 }")),
        ("desired", Some("desired = \"zero\"")),
    ]);
    let case = Case::new(&src, &[]);
    let err = case.cli();
    assert!(
        err.contains("the Jacobian entry d f_2/d x1 = "),
        "the entry is named: {err}"
    );
    assert!(err.contains("of agent 0's dynamics is unbounded"), "{err}");
    assert!(err.contains("all of R^n"), "{err}");
    assert!(err.contains("set agent.state_box"), "{err}");
    // With a state box the same network is bounded and the refusal goes away (certified or
    // not, but not bad input).
    let boxed = edit(&src, "desired", Some("desired = \"zero\"\nstate_box = 0.5"));
    let out = scalecert()
        .arg("certify")
        .arg(Case::new(&boxed, &[]).path())
        .output()
        .expect("binary runs");
    assert_ne!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_ne!(out.status.code(), Some(3));
}

/// Without a state box the Jacobian is enclosed over all of R^n, whatever x*: the spec
/// itself refuses an unbounded entry, at its expression's line and column.
#[test]
fn an_unbounded_jacobian_is_reported_at_its_expression() {
    let src = edits(&[
        ("dimension", Some("dimension = 2")),
        (
            "dynamics",
            Some("dynamics = [\"x2\", \"mu*(1-x1^2)*x2 - x1\"]"),
        ),
        ("parameters", Some("parameters = { mu = 1.0 }")),
        ("desired", Some("desired = \"zero\"")),
    ]);
    let d = spec::parse(&src, "bad.toml", &[]).expect_err("refused");
    assert_eq!(d.0.len(), 1, "{d:?}");
    let diag = &d.0[0];
    assert_eq!(diag.field, "agent.dynamics[1]");
    assert_eq!((diag.line, diag.column), (13, 19));
    assert_eq!(
        diag.message,
        "the Jacobian entry d f_2/d x1 = -(2*x1)*x2 - 1 of agent 0's dynamics is unbounded or undefined on all of R^n (enclosure [-inf, inf]); the certificate needs it bounded"
    );
    assert_eq!(
        diag.hint.as_deref(),
        Some("set agent.state_box to certify locally, where it is bounded")
    );
}
