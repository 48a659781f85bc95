//! The Krawczyk test: a proof that F has exactly one zero in the box x~ + [-r, r]^m.
//!
//! In the deviation z = x - x~, G(z) = F(x~ + z) and Z = [-r, r]^m (exactly representable, so
//! no rounding of the box centre is involved). For any real matrix Y and any interval matrix
//! J(X) enclosing the Jacobian of F over a box X containing x~ + Z, the Krawczyk operator is
//!
//! K(Z) = -Y F([x~]) + (I - Y J(X)) Z.
//!
//! Krawczyk's theorem: if K(Z) lies in the interior of Z, then G has exactly one zero in Z and it
//! lies in K(Z). Since Z is symmetric, the i-th component of (I - Y J(X)) Z is [-r c_i, r c_i]
//! with c_i = sum_j |(I - Y J(X))_ij|, and K(Z) is in the interior of Z exactly when
//!
//! |Y F([x~])|_i + r c_i < r   for every i,
//!
//! every quantity rounded up. The zero then lies within max_i (|Y F|_i + r c_i) of x~: the
//! reported error. A row with c_i >= 1 fails at every radius (the Jacobian over the box is not
//! invertible enough); a row whose residual term is too large fails at small radii only, hence
//! the epsilon-inflation over growing radii.
//!
//! Two preconditioners are tried at every radius: Y = J(x~)^-1 (dense, up to
//! [`Settings::dense_limit`] unknowns) and Y = diag(J(x~))^-1. The dense one is the better near
//! x~, but over a wide box its fill multiplies the widths of every entry of J(X): the 50-neuron
//! Hopfield chain over radius 5 has ||I - J(x~)^-1 J(X)|| <= 2.9 while the diagonal Y gives
//! 0.75. Either passing is a proof.

use super::imat::Preconditioner;
use super::lu::Lu;
use super::newton::{inf_norm, singular_words};
use super::sparse::SparseRows;
use super::{Settings, System};
use crate::interval::{add_up, max_nan, mul_up, sub_down, Interval};
use crate::numfmt::{format, Rounding};

/// The first radius tried is this multiple of the Newton and residual scales.
const START_MULTIPLE: f64 = 16.0;

/// A verified box: exactly one zero within `radius` of x~, and it lies within `error` of x~.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Proof {
    pub radius: f64,
    pub error: f64,
}

/// The outcome of the test at one radius.
#[derive(Clone, Debug, PartialEq)]
enum Attempt {
    Verified {
        error: f64,
    },
    /// max_i c_i >= 1 for every preconditioner: larger radii are not tried, since for an
    /// enclosure that grows with the box they cannot succeed.
    NotContracting {
        norm: f64,
    },
    /// The image reaches `reach` >= r from x~: the box is too small for the residual.
    TooSmall {
        reach: f64,
    },
    /// F or its Jacobian is undefined somewhere on the box.
    Undefined(String),
}

/// Above this many unknowns the inverse diagonal is tried before J(x~)^-1 is formed.
const DIAGONAL_FIRST: usize = 200;

/// Verifies the Newton point `x`; `last_step` is the size of the last Newton step.
///
/// # Panics
/// If the Jacobians returned by `sys` are not m x m for m = `x.len()`.
pub(super) fn verify(
    sys: &impl System,
    x: &[f64],
    last_step: f64,
    settings: &Settings,
) -> Result<Proof, String> {
    let m = x.len();
    let j = sys.jacobian(x);
    assert!(
        j.nrows() == m && j.ncols() == m,
        "System::jacobian returned a {} x {} matrix for dimension {m}",
        j.nrows(),
        j.ncols()
    );
    if j.values().iter().any(|v| !v.is_finite()) {
        return Err("the Jacobian at x has a non-finite entry".to_string());
    }
    let point: Vec<Interval> = x.iter().map(|&v| Interval::point(v)).collect();
    let mut fx = vec![Interval::ZERO; m];
    sys.eval_interval(&point, &mut fx)
        .map_err(|u| format!("F cannot be enclosed at x: {}", u.message))?;
    // The inverse diagonal first: O(nnz) per radius, and it proves every diagonally dominant
    // Jacobian (contracting networks). Only when it fails is J(x~)^-1 formed, whose cost
    // (m solves, then m nnz interval products per radius) dominates large dense networks.
    // Small systems keep the dense Y first: it is cheap there and gives the tightest error.
    if let Ok(d) = inverse_diagonal(&j).map_err(|_| ()).and_then(|d| {
        if m > DIAGONAL_FIRST {
            Ok(d)
        } else {
            Err(())
        }
    }) {
        if let Ok(proof) = prove(sys, x, last_step, settings, vec![Candidate::new(d, &fx)]) {
            return Ok(proof);
        }
    }
    let candidates: Vec<Candidate> = preconditioners(&j, settings.dense_limit)?
        .into_iter()
        .map(|y| Candidate::new(y, &fx))
        .collect();
    prove(sys, x, last_step, settings, candidates)
}

