//! The certifier: conditions C1-C3 of Proposition 1 (generalised to q layers), the transform
//! T, and the constants sigma_bar, sigma_under, lambda_hat, kappa and gamma of the bound (5).
//!
//! Soundness: `sigma_bar` is a rigorous lower bound of
//! -max_i [mu_p(T_i A_bar_ii T_i^-1) + sum_{j != i} ||T_i A_bar_ij T_j^-1||_p] over all states
//! (or over the coupling box), `sigma_under` a rigorous upper bound of
//! max_i sum_j ||T_i B_bar_ij T_j^-1||_p, and the verdict is `Certified` only when
//! sigma_bar > sigma_under >= 0 holds for these bounds and C1 holds exactly. With a per-agent
//! eta (`certificate.weights`, [`eta`]) every link's norm is weighed by eta_j / eta_i and
//! kappa by max eta / min eta, both rounded up.

mod centred;
mod certificate;
pub mod eta;
mod evaluate;
mod explicit;
mod general;
pub mod headroom;
mod rate;
mod render;
mod search;
mod transform;
mod verdict;

pub use centred::upper as centred_upper;
pub use certificate::{
    Certificate, ClassValues, ConditionValue, PolynomialCheck, SearchClaim, SearchSummary,
};
pub use evaluate::{evaluate, evaluate_with, C2Row, C3Row, Evaluation, Mode, Problem};
pub use explicit::{explicit_check, reduced_matrices, same_sum, ExplicitCheck};
pub use general::{
    agent_check, equilibrium_json, equilibrium_words, is_general, rows_check, General,
};
pub use rate::{lambda_approx, lambda_lower, lambda_upper};
pub use search::{score, score_lower, search, Score, SearchOutcome, SearchSettings};
pub use transform::{t_inverse, t_matrix};
pub use verdict::{Condition, Failure, Verdict, C1};

use crate::interval::{div_up, Interval};
use crate::jacobian::{coupling_slopes, Gains, JacobianError};
use crate::network::{family_classes, AgentClass, Network};
use crate::spec::{Norm, Objective, Spec, TransformChoice};

/// Settings of one certification; `from_spec` reads the spec's `[certificate]` table, and the
/// CLI may override the norm and the transform.
#[derive(Clone, Debug)]
pub struct CertifyOptions {
    pub norm: Norm,
    pub transform: TransformChoice,
    pub objective: Objective,
    pub search: SearchSettings,
}

impl CertifyOptions {
    pub fn from_spec(spec: &Spec) -> CertifyOptions {
        let c = &spec.certificate;
        CertifyOptions {
            norm: c.norm,
            transform: c.transform.clone(),
            objective: c.objective,
            search: SearchSettings::new(c.objective),
        }
    }
}

