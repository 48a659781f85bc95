//! The verdict of Proposition 1 from the evidence: C1 decided exactly, then C2 and C3 from
//! the rigorous evaluation at the chosen transform. It is the one place that says
//! "certified"; [`decide`] names the first condition that fails, or why none could be
//! decided.

use super::evaluate::{positive, Evaluation, Problem};
use crate::expr::Expr;
use crate::interval::Interval;
use crate::measure::MeasureError;
use crate::network::AgentClass;
use crate::numfmt::{self, Rounding};

/// C1, psi(0) = 0, decided in interval arithmetic. The offsets delta are derived from the
/// desired positions, so x* makes every coupling argument zero and C1 reduces to psi(0) = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum C1 {
    /// psi(0) evaluates to exactly 0.
    Holds,
    /// psi(0) != 0, proven: |psi(0)| >= `at_least`.
    Fails { at_least: f64 },
    /// The enclosure of psi(0) holds 0 and other values, or psi(0) cannot be evaluated:
    /// |psi(0)| <= `at_most` (+inf when it cannot be evaluated).
    Undecided { at_most: f64 },
}

impl C1 {
    /// C1 for the coupling psi.
    pub fn of(psi: &Expr) -> C1 {
        match psi.eval_interval(Interval::ZERO, Interval::ZERO) {
            Ok(v) if v.is_point() && v.contains(0.0) => C1::Holds,
            Ok(v) if !v.contains(0.0) => C1::Fails { at_least: v.mig() },
            Ok(v) => C1::Undecided { at_most: v.mag() },
            Err(_) => C1::Undecided {
                at_most: f64::INFINITY,
            },
        }
    }

    /// Whether C1 is proven to hold.
    pub fn holds(self) -> bool {
        self == C1::Holds
    }

    /// The bound on |psi(0)| that decided it (0 when it holds).
    pub fn value(self) -> f64 {
        match self {
            C1::Holds => 0.0,
            C1::Fails { at_least } => at_least,
            C1::Undecided { at_most } => at_most,
        }
    }
}

/// Which condition of Proposition 1 failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Condition {
    C1,
    C2,
    C3,
}

impl Condition {
    pub fn name(self) -> &'static str {
        match self {
            Condition::C1 => "C1",
            Condition::C2 => "C2",
            Condition::C3 => "C3",
        }
    }
}

/// Evidence of a failed condition.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    pub condition: Condition,
    /// The first agent of the worst class in this instance, if the class occurs in it.
    pub agent: Option<usize>,
    pub class: Option<AgentClass>,
    /// By how much the condition is violated (>= 0).
    pub amount: f64,
    pub message: String,
}

/// The outcome of a certification.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    Certified,
    NotCertified { failing: Failure },
    Inconclusive { reason: String },
}

/// What the verdict is decided from.
pub(super) struct Evidence<'a> {
    pub problem: &'a Problem,
    /// The rigorous (upper-bound) evaluation at the chosen transform.
    pub rigorous: &'a Result<Evaluation, MeasureError>,
    /// The floating-point evaluation there, to tell a margin within rounding of zero.
    pub approx: Option<&'a Evaluation>,
    pub c1: C1,
    /// The first agent of entry k of the problem's classes.
    pub first_agent: &'a dyn Fn(usize) -> Option<usize>,
    /// B of the search box [-B, B]^q.
    pub transform_box: f64,
    /// A class that fails C2 for every transform of the search box on its own.
    pub culprit: Option<AgentClass>,
    /// C2 fails at the best transform, but some transform makes C2 alone hold: the delayed
    /// couplings (C3) are what fails.
    pub c2_fixable: bool,
    /// Whether the transform search proved that no transform in the box certifies (`None`:
    /// no search ran).
    pub search_proved_none: Option<bool>,
    /// Why the desired solution (a computed equilibrium) is not verified, if it is not.
    pub unverified: Option<String>,
}

