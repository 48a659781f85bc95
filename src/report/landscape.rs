//! The certificate landscape: the margin sigma_bar - sigma_under of C2/C3 as a function of
//! the transform T(alpha_1..alpha_q), evaluated in `Mode::Approx` (the floating-point
//! estimates the transform search ranks candidates with). For q = 2 a map over
//! (alpha_1, alpha_2); for q = 1 or q >= 3 one slice per alpha_k through the optimum; none
//! for q = 0 (there is no transform).
//!
//! The window: the certified region (margin > 0) can be a small island inside the search box
//! [-h, h]^q, so a coarse pass over the whole box finds the island's bounding box, which is
//! widened by one coarse step (the boundary lies within one step of the last positive
//! sample) and then by 25% of its extent on each side; it always contains the certificate's
//! transform. A fine grid over that window is what is returned. Evaluations run in parallel
//! and are collected in order, so the result is deterministic.

use crate::certify::{self, evaluate_with, Certificate, CertifyError, Mode};
use crate::interval::Interval;
use crate::network::Network;
use crate::spec::{Norm, Objective, Spec};
use rayon::prelude::*;

/// Coarse samples per axis over the whole box (map, slices).
const COARSE: (usize, usize) = (81, 201);
/// Fine samples per axis over the window (map, slices).
const FINE: (usize, usize) = (161, 321);

/// One slice: margin against alpha_k with the other alphas at the optimum.
#[derive(Clone, Debug, PartialEq)]
pub struct Slice {
    /// k (0-based: alpha_{k+1}).
    pub k: usize,
    /// Samples of alpha_k, increasing.
    pub alpha: Vec<f64>,
    /// Margin at each sample (NaN where the evaluation failed).
    pub margin: Vec<f64>,
}

/// What the landscape holds.
#[derive(Clone, Debug, PartialEq)]
pub enum LandscapeKind {
    /// q = 2: `margin[r * alpha1.len() + c]` at (alpha_1 = `alpha1[c]`, alpha_2 = `alpha2[r]`);
    /// NaN where the evaluation failed.
    Map {
        alpha1: Vec<f64>,
        alpha2: Vec<f64>,
        margin: Vec<f64>,
    },
    /// q = 1 or q >= 3: one slice per alpha_k.
    Slices(Vec<Slice>),
}

/// The margin of C2/C3 over the transform, around the certificate's transform.
#[derive(Clone, Debug, PartialEq)]
pub struct Landscape {
    /// Per alpha_k: the window shown (lo, hi).
    pub axes: Vec<(f64, f64)>,
    pub kind: LandscapeKind,
    /// The certificate's transform (alpha_1..alpha_q).
    pub optimum: Vec<f64>,
    /// The approximate margin at the optimum (same evaluation as the grid).
    pub optimum_margin: f64,
    /// The certificate's rigorous margin (a lower bound of the true one).
    pub certified_margin: f64,
    /// What the optimum optimises, e.g. "min γ", or "fixed" for a given transform.
    pub objective_label: String,
    /// The norm p of the certificate.
    pub norm: Norm,
    /// h: the search box [-h, h]^q.
    pub search_box: f64,
}

/// The approximate margin sigma_bar - sigma_under at the transform `alpha` (NaN on failure).
fn margin_at(p: &certify::Problem, alpha: &[f64]) -> f64 {
    let iv: Vec<Interval> = alpha.iter().map(|&a| Interval::point(a)).collect();
    evaluate_with(p, &iv, Mode::Approx, false).map_or(f64::NAN, |ev| ev.margin())
}

/// n points from lo to hi inclusive.
fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64)
        .collect()
}

