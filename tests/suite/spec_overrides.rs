//! `--set KEY=VALUE` overrides that go wrong: each error names the override and points at
//! its column within `KEY=VALUE`.

use crate::util::spec_cases::*;
use scalecert::spec::{parse, Origin, Override};

#[test]
fn bad_override_value_points_at_the_override() {
    let d = errors_with(&base(), &["protocol.delay=-0.5"]);
    assert_eq!(d.len(), 1, "{d:#?}");
    // In `protocol.delay=-0.5` the value starts at column 16.
    check(
        &d[0],
        "protocol.delay",
        1,
        16,
        "protocol.delay must be >= 0, found -0.5",
    );
    assert_eq!(
        d[0].origin,
        Origin::Override {
            index: 0,
            text: "protocol.delay=-0.5".into()
        }
    );
}

#[test]
fn unknown_override_key_is_named_with_a_suggestion() {
    let src = base();
    let ovs = vec![Override {
        key: "protocol.dealy".into(),
        value: "0.5".into(),
    }];
    let diags = parse(&src, "test.toml", &ovs).expect_err("unknown key");
    assert_eq!(diags.0.len(), 1);
    check(
        &diags.0[0],
        "protocol.dealy",
        1,
        10,
        "unknown field `dealy` in [protocol]; did you mean `delay`?",
    );
    let expected = "error: --set protocol.dealy=0.5: unknown field `dealy` in [protocol]; did you mean `delay`?\n \
        --> --set:1:10 (protocol.dealy)\n  |\n1 | protocol.dealy=0.5\n  |          ^^^^^\n  \
        = help: valid fields: layers, delay, leader_gains, delayed_gains, instant_gains, coupling, coupling_form\n";
    assert_eq!(diags.render("test.toml", &src), expected);
}

#[test]
fn unparsable_override_value() {
    let d = errors_with(&base(), &["agent.model=unicycle"]);
    assert_eq!(d.len(), 1, "{d:#?}");
    assert!(
        d[0].message
            .starts_with("cannot read `unicycle` as a TOML value: "),
        "{}",
        d[0].message
    );
    assert_eq!((d[0].line, d[0].column), (1, 13));
    assert_eq!(
        d[0].hint.as_deref(),
        Some("TOML strings need quotes: --set 'agent.model=\"unicycle\"'")
    );
}

#[test]
fn override_through_a_number() {
    let d = errors_with(&base(), &["protocol.delay.expr=\"t\""]);
    check(
        &d[0],
        "protocol.delay.expr",
        1,
        16,
        "`protocol.delay` is a float, which has no field `expr`",
    );
}

#[test]
fn override_of_a_bad_path() {
    let d = errors_with(&base(), &["protocol..delay=1"]);
    check(
        &d[0],
        "protocol..delay",
        1,
        10,
        "`protocol..delay` is not a dotted field path",
    );
    let d = errors_with(&base(), &["disturbance.0.agent=1"]);
    // The base spec has no [[disturbance]], so there is no entry 0 to set.
    check(
        &d[0],
        "disturbance",
        1,
        1,
        "`disturbance` is not in the spec, so it has no entry 0",
    );
}

#[test]
fn override_errors_stop_before_validation() {
    // The file's own error (negative delay) is not reported while an override is broken.
    let src = with_line("delay =", "delay = -1");
    let d = errors_with(&src, &["protocol.layers=[1"]);
    assert_eq!(d.len(), 1, "{d:#?}");
    assert!(matches!(d[0].origin, Origin::Override { index: 0, .. }));
}