/// Why a certificate could not be computed at all (bad input that only shows here).
#[derive(Debug, thiserror::Error)]
pub enum CertifyError {
    #[error(transparent)]
    Slopes(#[from] JacobianError),
    #[error("certificate.transform has {given} values but the protocol has {layers} layers; give {layers} alphas")]
    TransformLength { given: usize, layers: usize },
    #[error("certificate.weights has {given} values but the network has {agents} agents; give one eta_i > 0 per agent (a per-agent eta certifies the spec's own network only)")]
    EtaLength { given: usize, agents: usize },
    #[error("certificate.weights[{index}] = {value} must be > 0")]
    EtaNotPositive { index: usize, value: f64 },
}

/// The classes a certificate covers: the family's (every N) or the instance's own.
fn classes_for(spec: &Spec, net: &Network) -> (Vec<AgentClass>, bool) {
    match family_classes(&spec.topology) {
        Some(set) => (set.into_iter().collect(), true),
        None => (net.classes().keys().copied().collect(), false),
    }
}

/// The spec's gains, with the enclosures of the numbers as written.
pub fn gains_of(spec: &Spec) -> Gains {
    let pr = &spec.protocol;
    let written = |field: &str, v: &[f64]| spec.decimals.enclose_all(field, v);
    Gains {
        written: [
            written("protocol.leader_gains", &pr.leader_gains),
            written("protocol.instant_gains", &pr.instant_gains),
            written("protocol.delayed_gains", &pr.delayed_gains),
        ],
        leader: pr.leader_gains.clone(),
        instant: pr.instant_gains.clone(),
        delayed: pr.delayed_gains.clone(),
    }
}

/// Build the problem C2/C3 depend on, and whether it holds for every number of agents.
pub fn problem(spec: &Spec, net: &Network, norm: Norm) -> Result<(Problem, bool), CertifyError> {
    match eta::plan(spec, net)? {
        eta::Plan::Given(e) => return general::per_agent_problem(spec, net, norm, Some(e)),
        eta::Plan::Auto => return general::per_agent_problem(spec, net, norm, None),
        eta::Plan::Uniform { .. } => {}
    }
    if general::is_general(spec, net) {
        return general::problem(spec, net, norm);
    }
    let slopes = coupling_slopes(&spec.protocol.coupling, spec.coupling_box_upper())?;
    let (classes, uniform) = classes_for(spec, net);
    Ok((
        Problem {
            gains: gains_of(spec),
            norm,
            slopes,
            dimension: spec.dimension,
            classes,
            tau_max: spec.tau_max_upper(),
            general: None,
        },
        uniform,
    ))
}

/// Certify `spec` on the network `net`.
///
/// # Errors
/// Only for input that cannot be certified at all ([`CertifyError`]); a spec that fails
/// C1-C3 is a [`Verdict`], with the failing condition and agent.
///
/// # Examples
/// ```
/// use scalecert::certify::{certify, CertifyOptions, Verdict};
///
/// let spec = scalecert::spec::parse(include_str!("../../examples/seed.toml"), "seed.toml", &[])?;
/// let net = scalecert::network::Network::build(&spec.topology)?;
/// let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec))?;
/// assert_eq!(cert.verdict, Verdict::Certified);
/// // C2 and C3, sigma_bar > sigma_under >= 0, for every number of circles; the bound (5)
/// // then has a decay rate lambda_hat > 0 and a finite gain gamma.
/// assert!(cert.sigma_bar > cert.sigma_under && cert.sigma_under >= 0.0);
/// assert!(cert.uniform_in_n);
/// assert!(cert.lambda_hat.is_some_and(|l| l > 0.0) && cert.gamma.is_some_and(f64::is_finite));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn certify(
    spec: &Spec,
    net: &Network,
    opts: &CertifyOptions,
) -> Result<Certificate, CertifyError> {
    let (p, uniform) = problem(spec, net, opts.norm)?;
    let (p, alpha, outcome, eta) = match eta::plan(spec, net)? {
        eta::Plan::Auto => {
            let c = eta::rounds::search_eta(p, net, opts)?;
            (c.problem, c.alpha, c.search, Some(c.summary))
        }
        plan => {
            let (alpha, outcome) = transform_for(&p, opts)?;
            (p, alpha, outcome, eta::EtaSummary::of(&plan))
        }
    };
    let point: Vec<Interval> = alpha.iter().map(|&a| Interval::point(a)).collect();
    let rigorous = evaluate(&p, &point, Mode::Upper);
    let approx = evaluate(&p, &point, Mode::Approx).ok();
    // A general network's rows are its agents' own unless they are a family's classes.
    let explicit = match p.general {
        Some(_) if uniform => general::agent_check(spec, net, &point, opts.norm),
        Some(_) => general::rows_check(&p, net, &point),
        None => explicit_check(&p, net, &point),
    };
    // When C2 fails at the best transform, find out whether C2 alone could hold (then the
    // delayed couplings, C3, are what no transform can accommodate) or which agent makes
    // C2 fail for every transform.
    let (c2_fixable, culprit) = match (&opts.transform, &rigorous) {
        (TransformChoice::Auto, Ok(ev))
            if !evaluate::positive(ev.sigma_bar()) && p.general.is_none() =>
        {
            if c2_alone_feasible(&p, &opts.search) {
                (true, None)
            } else {
                (false, c2_culprit(&p, ev, net, &opts.search))
            }
        }
        _ => (false, None),
    };
    Ok(certificate::assemble(certificate::Inputs {
        spec,
        net,
        problem: &p,
        uniform,
        alpha,
        rigorous,
        approx,
        // At a verified equilibrium the couplings' deviations vanish by construction (an
        // unverified one makes the verdict inconclusive).
        c1: match spec.agent.custom().map(|c| c.desired) {
            Some(crate::spec::Desired::Equilibrium) => C1::Holds,
            _ => C1::of(&spec.protocol.coupling),
        },
        explicit,
        search: outcome,
        opts,
        culprit,
        c2_fixable,
        eta,
    }))
}

