//! Bad specs: each case checks the exact message, the field, the line and the column
//! (1-based, counted by hand from the source shown).

use crate::util::spec_cases::*;
use scalecert::spec::parse;

#[test]
fn the_base_spec_is_valid() {
    assert!(parse(&base(), "test.toml", &[]).is_ok());
}

#[test]
fn malformed_toml_reports_the_parser_message_and_position() {
    let src = include_str!("../fixtures/spec/malformed.toml");
    let d = only(src);
    // Line 3 is `circles = [1, 2`; the array is still open when the file ends.
    assert!(d.message.starts_with("unclosed array"), "{}", d.message);
    assert_eq!(d.field, "");
    assert_eq!(d.line, 3);
    // Column 16 is just past `2`, where `]` was expected.
    assert_eq!(d.column, 16);
}

#[test]
fn malformed_toml_duplicate_key() {
    let src = base() + "delay = 0.5\n";
    let d = only(&src);
    // Line 10 is the second `delay`.
    check(&d, "", 10, 1, "duplicate key");
}

#[test]
fn unknown_field_suggests_the_nearest_name_and_lists_the_valid_ones() {
    let src = with_line("delayed_gains", "delayed_gain = [0.321, 0.436, 0.213]");
    let d = errors(&src);
    assert_eq!(d.len(), 2, "{d:#?}");
    // The missing required field is reported at the table header, line 5.
    check(
        &d[0],
        "protocol.delayed_gains",
        5,
        1,
        "missing field `delayed_gains` in [protocol]",
    );
    assert_eq!(
        d[0].hint.as_deref(),
        Some("delayed_gains = [c_0, ..., c_q], q + 1 = 3 numbers (c_0..c_2)")
    );
    check(
        &d[1],
        "protocol.delayed_gain",
        8,
        1,
        "unknown field `delayed_gain` in [protocol]; did you mean `delayed_gains`?",
    );
    assert_eq!(
        d[1].hint.as_deref(),
        Some("valid fields: layers, delay, leader_gains, delayed_gains, instant_gains, coupling, coupling_form")
    );
}

#[test]
fn unknown_field_without_a_near_name_has_no_suggestion() {
    let src = base() + "wobble = 1\n";
    let d = only(&src);
    check(
        &d,
        "protocol.wobble",
        10,
        1,
        "unknown field `wobble` in [protocol]",
    );
}

#[test]
fn unknown_top_level_table() {
    let src = base() + "[simulaton]\nhorizon = 5.0\n";
    let d = only(&src);
    // `[simulaton]` is line 10; the key starts after `[`.
    check(
        &d,
        "simulaton",
        10,
        2,
        "unknown field `simulaton` at the top level; did you mean `simulation`?",
    );
}

#[test]
fn wrong_type_names_the_expected_type() {
    let d = only(&with_line("circles", "circles = \"two\""));
    check(
        &d,
        "topology.circles",
        3,
        11,
        "topology.circles must be an integer >= 1, found a string",
    );
    let d = only(&with_line("leader_gains", "leader_gains = 1.5"));
    check(
        &d,
        "protocol.leader_gains",
        7,
        16,
        "protocol.leader_gains must be an array of numbers, found a float",
    );
    let d = only(&with_line("circles", "circles = 2.0"));
    check(
        &d,
        "topology.circles",
        3,
        11,
        "topology.circles must be an integer >= 1, found a float",
    );
}

#[test]
fn negative_delay() {
    let d = only(&with_line("delay =", "delay = -0.3"));
    check(
        &d,
        "protocol.delay",
        6,
        9,
        "protocol.delay must be >= 0, found -0.3",
    );
    assert_eq!(
        d.hint.as_deref(),
        Some("a delay is a number of seconds >= 0, or { expr = \"...\", max = ... }")
    );
}

