//! The right-hand side of the bound (5) of Proposition 1, generalised to q layers:
//!
//! ```text
//! max_i |x_i(t) - x_i*(t)|_p <= kappa e^{-lambda_hat (t - t0)} (H_x + H_zeta) + gamma W
//! H_x    = max_i sup_{s in [t0 - tau_max, t0]} |x_i(s) - x_i*(s)|_p
//! H_zeta = max_i sup_{s in [t0 - tau_max, t0]} sum_{k=1..q} |r_{i,k}(s) + dbar_i^{(k-1)}(s)|_p
//! W      = max_i sup_{t in [t0, T]} |w_i(t)|_p
//! ```
//!
//! with zeta_{i,k} = r_{i,k} + dbar_i^{(k-1)} the seed's change of variables (the (k-1)-th
//! derivative of the polynomial part dbar_i(t) = sum_m dbar_{i,m} t^m). It applies only when
//! every polynomial part has degree < q: then zeta_q' carries no polynomial remainder.
//! H_zeta and W are rigorous upper bounds by interval evaluation (W on 4,096 pieces of
//! [t0, T]); the history of the closed loop is constant (offsets, r = 0).
//! The offsets and polynomial coefficients enter as [`written`] enclosures: each double
//! widened by one ulp on either side, which holds both the double the simulation integrates
//! and the decimal the spec wrote (a decimal parses to a neighbouring double), so the bound
//! holds for both systems.

use crate::certify::Certificate;
use crate::expr::Expr;
use crate::interval::{add_up, mul_up, Interval};
use crate::spec::Norm;

/// The constants of (5) for one simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct Eq5Terms {
    pub kappa: f64,
    pub lambda_hat: f64,
    pub gamma: f64,
    pub norm: Norm,
    /// H_x: the largest initial error over the history (an upper bound).
    pub h_x: f64,
    /// H_zeta: the largest sum over the layers of |zeta_{i,k}| over the history (an upper
    /// bound).
    pub h_zeta: f64,
    /// H_x + H_zeta, rounded up.
    pub history: f64,
    /// W.
    pub residual: f64,
}

impl Eq5Terms {
    /// The bound at time t (t0 = 0), rounded up.
    pub fn at(&self, t: f64) -> f64 {
        let decay = (Interval::point(-self.lambda_hat) * Interval::point(t))
            .exp()
            .hi();
        add_up(
            mul_up(mul_up(self.kappa, decay), self.history),
            mul_up(self.gamma, self.residual),
        )
    }
}

/// Why the bound (5) does not apply.
#[derive(Clone, Debug, PartialEq)]
pub enum NotApplicable {
    NotCertified,
    /// A disturbance's polynomial part has degree >= q (agent, degree).
    PolynomialDegree {
        agent: usize,
        degree: usize,
        layers: usize,
    },
    /// The residual could not be bounded on [0, T].
    Residual {
        agent: usize,
        reason: String,
    },
}

impl std::fmt::Display for NotApplicable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NotApplicable::NotCertified => write!(f, "C1-C3 are not certified, so (5) does not apply"),
            NotApplicable::PolynomialDegree { agent, degree, layers } => write!(
                f,
                "the disturbance on agent {agent} is polynomial of degree {degree}, but {layers} layers reject degrees < {layers} only"
            ),
            NotApplicable::Residual { agent, reason } => {
                write!(f, "the residual disturbance on agent {agent} cannot be bounded: {reason}")
            }
        }
    }
}

/// |v|_p of an interval vector, rounded up.
fn norm_up(v: &[Interval], p: Norm) -> f64 {
    crate::measure::vec_norm_upper(v, p)
}

/// An enclosure of the number a spec gave as the double `v`: the decimal it was read from
/// rounds to `v`, so it lies within one ulp of it (and an exact double is inside too).
pub fn written(v: f64) -> Interval {
    // Also for 0: a decimal such as 1e-400 underflows to it.
    Interval::new(v.next_down(), v.next_up())
}

/// An enclosure of the (k-1)-th derivative of sum_m c_m s^m over s in `s` (one component).
fn poly_derivative(coeffs: &[f64], order: usize, s: Interval) -> Interval {
    let mut acc = Interval::ZERO;
    for (m, &c) in coeffs.iter().enumerate().skip(order) {
        // d^order/ds^order s^m = m!/(m - order)! s^(m - order), exact for the small m here.
        let falling: f64 = ((m - order + 1)..=m).map(|v| v as f64).product();
        let pw = s.powi((m - order) as i32).unwrap_or(Interval::ENTIRE);
        acc += written(c) * Interval::point(falling) * pw;
    }
    acc
}

/// The disturbance data (5) needs, per disturbed agent.
pub struct DisturbanceTerms<'a> {
    pub agent: usize,
    /// dbar_{i,m}: one vector of length n per power m.
    pub polynomial: &'a [Vec<f64>],
    /// w_i: n expressions in t (empty for none).
    pub residual: &'a [Expr],
}

/// Assemble the terms of (5): `offsets` are the history offsets |x_i - x_i*| per agent (p-norm
/// upper bounds), `layers` = q, `tau_max`, horizon T.
pub fn terms(
    cert: &Certificate,
    layers: usize,
    dimension: usize,
    tau_max: f64,
    horizon: f64,
    offsets: f64,
    disturbances: &[DisturbanceTerms<'_>],
) -> Result<Eq5Terms, NotApplicable> {
    let (Some(lambda_hat), Some(gamma)) = (cert.lambda_hat, cert.gamma) else {
        return Err(NotApplicable::NotCertified);
    };
    if !cert.certified() {
        return Err(NotApplicable::NotCertified);
    }
    let p = cert.norm;
    let hist = Interval::new(-tau_max, 0.0);
    let mut h_zeta = 0.0_f64;
    let mut w = 0.0_f64;
    for d in disturbances {
        let degree = crate::spec::polynomial_degree(d.polynomial);
        if let Some(degree) = degree.filter(|_| !crate::spec::layers_reject(layers, degree)) {
            return Err(NotApplicable::PolynomialDegree {
                agent: d.agent,
                degree,
                layers,
            });
        }
        let mut sum = 0.0;
        for k in 1..=layers {
            let v: Vec<Interval> = (0..dimension)
                .map(|c| {
                    let coeffs: Vec<f64> = d.polynomial.iter().map(|m| m[c]).collect();
                    poly_derivative(&coeffs, k - 1, hist)
                })
                .collect();
            sum = add_up(sum, norm_up(&v, p));
        }
        h_zeta = h_zeta.max(sum);
        if !d.residual.is_empty() {
            const PIECES: usize = 4096;
            for j in 0..PIECES {
                let a = horizon * j as f64 / PIECES as f64;
                let b = (horizon * (j + 1) as f64 / PIECES as f64).max(a);
                let t = Interval::new(a, b);
                let mut v = Vec::with_capacity(dimension);
                for e in d.residual {
                    let x = e.eval_interval(Interval::ZERO, t).map_err(|err| {
                        NotApplicable::Residual {
                            agent: d.agent,
                            reason: err.message,
                        }
                    })?;
                    v.push(x);
                }
                w = w.max(norm_up(&v, p));
            }
        }
    }
    Ok(Eq5Terms {
        kappa: cert.kappa,
        lambda_hat,
        gamma,
        norm: p,
        h_x: offsets,
        h_zeta,
        history: add_up(offsets, h_zeta),
        residual: w,
    })
}
