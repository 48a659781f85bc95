//! The headroom of the delayed coupling: how far the delayed gains c can be scaled and still
//! certify.
//!
//! Scaling c by s > 0 scales every B_bar_ij by s (they are linear in c) and leaves C2 alone,
//! so at a fixed transform T, C3(s c, T) = s C3(c, T) exactly and s c certifies at T iff
//! s < s*(T) = sigma_bar(T) / sigma_under_1(T) (sigma_under_1: sigma_under of the spec's own
//! gains). The largest certifying scale over transforms is the supremum
//! s* = sup_T s*(T) = sup_T sigma_bar(T) / sigma_under_1(T), a fractional program.
//!
//! * Lower end: any T gives the rigorous lower bound sigma_bar(T) / sigma_under_1(T) from the
//!   certifier's own rigorous bounds (sigma_bar rounded down over sigma_under rounded up);
//!   `scale` is that ratio backed off by [`BACKOFF`] relative, and is re-checked with the
//!   certifier's evaluation of the scaled gains, so the spec with the gains s c certifies
//!   with room to spare.
//! * Upper end: with a transform search (`transform = "auto"`) the branch and bound of
//!   `search` proves "no transform in [-B, B]^q certifies" for the gains hi c, with
//!   hi = scale (1 + 1e-6) (slightly less, see below). By the linearity above no s >= hi
//!   certifies either. The search runs on the gains fl(hi c_k); rounding moves T c by at
//!   most u ||T|| ||T^-1|| |T hi c| (u = 2^-53), so the proven upper bound is hi (1 + u kappa_B)
//!   with kappa_B = (1 + B) sum_{k=0..q} B^k >= ||T||_p ||T^-1||_p on the box.
//! * Between: Dinkelbach's iteration. When the search at hi finds a transform that certifies,
//!   the ratio there exceeds hi, which raises the lower bound (the margin-maximising transform
//!   at hi is the ratio-maximising one as hi approaches s*, so this converges superlinearly);
//!   when it proves that none does, the bracket [scale, upper] is within 1e-6 relative.
//!
//! With a fixed transform the ratio is bracketed directly by the rigorous upper and lower
//! bounds of C2 and C3 at that transform. The claim "within 1e-6 relative" is relative to the
//! transform box of the search (or to the fixed transform): a transform outside the box may
//! allow more. With a per-agent eta (`certificate.weights`) everything is at the
//! certificate's eta, given or searched: another eta may allow more.

use super::evaluate::{evaluate, positive, Mode, Problem};
use super::search::{search, SearchSettings};
use super::{c2_only, certificate_problem, Certificate, CertifyError, CertifyOptions, C1};
use crate::interval::{add_up, div_down, div_up, mul_down, mul_up, sub_down, sub_up, Interval};
use crate::network::Network;
use crate::numfmt::{self, Rounding};
use crate::spec::{Objective, Spec, TransformChoice};
use serde_json::Value;

/// The relative width of the bracket the headroom is proven to: upper / scale - 1 <= this.
pub const HEADROOM_REL_TOL: f64 = 1e-6;

/// `scale` is the best ratio found times (1 - BACKOFF): the spec with the gains scale * c then
/// certifies with a margin of about BACKOFF * sigma_bar, far above rounding, so that the
/// certifier (its transform search included) confirms it when run on the scaled spec.
pub const BACKOFF: f64 = 1e-8;

/// Dinkelbach steps before giving up on proving the upper end.
const MAX_STEPS: usize = 12;

/// Where the headroom was measured.
#[derive(Clone, Debug, PartialEq)]
pub enum Scope {
    /// At the spec's fixed transform.
    Fixed,
    /// Over every transform in [-transform_box, transform_box]^q.
    Searched { transform_box: f64 },
}

/// What is known about the largest certifying scale s*.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// `scale` <= s* <= `upper` with upper / scale - 1 <= 1e-6, proven.
    Tight,
    /// `scale` is a rigorous lower bound; the upper end could not be proven (the search ran out
    /// of boxes, or a verified bound failed).
    LowerOnly,
    /// There is no delayed coupling (c = 0, psi' = 0, or no agent has a neighbour):
    /// sigma_under = 0 whatever the scale.
    NoDelayedCoupling,
    /// Proven: no s > 0 certifies (C1 fails, or C2 fails at every transform of the scope).
    NoneCertifies,
    /// No certifying scale was found, and none was proven not to exist.
    NoneFound,
}

/// The headroom of the delayed coupling (`delayed_scale` of `certify --json`).
#[derive(Clone, Debug, PartialEq)]
pub struct Headroom {
    /// A rigorous lower bound of s*: the gains scale * c certify at `transform`. `None` when no
    /// s > 0 is known to certify or there is no delayed coupling.
    pub scale: Option<f64>,
    /// Proven: no s >= upper certifies in the scope.
    pub upper: Option<f64>,
    /// Where `scale` certifies.
    pub transform: Vec<f64>,
    pub scope: Scope,
    pub status: Status,
}

