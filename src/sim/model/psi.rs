//! The coupling function psi, specialised once: the common forms psi(x) = k x and
//! psi(x) = tanh(k x) become direct closures, anything else runs the compiled program.

use crate::expr::{Compiled, Expr};

/// Points where a recognised form must agree bit for bit with the compiled program before it
/// replaces it: both signs, tiny, moderate and saturating arguments, and 0.
const PROBES: [f64; 11] = [
    -40.0, -7.3, -1.0, -0.37, -1e-3, 0.0, 2e-4, 0.5, 1.0, 3.1, 55.5,
];

/// psi, in the fastest form that gives the same values as [`Compiled::eval`].
#[derive(Clone, Debug)]
pub(super) enum Psi {
    /// psi(x) = k x.
    Linear(f64),
    /// psi(x) = tanh(k x).
    Tanh(f64),
    /// Any other expression in x.
    General(Compiled),
}

impl Psi {
    /// Recognises `x`, `k*x`, `x*k`, `tanh(x)`, `tanh(k*x)` and `tanh(x*k)` from the canonical
    /// text of `psi`, then checks the direct form against the compiled program at [`PROBES`]
    /// (bitwise, so the simulation does not depend on which path ran).
    pub(super) fn new(psi: &Expr) -> Psi {
        let compiled = psi.compile();
        let text = psi.to_string();
        let candidate = match text.strip_prefix("tanh(").and_then(|s| s.strip_suffix(')')) {
            Some(inner) => slope(inner).map(Psi::Tanh),
            None => slope(&text).map(Psi::Linear),
        };
        match candidate {
            Some(direct)
                if PROBES
                    .iter()
                    .all(|&x| same(direct.eval(x), compiled.eval(x, 0.0))) =>
            {
                direct
            }
            _ => Psi::General(compiled),
        }
    }

    /// psi(x).
    #[inline]
    pub(super) fn eval(&self, x: f64) -> f64 {
        match self {
            Psi::Linear(k) => k * x,
            Psi::Tanh(k) => core_math::tanh(k * x),
            Psi::General(c) => c.eval(x, 0.0),
        }
    }

    /// Which form was chosen, for tests and diagnostics: "linear", "tanh" or "general".
    pub(super) fn form(&self) -> &'static str {
        match self {
            Psi::Linear(_) => "linear",
            Psi::Tanh(_) => "tanh",
            Psi::General(_) => "general",
        }
    }
}

/// k from `x`, `k*x` or `x*k` (k a plain number).
fn slope(text: &str) -> Option<f64> {
    if text == "x" {
        return Some(1.0);
    }
    let k = text
        .strip_suffix("*x")
        .or_else(|| text.strip_prefix("x*"))?;
    k.parse::<f64>().ok().filter(|k| k.is_finite())
}

/// Bitwise equality (NaNs with the same payload count as equal).
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::{parse, Var};

    fn form(src: &str) -> &'static str {
        Psi::new(&parse(src, &[Var::X]).expect("valid")).form()
    }

    #[test]
    fn recognises_the_common_forms() {
        assert_eq!(form("x"), "linear");
        assert_eq!(form("0.5*x"), "linear");
        assert_eq!(form("x*3"), "linear");
        assert_eq!(form("tanh(x)"), "tanh");
        assert_eq!(form("tanh(0.1*x)"), "tanh");
        assert_eq!(form("tanh(x*2.5)"), "tanh");
    }

    #[test]
    fn everything_else_is_general() {
        assert_eq!(form("x + 0.1*x^3"), "general");
        assert_eq!(form("pi*x"), "general");
        assert_eq!(form("tanh(0.1*x) + x"), "general");
        assert_eq!(form("2*tanh(x)"), "general");
        assert_eq!(form("sin(x)"), "general");
    }

    #[test]
    fn direct_forms_agree_with_the_compiled_program() {
        for src in ["x", "0.1*x", "tanh(0.1*x)", "tanh(x*7)", "x + x^3"] {
            let e = parse(src, &[Var::X]).expect("valid");
            let psi = Psi::new(&e);
            for k in -200..=200 {
                let x = f64::from(k) * 0.173;
                assert_eq!(
                    psi.eval(x).to_bits(),
                    e.eval(x, 0.0).to_bits(),
                    "{src} at {x}"
                );
            }
        }
    }
}
