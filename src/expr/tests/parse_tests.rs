//! Parser: precedence, canonical printing, round trips and error messages.

use super::{config, p, strategy};
use crate::expr::{parse, ParseError, Var, MAX_DEPTH};
use proptest::prelude::*;

fn err(src: &str, allowed: &[Var]) -> ParseError {
    match parse(src, allowed) {
        Ok(e) => panic!("`{src}` parsed as {e}"),
        Err(e) => e,
    }
}

#[test]
fn precedence_and_associativity() {
    // Each value is worked by hand from the grammar's precedence rules.
    let cases = [
        ("1 + 2*3^2", 19.0), // 1 + 2*9
        ("-2^2", -4.0),      // -(2^2)
        ("2^3^2", 512.0),    // 2^(3^2)
        ("2^-1", 0.5),       // exponent may carry a sign
        ("(1 + 2)*3", 9.0),
        ("8/4/2", 1.0),      // (8/4)/2
        ("1 - 2 - 3", -4.0), // (1-2)-3
        ("2*-3", -6.0),
        ("--3", 3.0),
        ("1.5e1 + .5 + 2.", 17.5),
        ("2E+1 - 1e-1*10", 19.0), // 20 - 0.1*10 = 20 - 1 (0.1*10 rounds to 1 exactly)
    ];
    for (src, v) in cases {
        assert_eq!(p(src).eval(0.0, 0.0), v, "{src}");
    }
    assert_eq!(p("x*t - x").eval(3.0, 2.0), 3.0);
    assert_eq!(p("pi").eval(0.0, 0.0), std::f64::consts::PI);
}

#[test]
fn canonical_form() {
    let cases = [
        ("1+x*2", "1 + x*2"),
        ("((x))", "x"),
        ("-(2)", "-2"),
        ("2*(3+x)", "2*(3 + x)"),
        ("(x^2)^3", "(x^2)^3"),
        ("x^(2^3)", "x^2^3"),
        ("(-2)^x", "(-2)^x"),
        ("x - (t - 1)", "x - (t - 1)"),
        ("(x - t) - 1", "x - t - 1"),
        ("-(x*t)", "-(x*t)"),
        ("-x^2", "-x^2"),
        ("0.1 * tanh( x )", "0.1*tanh(x)"),
        ("1e3", "1000"),
        ("x/(t*x)", "x/(t*x)"),
    ];
    for (src, want) in cases {
        assert_eq!(p(src).to_string(), want, "{src}");
    }
}

#[test]
fn inexact_literals_print_verbatim_and_exact_ones_exactly() {
    assert_eq!(p("0.30").to_string(), "0.30");
    // 2^-30 = 9.31322574615478515625e-10 exactly; the shortest form is not exact.
    let tiny = p("9.31322574615478515625e-10");
    assert_eq!(tiny.as_number(), Some(2f64.powi(-30)));
    assert_eq!(tiny.to_string(), "9.31322574615478515625e-10");
}

proptest! {
    #![proptest_config(config(300))]

    /// Display then parse gives back the same tree (and so the same value).
    #[test]
    fn display_parses_back_to_the_same_expression(e in strategy::expr()) {
        let text = e.to_string();
        let back = parse(&text, &[Var::X, Var::T]).map_err(|err| TestCaseError::fail(format!("{text}: {err}")))?;
        prop_assert_eq!(&back, &e, "{}", text);
    }
}

#[test]
fn unknown_function() {
    let e = err("1 + sinn(x)", &[Var::X]);
    assert_eq!((e.offset, e.len), (4, 4));
    assert_eq!(
        e.message,
        "unknown function `sinn`; expected one of sin, cos, tan, exp, log, sqrt, abs, tanh, atan, sinh, cosh, min, max"
    );
}

#[test]
fn missing_parenthesis() {
    let e = err("sin(x", &[Var::X]);
    assert_eq!((e.offset, e.len), (5, 0));
    assert_eq!(
        e.message,
        "expected `)` to close the argument of `sin` at byte 3, found the end of the input"
    );
    let e = err("(x + 1 2", &[Var::X]);
    assert_eq!((e.offset, e.len), (7, 1));
    assert_eq!(
        e.message,
        "expected `)` to close the `(` at byte 0, found `2`"
    );
    let e = err("exp(x, 2)", &[Var::X]);
    assert_eq!(e.offset, 5);
    assert!(
        e.message
            .ends_with("found `,` (only min and max take two arguments; the others take one)"),
        "{}",
        e.message
    );
}

