//! `"auto"`: eta and the transform T searched in turn for the spec's network.
//!
//! Round 0 is the transform search at eta = 1. Each further round takes the transform of the
//! best round so far, finds the margin-maximising eta there ([`super::optimal::step`]), picks
//! among its backed-off witnesses and eta = 1 the one the certificate's objective prefers at
//! that transform (kappa carries the spread, so for the gain objective a smaller spread can
//! beat a larger margin), and re-runs the transform search at that eta. A round is kept when
//! its rigorous score (certifying before not, then the objective's rigorous lower bound, or
//! the margin while nothing certifies) beats the best by more than 1e-9 relative; the first
//! round that does not, or [`MAX_ROUNDS`], ends the search. Each round's transform search is
//! complete for its own eta, so the certificate's search claims hold for the eta it reports.

use super::super::evaluate::{evaluate, evaluate_with, Mode, Problem};
use super::super::general::with_eta;
use super::super::search::{score, score_lower, SearchOutcome};
use super::super::{transform_for, CertifyError, CertifyOptions};
use super::optimal::step;
use super::{AutoRecord, Eta, EtaSummary};
use crate::interval::Interval;
use crate::network::Network;

/// Most rounds after the first (eta = 1).
pub const MAX_ROUNDS: usize = 3;

/// The certificate's problem, transform and search, and what the eta search did.
pub(in crate::certify) struct Chosen {
    pub problem: Problem,
    pub alpha: Vec<f64>,
    pub search: Option<SearchOutcome>,
    pub summary: EtaSummary,
}

/// How a round compares: certifying first, then the objective's value.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Key {
    certified: bool,
    value: f64,
}

impl Key {
    fn of(p: &Problem, alpha: &[f64], opts: &CertifyOptions) -> (Key, f64) {
        let point: Vec<Interval> = alpha.iter().map(|&a| Interval::point(a)).collect();
        match evaluate(p, &point, Mode::Upper) {
            Ok(ev) => {
                let margin = ev.margin();
                let key = match score_lower(&ev, opts.objective, p.tau_max) {
                    Some(v) => Key {
                        certified: true,
                        value: v,
                    },
                    None => Key {
                        certified: false,
                        value: if margin.is_nan() {
                            f64::NEG_INFINITY
                        } else {
                            margin
                        },
                    },
                };
                (key, margin)
            }
            Err(_) => (
                Key {
                    certified: false,
                    value: f64::NEG_INFINITY,
                },
                f64::NAN,
            ),
        }
    }

    fn beats(&self, o: &Key) -> bool {
        match (self.certified, o.certified) {
            (true, false) => true,
            (false, true) => false,
            _ => self.value > o.value + 1e-9 * o.value.abs().max(1e-300),
        }
    }
}

/// One round's result.
struct Round {
    problem: Problem,
    alpha: Vec<f64>,
    search: Option<SearchOutcome>,
    key: Key,
    eta: Eta,
    margin_sup: Option<f64>,
    optimised_at: Option<Vec<f64>>,
}

/// The eta (with `p0`'s rows, weighed by eta = 1, re-weighable) that the objective prefers
/// at `alpha` among eta = 1 and the candidates of the margin-maximising step; and the
/// step's supremum of the margin. `None` when eta does not enter the conditions.
fn best_eta_at(
    p0: &Problem,
    net: &Network,
    alpha: &[f64],
    opts: &CertifyOptions,
) -> Option<(Eta, Problem, f64)> {
    let agents = p0.general.as_ref()?.agents.as_ref()?;
    let found = step(p0, agents, alpha).ok()??;
    let point: Vec<Interval> = alpha.iter().map(|&a| Interval::point(a)).collect();
    let ones = Eta::computed(vec![1.0; net.agents()]);
    let mut best: Option<(crate::certify::Score, Eta, Problem)> = None;
    for eta in std::iter::once(ones).chain(found.candidates.into_iter().map(Eta::computed)) {
        let Some(p) = with_eta(p0, net, eta.clone()) else {
            continue;
        };
        let with_kappa = opts.objective == crate::spec::Objective::Gain;
        let Ok(ev) = evaluate_with(&p, &point, Mode::Approx, with_kappa) else {
            continue;
        };
        let s = score(&ev, opts.objective, p.tau_max);
        let better = best.as_ref().is_none_or(|(b, _, _)| {
            (s.feasible, s.value) > (b.feasible, b.value) && !s.value.is_nan()
        });
        if better {
            best = Some((s, eta, p));
        }
    }
    best.map(|(_, eta, p)| (eta, p, found.margin_sup))
}

/// `"auto"` on the spec's network: `p0` is its per-agent problem at eta = 1.
///
/// # Errors
/// As the transform choice ([`transform_for`]).
pub(in crate::certify) fn search_eta(
    p0: Problem,
    net: &Network,
    opts: &CertifyOptions,
) -> Result<Chosen, CertifyError> {
    let (alpha, search) = transform_for(&p0, opts)?;
    let (key, uniform_margin) = Key::of(&p0, &alpha, opts);
    let mut best = Round {
        problem: p0.clone(),
        alpha,
        search,
        key,
        eta: Eta::computed(vec![1.0; net.agents()]),
        margin_sup: None,
        optimised_at: None,
    };
    let mut rounds = 0;
    for _ in 0..MAX_ROUNDS {
        let at = best.alpha.clone();
        // The step is deterministic: at the transform it already ran at (a fixed transform,
        // q = 0, or a search that did not move) it would give the same eta again.
        if rounds > 0 && best.optimised_at.as_deref() == Some(&at[..]) {
            break;
        }
        let Some((eta, p, sup)) = best_eta_at(&p0, net, &at, opts) else {
            break;
        };
        if rounds == 0 {
            // What eta can do at round 0's transform, even if eta = 1 stays.
            best.margin_sup = Some(sup);
            best.optimised_at = Some(at.clone());
        }
        if eta.is_uniform() {
            break;
        }
        let (alpha, search) = transform_for(&p, opts)?;
        let (key, _) = Key::of(&p, &alpha, opts);
        if !key.beats(&best.key) {
            break;
        }
        best = Round {
            problem: p,
            alpha,
            search,
            key,
            eta,
            margin_sup: Some(sup),
            optimised_at: Some(at),
        };
        rounds += 1;
    }
    Ok(Chosen {
        problem: best.problem,
        alpha: best.alpha,
        search: best.search,
        summary: EtaSummary::with(
            best.eta,
            "auto",
            Some(AutoRecord {
                rounds,
                uniform_margin,
                margin_sup: best.margin_sup,
                optimised_at: best.optimised_at,
            }),
        ),
    })
}