#[test]
fn gains_of_the_wrong_length() {
    let d = only(&with_line("leader_gains", "leader_gains = [1.0, 2.0]"));
    check(
        &d,
        "protocol.leader_gains",
        7,
        16,
        "protocol.leader_gains must have q + 1 = 3 numbers (a_0..a_2), found 2",
    );
    assert_eq!(d.hint.as_deref(), Some("protocol.layers = 2 sets q"));
    let src = base() + "instant_gains = [0.0]\n";
    let d = only(&src);
    check(
        &d,
        "protocol.instant_gains",
        10,
        17,
        "protocol.instant_gains must have q + 1 = 3 numbers (b_0..b_2), found 1",
    );
}

#[test]
fn coupling_that_does_not_parse_points_inside_the_string() {
    let d = only(&with_line("coupling", "coupling = \"tanh(0.1*)\""));
    assert!(
        d.message
            .starts_with("protocol.coupling is not a valid expression: "),
        "{}",
        d.message
    );
    // The string starts at column 12 (its quote); `)` is character 10 of `tanh(0.1*)`, so
    // column 12 + 1 + 9 = 22.
    assert_eq!(
        (d.field.as_str(), d.line, d.column),
        ("protocol.coupling", 9, 22)
    );
}

#[test]
fn coupling_in_t_is_rejected_at_the_t() {
    let d = only(&with_line("coupling", "coupling = \"sin(t)\""));
    assert!(d
        .message
        .starts_with("protocol.coupling is not a valid expression: "));
    // `t` is character 5 of `sin(t)`: column 12 + 1 + 4 = 17.
    assert_eq!((d.line, d.column), (9, 17));
}

#[test]
fn coupling_with_unbounded_slope_over_r() {
    let d = only(&with_line("coupling", "coupling = \"x^3\""));
    // psi' = 3 x^2 has enclosure [0, inf] over R.
    check(
        &d,
        "protocol.coupling",
        9,
        12,
        "coupling `x^3` has unbounded slope over all of R (enclosure [0, inf]); set certificate.coupling_box or use a bounded coupling such as tanh",
    );
}

#[test]
fn coupling_with_cubic_slope_is_accepted_on_a_box() {
    let src = with_line("coupling", "coupling = \"x^3\"") + "[certificate]\ncoupling_box = 5.0\n";
    let spec = parse(&src, "test.toml", &[]).expect("x^3 has bounded slope on [-5, 5]");
    assert_eq!(spec.certificate.coupling_box, Some(5.0));
}

#[test]
fn coupling_that_does_not_vanish_at_zero_is_valid_input() {
    // psi(0) = 0 is condition C1: the certifier reports it as not certified (exit 1).
    let spec = parse(
        &with_line("coupling", "coupling = \"x + 1\""),
        "test.toml",
        &[],
    );
    assert!(spec.is_ok());
}

#[test]
fn nan_and_inf_are_rejected_wherever_they_are() {
    let src = with_line("delay =", "delay = nan").replace("1.536", "-inf");
    let d = errors(&src);
    assert_eq!(d.len(), 2, "{d:#?}");
    check(
        &d[0],
        "protocol.delay",
        6,
        9,
        "protocol.delay is NaN; numbers in a spec must be finite",
    );
    // `leader_gains = [1.4342, -inf, 0.4937]`: `-inf` starts at column 25.
    check(
        &d[1],
        "protocol.leader_gains[1]",
        7,
        25,
        "protocol.leader_gains[1] is -inf; numbers in a spec must be finite",
    );
}

#[test]
fn infinite_norm_written_as_a_float_gets_a_hint() {
    let src = base() + "[certificate]\nnorm = inf\n";
    let d = only(&src);
    check(
        &d,
        "certificate.norm",
        11,
        8,
        "certificate.norm is inf; numbers in a spec must be finite",
    );
    assert_eq!(
        d.hint.as_deref(),
        Some("write norm = \"inf\" (a string) for the infinity norm")
    );
}

