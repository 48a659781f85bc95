//! The weights eta of the composite norm max_i |T x_i|_p / eta_i (`certificate.weights`;
//! DESIGN.md, "General networks: spec version 2 additions").
//!
//! In that norm the seed's conditions read
//!
//! ```text
//! C2_i = mu_p(T A_bar_ii T^-1) + sum_{j != i} (eta_j / eta_i) ||T A_bar_ij T^-1||_p <= -sigma_bar
//! C3_i = sum_j (eta_j / eta_i) ||T B_bar_ij T^-1||_p <= sigma_under      (ratio 1 for j = i)
//! ```
//!
//! and the bound (5) holds for z = T x in the weighted norm. Back in the plain norm,
//! |x_i|_p <= ||T^-1||_p |T x_i|_p <= ||T^-1||_p eta_i max_j |T x_j|_p / eta_j and
//! max_j |T x_j|_p / eta_j <= ||T||_p max_j |x_j|_p / min eta, so max_i |x_i|_p obeys (5) with
//! kappa = ||T||_p ||T^-1||_p max eta / min eta (and gamma = kappa / margin): the spread
//! max eta / min eta, rounded up, multiplies kappa. A widely spread eta therefore bounds the
//! deviations in the weighted norm; in the plain norm a deviation may grow by up to the spread
//! along the network, so it is not non-amplification there.
//!
//! Per-agent eta makes a certificate for the spec's network only: it goes through the agents'
//! own rows ([`crate::jacobian::AgentRows`]), never the family's classes. `"auto"` searches eta
//! ([`rounds`], [`optimal`]); on a family certified for every N it means uniform.

pub mod optimal;
pub mod rounds;

use serde_json::{json, Value};

use super::evaluate::Mode;
use super::general::family_rows;
use super::CertifyError;
use crate::interval::{div_down, div_up, Interval};
use crate::network::{family_classes, Network};
use crate::numfmt::{self, Rounding};
use crate::spec::{CouplingForm, NormWeights, Spec};

/// Above this spread max eta / min eta `"auto"` does not go: kappa carries the spread, and
/// beyond it the plain-norm bound is vacuous while the outward-rounded ratios lose meaning.
pub const MAX_SPREAD: f64 = 1e12;

/// A per-agent eta as the certificate uses it.
#[derive(Clone, Debug, PartialEq)]
pub struct Eta {
    /// eta_i as doubles: the spec's numbers (given) or the search's (auto, min eta = 1).
    pub values: Vec<f64>,
    /// Enclosures of the eta_i the certificate is for: of the numbers as written
    /// (`certificate.weights[i]`), or the points of a computed eta.
    pub enclosures: Vec<Interval>,
}

impl Eta {
    /// The spec's eta, enclosed as written.
    fn given(spec: &Spec, values: &[f64]) -> Eta {
        Eta {
            values: values.to_vec(),
            enclosures: spec.decimals.enclose_all("certificate.weights", values),
        }
    }

    /// A computed eta: exactly these doubles.
    pub(super) fn computed(values: Vec<f64>) -> Eta {
        let enclosures = values.iter().map(|&v| Interval::point(v)).collect();
        Eta { values, enclosures }
    }

    /// A rigorous enclosure of max_i eta_i / min_i eta_i (>= 1).
    pub fn spread(&self) -> Interval {
        let fold = |f: fn(Interval) -> f64, max: bool| {
            self.enclosures.iter().map(|&e| f(e)).fold(
                if max {
                    f64::NEG_INFINITY
                } else {
                    f64::INFINITY
                },
                |a, b| if max { a.max(b) } else { a.min(b) },
            )
        };
        let (max_lo, max_hi) = (fold(Interval::lo, true), fold(Interval::hi, true));
        let (min_lo, min_hi) = (fold(Interval::lo, false), fold(Interval::hi, false));
        Interval::new(div_down(max_lo, min_hi).max(1.0), div_up(max_hi, min_lo))
    }

    /// The spread in the sense of an evaluation mode: its upper bound (`Upper`), its lower
    /// bound (`Lower`) or the ratio of the doubles (`Approx`).
    pub(super) fn spread_in(&self, mode: Mode) -> f64 {
        match mode {
            Mode::Upper => self.spread().hi(),
            Mode::Lower => self.spread().lo(),
            Mode::Approx => {
                let max = self
                    .values
                    .iter()
                    .copied()
                    .fold(f64::NEG_INFINITY, f64::max);
                let min = self.values.iter().copied().fold(f64::INFINITY, f64::min);
                max / min
            }
        }
    }