/// The transform of a certificate of `p`: the fixed one, none (q = 0), or the search's.
///
/// # Errors
/// [`CertifyError::TransformLength`] for a fixed transform of the wrong length.
pub(crate) fn transform_for(
    p: &Problem,
    opts: &CertifyOptions,
) -> Result<(Vec<f64>, Option<SearchOutcome>), CertifyError> {
    let q = p.gains.layers();
    Ok(match &opts.transform {
        TransformChoice::Fixed(a) => {
            if a.len() != q {
                return Err(CertifyError::TransformLength {
                    given: a.len(),
                    layers: q,
                });
            }
            (a.clone(), None)
        }
        // q = 0: T_i = I, there is nothing to search (and so nothing to prove optimal).
        TransformChoice::Auto if q == 0 => (vec![], None),
        TransformChoice::Auto => {
            let mut s = opts.search.clone();
            s.objective = opts.objective;
            let o = search(p, &s);
            (o.alpha.clone(), Some(o))
        }
    })
}

/// The problem `cert` was computed on: [`problem`] with the certificate's eta (a searched
/// eta is not in the spec).
///
/// # Errors
/// As [`problem`].
pub fn certificate_problem(
    spec: &Spec,
    net: &Network,
    cert: &Certificate,
) -> Result<Problem, CertifyError> {
    let (p, _) = problem(spec, net, cert.norm)?;
    let searched = cert
        .eta
        .as_ref()
        .filter(|s| s.auto.is_some())
        .and_then(|s| s.eta.clone());
    Ok(match searched {
        Some(e) => general::with_eta(&p, net, e).unwrap_or(p),
        None => p,
    })
}

/// The problem with zero delayed gains (C3 = 0) over `classes`: its margin is sigma_bar.
fn c2_only(p: &Problem, classes: Vec<AgentClass>) -> Problem {
    let mut alone = p.clone();
    alone.classes = classes;
    alone.gains.delayed = vec![0.0; alone.gains.delayed.len()];
    alone
}

/// Whether some transform in the search box is proven to make C2 hold (sigma_bar > 0) for
/// every class, ignoring C3: the search's best transform, re-evaluated rigorously.
fn c2_alone_feasible(p: &Problem, s: &SearchSettings) -> bool {
    let mut settings = s.clone();
    settings.objective = Objective::Margin;
    let alone = c2_only(p, p.classes.clone());
    let found = search(&alone, &settings);
    let point: Vec<Interval> = found.alpha.iter().map(|&a| Interval::point(a)).collect();
    evaluate(&alone, &point, Mode::Upper).is_ok_and(|ev| evaluate::positive(ev.sigma_bar()))
}

/// When C2 fails for every transform, find an agent class that fails C2 on its own for
/// every transform in the search box (proven by the branch and bound on that class alone:
/// while no incumbent certifies, the search prunes a box only when its rigorous bound
/// proves that no transform in it certifies, so "complete without a certifying incumbent"
/// is a proof, whatever the floating-point incumbent's score):
/// the structural cause, e.g. an agent with neither a leader link nor a delay-free coupling.
/// Classes are tried from the worst at the best transform down; only classes present in the
/// instance are named.
fn c2_culprit(
    p: &Problem,
    ev: &Evaluation,
    net: &Network,
    s: &SearchSettings,
) -> Option<AgentClass> {
    let present = net.classes();
    let mut settings = s.clone();
    settings.objective = Objective::Margin;
    let mut order: Vec<usize> = (0..p.classes.len())
        .filter(|&k| ev.c2[k].value >= 0.0)
        .collect();
    order.sort_by(|&a, &b| ev.c2[b].value.total_cmp(&ev.c2[a].value).then(a.cmp(&b)));
    order
        .into_iter()
        .map(|k| p.classes[k])
        .filter(|c| present.contains_key(c))
        .find(|&c| {
            let o = search(&c2_only(p, vec![c]), &settings);
            !o.score.feasible && o.complete
        })
}

/// gamma = kappa / (sigma_bar - sigma_under), rounded up; `None` when the margin is not positive.
pub fn gamma_upper(kappa: f64, margin: f64) -> Option<f64> {
    (margin > 0.0).then(|| div_up(kappa, margin))
}