#[test]
fn two_errors_in_different_tables_are_both_reported() {
    let d = errors(include_str!("../fixtures/spec/two_errors.toml"));
    assert_eq!(d.len(), 3, "{d:#?}");
    check(
        &d[0],
        "topology.agents",
        5,
        10,
        "topology.agents must be an integer >= 3, found a string",
    );
    check(
        &d[1],
        "protocol.delayed_gains",
        7,
        1,
        "missing field `delayed_gains` in [protocol]",
    );
    check(
        &d[2],
        "protocol.delayed_gain",
        10,
        1,
        "unknown field `delayed_gain` in [protocol]; did you mean `delayed_gains`?",
    );
}

#[test]
fn delay_expression_outside_its_bound() {
    let d = only(&with_line(
        "delay =",
        "delay = { expr = \"0.1 + 0.2*sin(t)\", max = 0.2 }",
    ));
    assert_eq!(d.field, "protocol.delay.expr");
    assert_eq!((d.line, d.column), (6, 18));
    // 0.1 + 0.2 sin(t) ranges over [-0.1, 0.3]; the enclosure is that up to rounding.
    let prefix = "delay `0.1 + 0.2*sin(t)` is not shown to stay in [0, 0.2] for t >= 0: its enclosure over t in [0, inf] is [-0.1";
    assert!(d.message.starts_with(prefix), "{}", d.message);
}

#[test]
fn delay_expression_in_x_is_rejected() {
    let d = only(&with_line("delay =", "delay = { expr = \"x\", max = 1 }"));
    assert!(d
        .message
        .starts_with("protocol.delay.expr is not a valid expression: "));
    assert_eq!((d.line, d.column), (6, 19));
}

#[test]
fn delay_table_missing_max_and_with_a_typo() {
    let d = errors(&with_line(
        "delay =",
        "delay = { expr = \"0.1\", maxx = 1 }",
    ));
    assert_eq!(d.len(), 2, "{d:#?}");
    check(
        &d[0],
        "protocol.delay.max",
        6,
        9,
        "missing field `max` in protocol.delay",
    );
    check(
        &d[1],
        "protocol.delay.maxx",
        6,
        25,
        "unknown field `maxx` in protocol.delay; did you mean `max`?",
    );
}

#[test]
fn disturbance_errors() {
    let src = base()
        + "[[disturbance]]\nagent = 12\npolynomial = [[0.1, 0.2, 0.3]]\nresidual = [\"sin(x)\", \"0\"]\n";
    let d = errors(&src);
    assert_eq!(d.len(), 3, "{d:#?}");
    check(
        &d[0],
        "disturbance[0].agent",
        11,
        9,
        "agent 12 does not exist; agents are 0..=11",
    );
    check(
        &d[1],
        "disturbance[0].polynomial[0]",
        12,
        15,
        "disturbance[0].polynomial[0] must have dimension = 2 entries (dbar_0), found 3",
    );
    assert!(d[2]
        .message
        .starts_with("disturbance[0].residual[0] is not a valid expression: "));
    // `residual = ["sin(x)", "0"]`: the string starts at column 13, `x` is its 5th character.
    assert_eq!((d[2].line, d[2].column), (13, 18));
}

#[test]
fn disturbance_as_a_plain_table() {
    let src = base() + "[disturbance]\nagent = 0\n";
    let d = only(&src);
    check(
        &d,
        "disturbance",
        10,
        1,
        "disturbance must be an array of tables ([[disturbance]]), found a table",
    );
}

#[test]
fn agent_model_errors() {
    let src = base() + "[agent]\nhand_offset = 0.2\n";
    check(
        &only(&src),
        "agent.hand_offset",
        11,
        1,
        "agent.hand_offset applies only to model = \"unicycle\"",
    );
    let src = base() + "[agent]\nmodel = \"unicycle\"\nhand_offset = 0\n";
    check(
        &only(&src),
        "agent.hand_offset",
        12,
        15,
        "agent.hand_offset must be > 0 (metres), found 0",
    );
    let src = "dimension = 3\n".to_string() + &base() + "[agent]\nmodel = \"unicycle\"\n";
    check(
        &only(&src),
        "agent.model",
        12,
        9,
        "agent.model = \"unicycle\" moves in the plane and needs dimension = 2, found 3",
    );
}