/// Tries to prove uniqueness over larger boxes than the smallest radius that verifies:
/// radii from max(10 r, 1e-6 max(1, |x|_inf)) up, ten times larger each, while the test
/// passes; at most [`WIDENINGS`]. The zero is the same in every verified box (they are
/// nested), so the error stays the smallest found.
fn widened(sys: &impl System, x: &[f64], candidates: &[Candidate], t: Proof) -> Proof {
    let mut best = t;
    let mut r = (10.0 * best.radius).max(1e-6 * inf_norm(x).max(1.0));
    for _ in 0..WIDENINGS {
        match attempt(sys, x, candidates, r) {
            Attempt::Verified { error } => {
                best = Proof {
                    radius: r,
                    error: best.error.min(error),
                };
            }
            _ => break,
        }
        r *= 10.0;
    }
    best
}

/// Largest number of widenings of the uniqueness radius.
const WIDENINGS: usize = 8;

/// Epsilon-inflation with `candidates`, then the requested radius if any.
fn prove(
    sys: &impl System,
    x: &[f64],
    last_step: f64,
    settings: &Settings,
    candidates: Vec<Candidate>,
) -> Result<Proof, String> {
    let yf_norm = candidates[0]
        .yf
        .iter()
        .fold(0.0, |a: f64, &b| max_nan(a, b));
    if !yf_norm.is_finite() {
        return Err("the enclosure of F at x is not finite".to_string());
    }
    let r0 = (START_MULTIPLE * max_nan(last_step, yf_norm))
        .max(4.0 * f64::EPSILON * inf_norm(x))
        .max(f64::MIN_POSITIVE);
    let tight = inflate(sys, x, &candidates, r0, settings);
    let Some(r) = settings.radius else {
        return tight.map(|t| widened(sys, x, &candidates, t));
    };
    if !(r > 0.0 && r.is_finite()) {
        return Err(format!(
            "the requested radius {r} is not a positive finite number"
        ));
    }
    match attempt(sys, x, &candidates, r) {
        Attempt::Verified { error } => {
            // Both boxes hold exactly one zero and one contains the other: the same zero.
            let error = match tight {
                Ok(t) => error.min(t.error),
                Err(_) => error,
            };
            Ok(Proof { radius: r, error })
        }
        failed => Err(format!("the Krawczyk test failed: {}", words(&failed, r))),
    }
}

/// A preconditioner with |Y F([x~])| (componentwise upper bounds).
struct Candidate {
    y: Preconditioner,
    yf: Vec<f64>,
}

impl Candidate {
    fn new(y: Preconditioner, fx: &[Interval]) -> Candidate {
        let yf = y.apply(fx).iter().map(|v| v.mag()).collect();
        Candidate { y, yf }
    }
}

/// The preconditioners to try, the primary first: J(x~)^-1 up to `dense_limit` unknowns, then
/// (or only, above the limit) the inverse diagonal when the diagonal has no zero.
fn preconditioners(j: &SparseRows<f64>, dense_limit: usize) -> Result<Vec<Preconditioner>, String> {
    let m = j.nrows();
    let diagonal = inverse_diagonal(j);
    if m > dense_limit {
        return match diagonal {
            Ok(d) => Ok(vec![d]),
            Err(i) => Err(format!(
                "the Jacobian at x has a zero diagonal entry in row {i}; above {dense_limit} \
                 unknowns the Krawczyk test preconditions with the inverse of the diagonal, \
                 which needs a dominant diagonal"
            )),
        };
    }
    let y = Lu::factor(j)
        .and_then(|lu| lu.inverse(m))
        .map_err(|s| format!("the Jacobian at x is singular ({})", singular_words(&s)))?;
    let mut all = vec![Preconditioner::Dense { m, y }];
    all.extend(diagonal.ok());
    Ok(all)
}

/// diag(1 / J_ii(x~)), or the first row whose diagonal entry is zero (or missing).
fn inverse_diagonal(j: &SparseRows<f64>) -> Result<Preconditioner, usize> {
    (0..j.nrows())
        .map(|i| {
            let yi = 1.0 / j.get(i, i).copied().unwrap_or(0.0);
            if yi.is_finite() && yi != 0.0 {
                Ok(yi)
            } else {
                Err(i)
            }
        })
        .collect::<Result<Vec<f64>, usize>>()
        .map(Preconditioner::Diagonal)
}