    /// Whether every eta_i is 1.
    pub(super) fn is_uniform(&self) -> bool {
        self.enclosures.iter().all(|e| *e == Interval::ONE)
    }
}

/// How a certificate treats eta.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Plan {
    /// eta_i = 1: the seed's norm. `auto_on_family`: the spec asked for `"auto"` on a family
    /// whose certificate holds for every N, where per-agent eta has no meaning.
    Uniform { auto_on_family: bool },
    /// The spec's eta, for its network.
    Given(Eta),
    /// Searched for the spec's network.
    Auto,
}

/// Whether the certificate of `spec` holds for every number of agents: a family whose rows
/// are its classes' (the formation models with the difference form, or custom agents with
/// the same parameters around x* = 0).
pub fn holds_for_every_n(spec: &Spec) -> bool {
    family_classes(&spec.topology).is_some()
        && match spec.agent.custom() {
            None => spec.protocol.coupling_form == CouplingForm::Difference,
            Some(_) => family_rows(spec),
        }
}

/// Whether `spec`'s certificate weighs its agents with a per-agent eta (given, or `"auto"`
/// on a network whose certificate is not uniform in N): it then holds for this network only.
pub fn per_agent(spec: &Spec) -> bool {
    match spec.certificate.weights {
        NormWeights::Uniform => false,
        NormWeights::Given(_) => true,
        NormWeights::Auto => !holds_for_every_n(spec),
    }
}

/// The plan for `spec` on `net`.
///
/// # Errors
/// [`CertifyError::EtaLength`] when a given eta does not have one entry per agent (a resized
/// instance of the spec's family), [`CertifyError::EtaNotPositive`] when an entry is not
/// positive.
pub(super) fn plan(spec: &Spec, net: &Network) -> Result<Plan, CertifyError> {
    Ok(match &spec.certificate.weights {
        NormWeights::Uniform => Plan::Uniform {
            auto_on_family: false,
        },
        NormWeights::Auto if holds_for_every_n(spec) => Plan::Uniform {
            auto_on_family: true,
        },
        NormWeights::Auto => Plan::Auto,
        NormWeights::Given(values) => {
            if values.len() != net.agents() {
                return Err(CertifyError::EtaLength {
                    given: values.len(),
                    agents: net.agents(),
                });
            }
            let eta = Eta::given(spec, values);
            if let Some(i) = eta
                .enclosures
                .iter()
                .position(|e| e.lo().is_nan() || e.lo() <= 0.0)
            {
                return Err(CertifyError::EtaNotPositive {
                    index: i,
                    value: values[i],
                });
            }
            Plan::Given(eta)
        }
    })
}

/// What `"auto"` did (in `certify --json` under `weights`).
#[derive(Clone, Debug, PartialEq)]
pub struct AutoRecord {
    /// Rounds that improved the certificate (eta search, then transform search at that eta).
    pub rounds: usize,
    /// The rigorous margin with eta = 1 at the first round's transform.
    pub uniform_margin: f64,
    /// The supremum over eta > 0 of the margin at `optimised_at` (floating point, from the
    /// exact method of [`optimal`]); `None` when no eta step ran.
    pub margin_sup: Option<f64>,
    /// The transform the certificate's eta was optimised at (the certificate's own when the
    /// transform is fixed or q = 0).
    pub optimised_at: Option<Vec<f64>>,
}

/// Which eta a certificate used.
#[derive(Clone, Debug, PartialEq)]
pub struct EtaSummary {
    /// `given` or `auto`, as the spec wrote it.
    pub kind: &'static str,
    /// The eta (`None`: `"auto"` on a family, eta = 1 for every N).
    pub eta: Option<Eta>,
    /// An upper bound of max eta / min eta: the factor in kappa.
    pub spread: f64,
    /// Whether eta_i = 1 for all i (`"auto"` on a family, or the search kept eta = 1).
    pub uniform: bool,
    /// For `"auto"` on the spec's network: what the search did.
    pub auto: Option<AutoRecord>,
}