#[test]
fn certificate_errors() {
    let src = base()
        + "[certificate]\nnorm = 3\ntransform = [1.0]\nobjective = \"speed\"\ncoupling_box = -1\n";
    let d = errors(&src);
    assert_eq!(d.len(), 4, "{d:#?}");
    check(
        &d[0],
        "certificate.norm",
        11,
        8,
        "certificate.norm must be 1, 2 or \"inf\", found 3",
    );
    check(
        &d[1],
        "certificate.transform",
        12,
        13,
        "certificate.transform must have q = 2 numbers (alpha_1..alpha_2), found 1",
    );
    check(
        &d[2],
        "certificate.objective",
        13,
        13,
        "certificate.objective must be one of \"gain\", \"margin\", \"rate\", found \"speed\"",
    );
    check(
        &d[3],
        "certificate.coupling_box",
        14,
        16,
        "certificate.coupling_box must be > 0, found -1",
    );
}

#[test]
fn simulation_and_design_errors() {
    let src = base()
        + "[simulation]\nhorizon = 0\nleader_velocity = [1.0]\nrtol = 1.0\n[design]\nfree = [\"leader\", \"leader\"]\nbounds = [2.0, 1.0]\n";
    let d = errors(&src);
    assert_eq!(d.len(), 5, "{d:#?}");
    check(
        &d[0],
        "simulation.horizon",
        11,
        11,
        "simulation.horizon must be > 0 (seconds), found 0",
    );
    check(
        &d[1],
        "simulation.leader_velocity",
        12,
        19,
        "simulation.leader_velocity must have dimension = 2 entries, found 1",
    );
    check(
        &d[2],
        "simulation.rtol",
        13,
        8,
        "simulation.rtol must be in (0, 1), found 1",
    );
    check(
        &d[3],
        "design.free[1]",
        15,
        19,
        "design.free lists the same gain vector twice",
    );
    check(
        &d[4],
        "design.bounds",
        16,
        10,
        "design.bounds [2, 1] has lo > hi",
    );
}

#[test]
fn missing_tables_point_at_the_top_of_the_file() {
    let d = errors("name = \"x\"\n");
    assert_eq!(d.len(), 2, "{d:#?}");
    check(&d[0], "topology", 1, 1, "missing table [topology]");
    check(&d[1], "protocol", 1, 1, "missing table [protocol]");
}

#[test]
fn display_lists_every_error_without_source_lines() {
    let diags = parse(&with_line("delay =", "delay = -0.3"), "seed.toml", &[]).expect_err("bad");
    let expected =
        "error: protocol.delay must be >= 0, found -0.3\n --> seed.toml:6:9 (protocol.delay)\n  \
        = help: a delay is a number of seconds >= 0, or { expr = \"...\", max = ... }\n";
    assert_eq!(diags.to_string(), expected);
}

/// `[report] font`: "sans" (the default) or "serif"; anything else, or an unknown field, is
/// named with its line and column and what would be valid.
#[test]
fn report_font_choices_and_errors() {
    let ok = |extra: &str| {
        scalecert::spec::parse(&(base() + extra), "test.toml", &[])
            .expect("valid")
            .report
            .font
    };
    use scalecert::spec::FigureFont;
    assert_eq!(ok(""), FigureFont::Sans);
    assert_eq!(ok("[report]\nfont = \"sans\"\n"), FigureFont::Sans);
    assert_eq!(ok("[report]\nfont = \"serif\"\n"), FigureFont::Serif);
    let d = errors(&(base() + "[report]\nfont = \"times\"\nsize = 9\n"));
    assert_eq!(d.len(), 2, "{d:#?}");
    check(
        &d[0],
        "report.font",
        11,
        8,
        "report.font must be one of \"sans\", \"serif\", found \"times\"",
    );
    check(
        &d[1],
        "report.size",
        12,
        1,
        "unknown field `size` in [report]",
    );
}