/// Epsilon-inflation: radii r0, g r0, g^2 r0, ... (g = `settings.inflation_growth`), at most
/// `settings.inflation_tries` of them; the first that verifies. Stops early when the Jacobian
/// is not contracting, since larger boxes only widen its enclosure.
fn inflate(
    sys: &impl System,
    x: &[f64],
    candidates: &[Candidate],
    r0: f64,
    settings: &Settings,
) -> Result<Proof, String> {
    let tries = settings.inflation_tries.max(1);
    let mut r = r0;
    let mut first: Option<(Attempt, f64)> = None;
    let mut last = None;
    for k in 0..tries {
        let outcome = attempt(sys, x, candidates, r);
        if let Attempt::Verified { error } = outcome {
            return Ok(Proof { radius: r, error });
        }
        let stop = matches!(outcome, Attempt::NotContracting { .. }) || k + 1 == tries;
        if first.is_none() {
            first = Some((outcome.clone(), r));
        }
        last = Some((outcome, r));
        if stop {
            break;
        }
        r *= settings.inflation_growth;
        if !r.is_finite() {
            break;
        }
    }
    let (last, r_last) = last.unwrap_or((Attempt::TooSmall { reach: f64::NAN }, r0));
    let (first, r_first) = first.unwrap_or((last.clone(), r_last));
    let mut msg = format!("the Krawczyk test failed: {}", words(&last, r_last));
    if std::mem::discriminant(&first) != std::mem::discriminant(&last) {
        msg.push_str(&format!(", and {}", words(&first, r_first)));
    } else if r_first < r_last {
        msg.push_str(&format!(
            " (radii from {} tried)",
            format(r_first, 3, Rounding::Nearest)
        ));
    }
    Err(msg)
}

/// The test at one radius r with every candidate preconditioner: the first that verifies, or
/// the failure closest to success (a box too small before a Jacobian not contracting), the
/// primary preconditioner's among equals.
fn attempt(sys: &impl System, x: &[f64], candidates: &[Candidate], r: f64) -> Attempt {
    let boxed: Vec<Interval> = x
        .iter()
        .map(|&xi| Interval::new(sub_down(xi, r), add_up(xi, r)))
        .collect();
    let jx = match sys.jacobian_enclosure(&boxed) {
        Ok(jx) => jx,
        Err(u) => return Attempt::Undefined(u.message),
    };
    let mut best: Option<Attempt> = None;
    for cand in candidates {
        let outcome = judge(cand, &jx, r);
        match (&outcome, &best) {
            (Attempt::Verified { .. }, _) => return outcome,
            (Attempt::TooSmall { .. }, Some(Attempt::NotContracting { .. })) | (_, None) => {
                best = Some(outcome);
            }
            _ => {}
        }
    }
    best.unwrap_or(Attempt::NotContracting { norm: f64::NAN })
}

/// The test at radius r for one preconditioner and the Jacobian enclosure over the box.
fn judge(cand: &Candidate, jx: &SparseRows<Interval>, r: f64) -> Attempt {
    let c = cand.y.contraction_rows(jx);
    let (mut norm, mut reach) = (0.0_f64, 0.0_f64);
    for (&ci, &yfi) in c.iter().zip(&cand.yf) {
        norm = max_nan(norm, ci);
        reach = max_nan(reach, add_up(yfi, mul_up(ci, r)));
    }
    if reach < r {
        Attempt::Verified { error: reach }
    } else if norm >= 1.0 || norm.is_nan() {
        Attempt::NotContracting { norm }
    } else {
        Attempt::TooSmall { reach }
    }
}

/// A failed attempt in words.
fn words(a: &Attempt, r: f64) -> String {
    let r_text = format(r, 3, Rounding::Nearest);
    match a {
        Attempt::Verified { .. } => format!("verified at radius {r_text}"),
        Attempt::NotContracting { norm } if norm.is_finite() => format!(
            "the Jacobian over radius {r_text} is not invertible enough \
             (||I - YJ|| <= {} is not below 1)",
            format(*norm, 3, Rounding::Up)
        ),
        Attempt::NotContracting { .. } => format!(
            "the Jacobian over radius {r_text} is not invertible enough \
             (||I - YJ|| has no finite bound)"
        ),
        Attempt::TooSmall { reach } => format!(
            "the box of radius {r_text} is too small for the residual \
             (the Krawczyk image reaches {} from x)",
            format(*reach, 3, Rounding::Up)
        ),
        Attempt::Undefined(msg) => {
            format!("F's Jacobian is undefined on the box of radius {r_text}: {msg}")
        }
    }
}