impl EtaSummary {
    /// The summary of a plan other than [`Plan::Auto`]; `None` for the uniform eta the spec
    /// did not ask for (the certificate then says nothing about eta).
    pub(super) fn of(plan: &Plan) -> Option<EtaSummary> {
        match plan {
            Plan::Uniform {
                auto_on_family: false,
            } => None,
            Plan::Uniform {
                auto_on_family: true,
            } => Some(EtaSummary {
                kind: "auto",
                eta: None,
                spread: 1.0,
                uniform: true,
                auto: None,
            }),
            Plan::Given(eta) => Some(EtaSummary::with(eta.clone(), "given", None)),
            Plan::Auto => None,
        }
    }

    pub(super) fn with(eta: Eta, kind: &'static str, auto: Option<AutoRecord>) -> EtaSummary {
        EtaSummary {
            kind,
            spread: eta.spread().hi(),
            uniform: eta.is_uniform(),
            eta: Some(eta),
            auto,
        }
    }

    /// The spread max eta / min eta (an upper bound) when the certificate's norm is weighted,
    /// `None` when it is the plain one (every eta_i equal).
    pub fn eta_spread(&self) -> Option<f64> {
        (!self.uniform && self.spread > 1.0).then_some(self.spread)
    }

    /// `certify --json`'s `weights`: `{ kind, uniform, eta, spread }`, and for `"auto"` on a
    /// network `rounds`, `uniform_margin`, `margin_sup`, `optimised_at`; `"auto"` on a family
    /// has `eta: null` and a `reason`.
    pub fn to_json(&self) -> Value {
        let num = |x: f64| if x.is_finite() { json!(x) } else { Value::Null };
        let mut v = json!({
            "kind": self.kind,
            "uniform": self.uniform,
            "eta": self.eta.as_ref().map(|e| &e.values),
            "spread": num(self.spread),
        });
        if self.eta.is_none() {
            v["reason"] = json!(FAMILY_REASON);
        }
        if let Some(a) = &self.auto {
            v["rounds"] = json!(a.rounds);
            v["uniform_margin"] = num(a.uniform_margin);
            v["margin_sup"] = a.margin_sup.map_or(Value::Null, num);
            v["optimised_at"] = json!(a.optimised_at);
        }
        v
    }

    /// The line `certify` prints on eta.
    pub fn render(&self) -> String {
        let spread = numfmt::format(self.spread, numfmt::TEXT_DIGITS, Rounding::Up);
        let what = match (&self.eta, self.kind) {
            (None, _) => format!("auto: uniform, eta_i = 1 ({FAMILY_REASON})"),
            (Some(_), "auto") if self.uniform => {
                "auto: the search kept eta_i = 1 (no eta it found does better)".to_string()
            }
            (Some(e), kind) => format!(
                "{kind}, {} agents, max eta / min eta <= {spread}",
                e.values.len()
            ),
        };
        let mut s = format!("  norm weights eta: {what}\n");
        if let Some(a) = &self.auto {
            let m = |x: f64| numfmt::format(x, numfmt::TEXT_DIGITS, Rounding::Nearest);
            s.push_str(&format!(
                "  eta search: margin {} with eta = 1, sup over eta ~ {} at the transform eta was optimised at; {} improving round(s)\n",
                numfmt::format(a.uniform_margin, numfmt::TEXT_DIGITS, Rounding::Down),
                a.margin_sup.map_or("-".to_string(), m),
                a.rounds
            ));
        }
        if self.eta_spread().is_some() {
            s.push_str(&format!(
                "  the conditions weigh link i <- j by eta_j / eta_i: the certificate bounds max_i |T x_i|_p / eta_i; in the plain norm a deviation may grow by up to {spread} (the spread) along the network, which kappa and gamma include\n"
            ));
        }
        s
    }

    /// The clause the verdict line adds (empty for the plain norm).
    pub fn verdict_clause(&self) -> String {
        if self.eta_spread().is_none() {
            return String::new();
        }
        format!(
            " in the weighted norm max_i |T x_i|_p / eta_i (spread {}); this is NOT non-amplification in the plain norm, where deviations may grow by up to that factor",
            numfmt::format(self.spread, numfmt::TEXT_DIGITS, Rounding::Up)
        )
    }
}

/// Why `"auto"` is uniform on a family.
const FAMILY_REASON: &str =
    "the certificate holds for every number of agents of the family, which a per-agent eta cannot";