/// The window on one axis: the positive samples' range widened by one step and 25% per
/// side, always containing `opt`; the whole box when no sample is positive.
fn window(samples: &[f64], positive: &[bool], opt: f64, h: f64) -> (f64, f64) {
    let step = samples[1] - samples[0];
    let pos: Vec<f64> = samples
        .iter()
        .zip(positive)
        .filter(|(_, &p)| p)
        .map(|(&a, _)| a)
        .collect();
    let (mut lo, mut hi) = match (pos.first(), pos.last()) {
        (Some(&a), Some(&b)) => (a - step, b + step),
        _ => (-h, h),
    };
    lo = lo.min(opt);
    hi = hi.max(opt);
    let pad = 0.25 * (hi - lo).max(step);
    (lo - pad, hi + pad)
}

fn objective_label(cert: &Certificate) -> String {
    match cert.search.as_ref().map(|s| s.objective) {
        Some(Objective::Gain) => "min γ".into(),
        Some(Objective::Margin) => "max margin".into(),
        Some(Objective::Rate) => "max λ̂".into(),
        None => "fixed".into(),
    }
}

/// The landscape of the certificate `cert` of `spec` on `net`; `None` for q = 0.
///
/// # Errors
/// Those of [`certify::problem`] (they would have stopped `certify` already).
pub fn landscape(
    spec: &Spec,
    net: &Network,
    cert: &Certificate,
) -> Result<Option<Landscape>, CertifyError> {
    let q = cert.transform.len();
    if q == 0 {
        return Ok(None);
    }
    let (p, _) = certify::problem(spec, net, cert.norm)?;
    let h = cert
        .search
        .as_ref()
        .map_or(crate::spec::DEFAULT_TRANSFORM_BOX, |s| s.transform_box); // fixed: the default box
    let opt = cert.transform.clone();
    let (kind, axes) = if q == 2 {
        let coarse = linspace(-h, h, COARSE.0);
        let nc = coarse.len();
        let cm: Vec<f64> = (0..nc * nc)
            .into_par_iter()
            .map(|k| margin_at(&p, &[coarse[k % nc], coarse[k / nc]]))
            .collect();
        // A column (alpha_1 sample) or row (alpha_2 sample) is positive when any cell is.
        let col_pos: Vec<bool> = (0..nc)
            .map(|c| (0..nc).any(|r| cm[r * nc + c] > 0.0))
            .collect();
        let row_pos: Vec<bool> = (0..nc)
            .map(|r| (0..nc).any(|c| cm[r * nc + c] > 0.0))
            .collect();
        let ax = [
            window(&coarse, &col_pos, opt[0], h),
            window(&coarse, &row_pos, opt[1], h),
        ];
        let a1 = linspace(ax[0].0, ax[0].1, FINE.0);
        let a2 = linspace(ax[1].0, ax[1].1, FINE.0);
        let n1 = a1.len();
        let margin: Vec<f64> = (0..n1 * a2.len())
            .into_par_iter()
            .map(|k| margin_at(&p, &[a1[k % n1], a2[k / n1]]))
            .collect();
        (
            LandscapeKind::Map {
                alpha1: a1,
                alpha2: a2,
                margin,
            },
            ax.to_vec(),
        )
    } else {
        let along = |k: usize, xs: &[f64]| -> Vec<f64> {
            xs.par_iter()
                .map(|&x| {
                    let mut a = opt.clone();
                    a[k] = x;
                    margin_at(&p, &a)
                })
                .collect()
        };
        let mut slices = Vec::with_capacity(q);
        let mut axes = Vec::with_capacity(q);
        for (k, &opt_k) in opt.iter().enumerate() {
            let coarse = linspace(-h, h, COARSE.1);
            let pos: Vec<bool> = along(k, &coarse).iter().map(|&m| m > 0.0).collect();
            let w = window(&coarse, &pos, opt_k, h);
            let alpha = linspace(w.0, w.1, FINE.1);
            let margin = along(k, &alpha);
            slices.push(Slice { k, alpha, margin });
            axes.push(w);
        }
        (LandscapeKind::Slices(slices), axes)
    };
    Ok(Some(Landscape {
        axes,
        kind,
        optimum_margin: margin_at(&p, &opt),
        optimum: opt,
        certified_margin: cert.margin,
        objective_label: objective_label(cert),
        norm: cert.norm,
        search_box: h,
    }))
}