/// The verdict: inconclusive when the rigorous bounds could not be computed or C1 not
/// decided, not certified naming the first failing condition, else certified.
pub(super) fn decide(e: &Evidence<'_>) -> Verdict {
    if let Some(why) = &e.unverified {
        return Verdict::Inconclusive {
            reason: format!(
                "the equilibrium could not be verified ({why}), so nothing is certified on top of it"
            ),
        };
    }
    let ev = match e.rigorous {
        Ok(ev) => ev,
        Err(err) => {
            return Verdict::Inconclusive {
                reason: format!("a verified bound could not be computed: {err}"),
            }
        }
    };
    // With a per-agent eta every link's norm is weighed by eta_j / eta_i.
    let ratio = if e.problem.eta().is_some() {
        "(eta_j / eta_i) "
    } else {
        ""
    };
    if let C1::Undecided { at_most } = e.c1 {
        Verdict::Inconclusive {
            reason: format!(
                "C1: psi(0) = 0 could not be decided in interval arithmetic (|psi(0)| <= {})",
                numfmt::upper(at_most)
            ),
        }
    } else if let C1::Fails { at_least } = e.c1 {
        Verdict::NotCertified {
            failing: Failure {
                condition: Condition::C1,
                agent: None,
                class: None,
                amount: at_least,
                message: format!("C1 fails: psi(0) != 0 (|psi(0)| >= {}), so the desired positions are not an equilibrium of the couplings", numfmt::lower(at_least)),
            },
        }
    } else if !positive(ev.sigma_bar()) && !e.c2_fixable {
        let k = e
            .culprit
            .and_then(|c| e.problem.classes.iter().position(|x| *x == c))
            .unwrap_or(ev.c2_worst);
        let cl = e.problem.classes[k];
        let agent = (e.first_agent)(k);
        let value = ev.c2[k].value;
        let why = if e.culprit.is_some() {
            format!(
                "; no transform in [-{0}, {0}]^q makes it negative for this agent alone (proven)",
                e.transform_box
            )
        } else {
            String::new()
        };
        Verdict::NotCertified {
            failing: Failure {
                condition: Condition::C2,
                agent,
                class: Some(cl),
                amount: value,
                message: format!(
                    "C2 fails at {}: mu_{}(T_i A_bar_ii T_i^-1) + sum_j {ratio}||T_i A_bar_ij T_j^-1|| = {} >= 0, so no sigma_bar > 0 exists (exceeds by {}){why}",
                    agent_text(agent, &cl), e.problem.norm.as_str(), table_upper(value), table_upper(value)
                ),
            },
        }
    } else if !positive(ev.margin()) {
        let cl = e.problem.classes[ev.c3_worst];
        let agent = (e.first_agent)(ev.c3_worst);
        let approx_margin = e.approx.map_or(f64::NAN, |a| a.margin());
        if approx_margin > 0.0 && approx_margin < 1e-12 * ev.sigma_bar().abs().max(1.0) {
            Verdict::Inconclusive {
                reason: format!("the margin sigma_bar - sigma_under ~ {approx_margin:e} is within rounding error of zero"),
            }
        } else {
            Verdict::NotCertified {
                failing: Failure {
                    condition: Condition::C3,
                    agent,
                    class: Some(cl),
                    amount: ev.sigma_under() - ev.sigma_bar(),
                    message: format!(
                        "C3 fails at {}: sum_j {ratio}||T_i B_bar_ij T_j^-1||_{} = {} >= sigma_bar = {} (exceeds by {}){}",
                        agent_text(agent, &cl),
                        e.problem.norm.as_str(),
                        table_upper(ev.sigma_under()),
                        numfmt::format(ev.sigma_bar(), TABLE_DIGITS, Rounding::Down),
                        numfmt::format(ev.sigma_under() - ev.sigma_bar(), TABLE_DIGITS, Rounding::Nearest),
                        match (e.c2_fixable, e.search_proved_none) {
                            (true, Some(true)) => {
                                "; transforms that make C2 hold exist, but none leaves room for the delayed couplings (proven over the search box)"
                            }
                            (true, _) => {
                                "; transforms that make C2 hold exist, but the search found none that leaves room for the delayed couplings (not proven that none exists)"
                            }
                            (false, _) => "",
                        }
                    ),
                },
            }
        }
    } else {
        Verdict::Certified
    }
}

/// Significant digits of the per-class C2_i / C3_i table and the verdict's values.
pub(super) const TABLE_DIGITS: usize = 7;

/// An upper bound (a C2_i or C3_i value) as the table prints it: rounded up.
pub(super) fn table_upper(x: f64) -> String {
    numfmt::format(x, TABLE_DIGITS, Rounding::Up)
}

/// The safe direction of a summary row of `render`: the lower bounds (sigma_bar, the margin,
/// lambda_hat, delayed_scale) round down, every other row is an upper bound and rounds up.
pub(super) fn row_rounding(key: &str) -> Rounding {
    match key {
        "sigma_bar" | "margin" | "lambda_hat" | "delayed_scale" => Rounding::Down,
        _ => Rounding::Up,
    }
}

pub(super) fn agent_text(agent: Option<usize>, cl: &AgentClass) -> String {
    let lead = if cl.hears_leader {
        "hears the leader"
    } else {
        "no leader link"
    };
    match agent {
        Some(a) => format!("agent {a} (in-degree {}, {lead})", cl.in_degree),
        None => format!(
            "agents of in-degree {} ({lead}) in larger instances of the family",
            cl.in_degree
        ),
    }
}
