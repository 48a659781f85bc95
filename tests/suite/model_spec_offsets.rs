//! `[simulation] offsets`: initial deviations of the history. Valid lists parse sorted by
//! agent; every bad entry is reported with its exact message, field, line and column
//! (1-based, counted by hand from the source line shown in each case).

use crate::util::spec_cases::*;
use scalecert::spec::{parse, Override};

/// `base()` (12 agents: 2 circles, dimension 2; 9 lines) with a `[simulation]` table on
/// line 10 and `line` on line 11.
fn with_simulation(line: &str) -> String {
    base() + "[simulation]\n" + line + "\n"
}

#[test]
fn offsets_default_to_none() {
    let spec = parse(&base(), "test.toml", &[]).expect("base is valid");
    assert!(spec.simulation.offsets.is_empty());
}

#[test]
fn offsets_parse_sorted_by_agent() {
    let src = with_simulation(
        "offsets = [{ agent = 3, value = [0.1, 0.0] }, { agent = 1, value = [0, -0.25] }]",
    );
    let spec = parse(&src, "test.toml", &[]).expect("valid offsets");
    assert_eq!(
        spec.simulation.offsets,
        vec![(1, vec![0.0, -0.25]), (3, vec![0.1, 0.0])]
    );
}

#[test]
fn offsets_as_an_array_of_tables_are_the_same() {
    let src = base() + "[[simulation.offsets]]\nagent = 11\nvalue = [1, 2]\n";
    let spec = parse(&src, "test.toml", &[]).expect("valid offsets");
    assert_eq!(spec.simulation.offsets, vec![(11, vec![1.0, 2.0])]);
}

#[test]
fn offsets_can_be_set_from_the_command_line() {
    let ov: Override = "simulation.offsets=[{agent=0,value=[0.5,0.5]}]"
        .parse()
        .expect("KEY=VALUE");
    let spec = parse(&base(), "test.toml", &[ov]).expect("valid override");
    assert_eq!(spec.simulation.offsets, vec![(0, vec![0.5, 0.5])]);
}

#[test]
fn offset_agent_out_of_range() {
    // `offsets = [{ agent = 12, ...`: `12` starts at column 22.
    let d = only(&with_simulation(
        "offsets = [{ agent = 12, value = [0.1, 0.0] }]",
    ));
    check(
        &d,
        "simulation.offsets[0].agent",
        11,
        22,
        "agent 12 does not exist; agents are 0..=11",
    );
}

#[test]
fn offset_agent_negative() {
    let d = only(&with_simulation(
        "offsets = [{ agent = -1, value = [0.1, 0.0] }]",
    ));
    check(
        &d,
        "simulation.offsets[0].agent",
        11,
        22,
        "simulation.offsets[0].agent must be an agent index >= 0, found -1",
    );
}

#[test]
fn offset_of_the_wrong_length() {
    // `offsets = [{ agent = 3, value = [0.1] }]`: `[0.1]` starts at column 33.
    let d = only(&with_simulation("offsets = [{ agent = 3, value = [0.1] }]"));
    check(
        &d,
        "simulation.offsets[0].value",
        11,
        33,
        "simulation.offsets[0].value must have dimension = 2 entries, found 1",
    );
}

#[test]
fn two_offsets_for_one_agent() {
    // The second `agent = 3` has its `3` at column 57.
    let d = only(&with_simulation(
        "offsets = [{ agent = 3, value = [0.1, 0.0] }, { agent = 3, value = [0.0, 0.1] }]",
    ));
    check(
        &d,
        "simulation.offsets[1].agent",
        11,
        57,
        "agent 3 already has an offset (simulation.offsets[0])",
    );
}

#[test]
fn non_finite_offset() {
    // `inf` at column 34.
    let d = only(&with_simulation(
        "offsets = [{ agent = 3, value = [inf, 0.0] }]",
    ));
    check(
        &d,
        "simulation.offsets[0].value[0]",
        11,
        34,
        "simulation.offsets[0].value[0] is inf; numbers in a spec must be finite",
    );
}

#[test]
fn unknown_field_in_an_offset_and_the_missing_value() {
    // `valu` at column 25; the missing `value` is reported at the table's `{`, column 12.
    let d = errors(&with_simulation(
        "offsets = [{ agent = 3, valu = [0.1, 0.0] }]",
    ));
    assert_eq!(d.len(), 2, "{d:#?}");
    check(
        &d[0],
        "simulation.offsets[0].value",
        11,
        12,
        "missing field `value` in simulation.offsets",
    );
    check(
        &d[1],
        "simulation.offsets[0].valu",
        11,
        25,
        "unknown field `valu` in simulation.offsets; did you mean `value`?",
    );
    assert_eq!(d[1].hint.as_deref(), Some("valid fields: agent, value"));
}

#[test]
fn offsets_of_the_wrong_type() {
    let d = only(&with_simulation("offsets = 3"));
    check(
        &d,
        "simulation.offsets",
        11,
        11,
        "simulation.offsets must be an array of tables { agent = i, value = [...] }, found an integer",
    );
    let d = only(&with_simulation("offsets = [3]"));
    check(
        &d,
        "simulation.offsets[0]",
        11,
        12,
        "simulation.offsets[0] must be a table { agent = i, value = [...] }, found an integer",
    );
}

#[test]
fn unknown_simulation_field_lists_offsets_as_valid() {
    let d = only(&with_simulation("ofsets = []"));
    check(
        &d,
        "simulation.ofsets",
        11,
        1,
        "unknown field `ofsets` in [simulation]; did you mean `offsets`?",
    );
    assert_eq!(
        d.hint.as_deref(),
        Some("valid fields: horizon, leader_velocity, rtol, offsets")
    );
}