impl Headroom {
    /// Whether the reported value is proven: within 1e-6 relative of s* (a number), or proven
    /// to be no scale at all (null).
    pub fn tight(&self) -> bool {
        matches!(
            self.status,
            Status::Tight | Status::NoDelayedCoupling | Status::NoneCertifies
        )
    }

    /// Adds `delayed_scale` and `delayed_scale_tight` to the certificate's JSON object.
    pub fn add_json(&self, v: &mut Value) {
        if let Value::Object(m) = v {
            m.insert(
                "delayed_scale".into(),
                self.scale
                    .filter(|s| s.is_finite())
                    .map_or(Value::Null, |s| serde_json::json!(s)),
            );
            m.insert("delayed_scale_tight".into(), Value::Bool(self.tight()));
        }
    }

    /// The line `certify` prints.
    pub fn render(&self) -> String {
        let scope = match (&self.scope, self.transform.is_empty()) {
            (Scope::Fixed, true) => String::new(),
            (Scope::Fixed, false) => format!(
                " at the fixed transform alpha = ({})",
                self.transform
                    .iter()
                    .map(|a| format!("{a}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            (Scope::Searched { transform_box }, _) => {
                format!(" at some transform in [-{transform_box}, {transform_box}]^q")
            }
        };
        let text = match (self.status, self.scale) {
            (Status::Tight, Some(s)) => format!(
                "the delayed gains can be scaled by up to {} (rigorous lower bound, proven within 1e-6 relative) and still certify{scope}",
                numfmt::format(s, super::verdict::TABLE_DIGITS, Rounding::Down)
            ),
            (Status::LowerOnly, Some(s)) => format!(
                "the delayed gains can be scaled by up to {} (rigorous lower bound; not proven tight: the upper end could not be proven within the search budget) and still certify{scope}",
                numfmt::format(s, super::verdict::TABLE_DIGITS, Rounding::Down)
            ),
            (Status::NoDelayedCoupling, _) => {
                "none to measure: there is no delayed coupling (sigma_under = 0 for every scale of the delayed gains)".to_string()
            }
            (Status::NoneCertifies, _) => format!(
                "none: no positive scale of the delayed gains certifies{scope} (proven: C1 or C2 fails, and the delayed gains do not enter them)"
            ),
            _ => format!(
                "unknown: no positive scale of the delayed gains was found to certify{scope} (not proven impossible)"
            ),
        };
        format!("  delayed coupling headroom: {text}\n")
    }
}

fn points(alpha: &[f64]) -> Vec<Interval> {
    alpha.iter().map(|&a| Interval::point(a)).collect()
}

/// The problem with the delayed gains s * c (rounded to nearest).
fn scaled(p: &Problem, s: f64) -> Problem {
    let mut q = p.clone();
    for c in q.gains.delayed.iter_mut() {
        *c *= s;
    }
    q
}

/// Whether there is any delayed coupling at all (else sigma_under = 0 for every scale).
fn has_delayed_coupling(p: &Problem) -> bool {
    p.gains.delayed.iter().any(|&c| c != 0.0)
        && p.slopes.mag() > 0.0
        && p.classes.iter().any(|c| c.in_degree > 0)
}

/// The certifier's own test at the transform `alpha` for the gains fl(s c): its rigorous
/// margin is positive.
fn certifies_scaled(p: &Problem, s: f64, alpha: &[f64]) -> bool {
    evaluate(&scaled(p, s), &points(alpha), Mode::Upper).is_ok_and(|e| positive(e.margin()))
}

/// A rigorous lower bound of s*(alpha) = sigma_bar / sigma_under_1 at `alpha`, backed off by
/// [`BACKOFF`], at which the scaled gains certify; `None` when C2 fails there.
fn lower_at(p: &Problem, alpha: &[f64]) -> Option<f64> {
    let ev = evaluate(p, &points(alpha), Mode::Upper).ok()?;
    let (sb, su) = (ev.sigma_bar(), ev.sigma_under());
    if !(positive(sb) && positive(su) && su.is_finite()) {
        return None;
    }
    let ratio = div_down(sb, su);
    let mut s = mul_down(ratio, 1.0 - BACKOFF);
    for _ in 0..8 {
        // In exact arithmetic sigma_under(s c) = s sigma_under_1 <= s su, so the margin at s c
        // is at least sb - s su; the second test is the certifier's own on fl(s c).
        if positive(sub_down(sb, mul_up(s, su))) && certifies_scaled(p, s, alpha) {
            return Some(s);
        }
        s = mul_down(s, 1.0 - 10.0 * BACKOFF);
    }
    None
}

/// An upper bound of s*(alpha) from rigorous lower bounds of C2 and C3 at `alpha`.
fn upper_at(p: &Problem, alpha: &[f64]) -> Option<f64> {
    let ev = evaluate(p, &points(alpha), Mode::Lower).ok()?;
    let (sb, su) = (ev.sigma_bar(), ev.sigma_under());
    if su.is_nan() || su <= 0.0 || sb.is_nan() {
        return None;
    }
    Some(if sb <= 0.0 { 0.0 } else { div_up(sb, su) })
}

/// kappa_B = (1 + B) sum_{k=0..q} B^k, an upper bound of ||T||_p ||T^-1||_p over [-B, B]^q
/// for p in {1, 2, inf} (row and column sums of T are at most 1 + B, those of T^-1 at most
/// sum_k B^k; ||.||_2 <= sqrt(||.||_1 ||.||_inf)).
fn kappa_box(b: f64, q: usize) -> f64 {
    let mut sum = 0.0;
    let mut pow = 1.0;
    for _ in 0..=q {
        sum = add_up(sum, pow);
        pow = mul_up(pow, b);
    }
    mul_up(add_up(1.0, b), sum)
}

fn is_tight(lo: f64, hi: f64) -> bool {
    sub_up(div_up(hi, lo), 1.0) <= HEADROOM_REL_TOL
}

/// The headroom of `spec`'s delayed coupling, for the options `certify` used and the
/// certificate `cert` it gave: its transform is the first witness, and when its own search
/// ran out of boxes the headroom's would too (the same box, a harder problem near s*), so
/// only the lower end at that transform is computed.
pub fn headroom(
    spec: &Spec,
    net: &Network,
    opts: &CertifyOptions,
    cert: &Certificate,
) -> Result<Headroom, CertifyError> {
    let start = &cert.transform[..];
    let searchable = cert.search.as_ref().is_none_or(|s| s.complete);
    let p = certificate_problem(spec, net, cert)?;
    let q = p.gains.layers();
    let scope = match (&opts.transform, q) {
        (TransformChoice::Fixed(_), _) | (TransformChoice::Auto, 0) => Scope::Fixed,
        (TransformChoice::Auto, _) => Scope::Searched {
            transform_box: opts.search.transform_box,
        },
    };
    let none = |status: Status, transform: Vec<f64>| Headroom {
        scale: None,
        upper: None,
        transform,
        scope: scope.clone(),
        status,
    };
    if !has_delayed_coupling(&p) {
        return Ok(none(Status::NoDelayedCoupling, start.to_vec()));
    }
    match C1::of(&spec.protocol.coupling) {
        C1::Holds => {}
        C1::Fails { .. } => return Ok(none(Status::NoneCertifies, start.to_vec())),
        C1::Undecided { .. } => return Ok(none(Status::NoneFound, start.to_vec())),
    }
    if scope == Scope::Fixed {
        let alpha = match &opts.transform {
            TransformChoice::Fixed(a) => a.clone(),
            TransformChoice::Auto => Vec::new(),
        };
        let Some(lo) = lower_at(&p, &alpha) else {
            let proven = upper_at(&p, &alpha).is_some_and(|u| u <= 0.0);
            let status = if proven {
                Status::NoneCertifies
            } else {
                Status::NoneFound
            };
            return Ok(none(status, alpha));
        };
        let hi = upper_at(&p, &alpha);
        let status = match hi {
            Some(h) if is_tight(lo, h) => Status::Tight,
            _ => Status::LowerOnly,
        };
        return Ok(Headroom {
            scale: Some(lo),
            upper: hi,
            transform: alpha,
            scope,
            status,
        });
    }
    let mut settings: SearchSettings = opts.search.clone();
    settings.objective = Objective::Margin;
    let b = settings.transform_box;
    // fl(hi c) differs from hi c by u |hi c| per component: see the module documentation.
    let rounding = add_up(1.0, mul_up(f64::EPSILON / 2.0, kappa_box(b, q)));
    let mut best = lower_at(&p, start).map(|lo| (lo, start.to_vec()));
    if best.is_none() {
        let o = search(&c2_only(&p, p.classes.clone()), &settings);
        if o.score.feasible {
            best = lower_at(&p, &o.alpha).map(|lo| (lo, o.alpha.clone()));
        } else if o.complete {
            return Ok(none(Status::NoneCertifies, start.to_vec()));
        }
    }
    let Some((mut lo, mut alpha)) = best else {
        return Ok(none(Status::NoneFound, start.to_vec()));
    };
    let mut upper = None;
    let steps = if searchable { MAX_STEPS } else { 0 };
    for _ in 0..steps {
        let hi = mul_down(lo, 1.0 + 0.99 * HEADROOM_REL_TOL);
        let o = search(&scaled(&p, hi), &settings);
        if !o.score.feasible {
            if o.complete {
                upper = Some(mul_up(hi, rounding));
            }
            break;
        }
        match lower_at(&p, &o.alpha) {
            Some(next) if next > lo => {
                lo = next;
                alpha = o.alpha.clone();
            }
            _ => break,
        }
        // A search that ran out of boxes is as expensive as a search gets, and the next one
        // (nearer s*) would run out too: stop at the first.
        if !o.complete {
            break;
        }
    }
    let status = match upper {
        Some(h) if is_tight(lo, h) => Status::Tight,
        _ => Status::LowerOnly,
    };
    Ok(Headroom {
        scale: Some(lo),
        upper,
        transform: alpha,
        scope,
        status,
    })
}