#[test]
fn trailing_garbage() {
    let e = err("x + 1 2", &[Var::X]);
    assert_eq!((e.offset, e.len), (6, 1));
    assert_eq!(
        e.message,
        "unexpected `2` after a complete expression; expected an operator (+ - * / ^) or the end of the input"
    );
    let e = err("x)", &[Var::X]);
    assert_eq!((e.offset, e.message.as_str()), (1, "unmatched `)`"));
}

#[test]
fn empty_input() {
    for src in ["", "   \n"] {
        let e = err(src, &[Var::X]);
        assert_eq!((e.offset, e.len), (0, 0));
        assert_eq!(
            e.message,
            "empty expression; expected a number, a variable, a function call or `(`"
        );
    }
    let e = err("2 *", &[Var::X]);
    assert_eq!(e.offset, 3);
    assert_eq!(
        e.message,
        "expected a number, a variable, a function call or `(`, found the end of the input"
    );
}

#[test]
fn variable_not_allowed() {
    let e = err("x + t", &[Var::X]);
    assert_eq!((e.offset, e.len), (4, 1));
    assert_eq!(
        e.message,
        "variable `t` is not allowed here; the only allowed variable is x"
    );
    let e = err("x", &[]);
    assert_eq!(
        e.message,
        "variable `x` is not allowed here; no variables are allowed here"
    );
    let e = err("y", &[Var::X, Var::T]);
    assert_eq!(
        e.message,
        "unknown name `y`; expected x, t, the constant pi or a function call"
    );
}

#[test]
fn other_lexical_and_naming_errors() {
    let e = err("2 $ 3", &[]);
    assert_eq!(
        (e.offset, e.len, e.message.as_str()),
        (2, 1, "unexpected character `$`")
    );
    let e = err("sin x", &[Var::X]);
    assert_eq!(
        e.message,
        "function `sin` needs its argument in parentheses, e.g. `sin(x)`"
    );
    let e = err("x(1)", &[Var::X]);
    assert_eq!(
        e.message,
        "`x` is not a function; write `x*(...)` to multiply"
    );
    let e = err("1e400", &[]);
    assert_eq!(e.message, "number `1e400` is too large for a double");
    let e = err("1 + .", &[]);
    assert_eq!(
        (e.offset, e.message.as_str()),
        (4, "expected a digit before or after `.`")
    );
}

fn too_deep(e: &ParseError) {
    assert_eq!(
        e.message,
        format!("expression nested too deeply (more than {MAX_DEPTH} levels)")
    );
}

#[test]
fn a_million_nested_parentheses_fail_cleanly() {
    let n = 1_000_000;
    let src = format!("{}x{}", "(".repeat(n), ")".repeat(n));
    let e = err(&src, &[Var::X]);
    too_deep(&e);
    // Levels 1..=200 are the top expression and the first 199 parentheses; the parenthesis
    // at byte 199 opens level 201, whose first token is the `(` at byte 200.
    assert_eq!(e.offset, 200);
}

#[test]
fn long_flat_chains_and_towers_fail_cleanly() {
    let n = 1_000_000;
    // "1+1+...": a flat sum is built balanced, so its depth is no limit; its length is.
    let e = err(&format!("1{}", "+1".repeat(n)), &[]);
    assert_eq!(
        e.message,
        "expression too long (more than 100000 tokens); write it more compactly"
    );
    assert_eq!(e.offset, 100_000);
    assert!(parse(&format!("1{}", "+1".repeat(10_000)), &[]).is_ok());
    // "1*1*...": a product chain is left-deep; the 200th `*` (byte 399) makes it 201 deep.
    let e = err(&format!("1{}", "*1".repeat(n / 100)), &[]);
    too_deep(&e);
    assert_eq!(e.offset, 399);
    // "x^x^...": each exponent is one level of recursion; the 200th `^` is level 201.
    let e = err(&format!("x{}", "^x".repeat(n / 100)), &[Var::X]);
    too_deep(&e);
    assert_eq!(e.offset, 399);
    too_deep(&err(&format!("{}x", "-".repeat(n / 100)), &[Var::X]));
    too_deep(&err(
        &format!("{}x{}", "sin(".repeat(n / 100), ")".repeat(n / 100)),
        &[Var::X],
    ));
    // Just inside the limit parses: 199 nested parentheses plus the top level.
    let ok = format!(
        "{}x{}",
        "(".repeat(MAX_DEPTH - 1),
        ")".repeat(MAX_DEPTH - 1)
    );
    assert!(parse(&ok, &[Var::X]).is_ok());
}
