//! The delay trade-off of the seed's Remark 5: the convergence rate lambda_hat of (5) is the
//! positive root of lambda - sigma_bar + sigma_under e^{lambda tau_max} = 0, so it falls as
//! the delay grows, while C1-C3 (hence sigma_bar, sigma_under, kappa and gamma) do not
//! involve the delay: a certificate holds for every tau_max, with lambda_hat -> 0 as tau_max
//! grows.
//!
//! At tau_max = 0 the root is lambda_hat = sigma_bar - sigma_under. The remark says
//! "lambda_hat = sigma_bar when tau_max = 0"; that holds only when sigma_under = 0 (no delayed
//! couplings, the delay-free protocol it compares with). We use the root equation.

use crate::certify::{lambda_lower, Certificate};

/// Delays sampled per decade.
const PER_DECADE: usize = 40;
/// Smallest delay sampled (seconds).
const TAU_MIN: f64 = 1e-3;

/// lambda_hat against tau_max for a fixed certificate.
#[derive(Clone, Debug, PartialEq)]
pub struct DelayTradeoff {
    /// tau_max samples, log-spaced from 1e-3 s to 100 tau_spec (10 s when tau_spec = 0).
    pub taus: Vec<f64>,
    /// The rigorous lower bound of the root at each tau ([`lambda_lower`]).
    pub lambda_hat: Vec<f64>,
    /// gamma = kappa / (sigma_bar - sigma_under): the same for every delay.
    pub gamma: f64,
    /// kappa = ||T||_G ||T^-1||_G.
    pub kappa: f64,
    /// The spec's tau_max.
    pub tau_spec: f64,
    /// lambda_hat at tau_spec (equals the certificate's).
    pub lambda_spec: f64,
    pub sigma_bar: f64,
    pub sigma_under: f64,
    /// lambda_hat at tau_max = 0: sigma_bar - sigma_under (rounded down).
    pub lambda_zero: f64,
    /// The largest delay the certificate covers; `None` = every delay (C1-C3 do not depend
    /// on it). Kept as an option for coupling conditions that would.
    pub largest_certified_delay: Option<f64>,
    /// The delay at which lambda_hat is half of lambda_hat(0) = sigma_bar - sigma_under:
    /// from lambda = g / 2 in the root equation, with g = sigma_bar - sigma_under,
    /// tau_half = (2 / g) ln((sigma_bar + sigma_under) / (2 sigma_under)).
    /// `None` when sigma_under = 0 (then lambda_hat does not depend on the delay).
    pub tau_half: Option<f64>,
}

/// Why there is no trade-off to show.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("the formation is not certified (sigma_bar <= sigma_under), so there is no convergence rate lambda_hat to trade against the delay")]
pub struct NotCertified;

/// What the spec's delay is on the trade-off: one delay on every link, or the links' own
/// delays (`topology.delays`), of which the trade-off's tau_max is the largest.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpecDelay {
    /// Every link has `protocol.delay`: the spec's tau.
    Single,
    /// The links differ: tau_max is the largest link delay.
    LargestLink,
}

impl DelayTradeoff {
    /// A caption for the figure, with the numbers, of a spec with one delay.
    pub fn caption(&self) -> String {
        self.caption_for(SpecDelay::Single)
    }

    /// A caption for the figure, with the numbers, naming the spec's delay as `spec` is.
    pub fn caption_for(&self, spec: SpecDelay) -> String {
        use super::numbers::Quantity;
        let (up, down) = (|x| Quantity::Upper.text(x), |x| Quantity::Lower.text(x));
        let tau = Quantity::Input.text(self.tau_spec);
        let (sym, lead, involve, at_spec) = match spec {
            SpecDelay::Single => ("τ", "", "τ", format!("the spec's τ = {tau} s")),
            SpecDelay::LargestLink => (
                "τ_max",
                "The links have delays of their own; λ̂ depends on them only through the \
                 largest, τ_max, on the horizontal axis. ",
                "the delays",
                format!("the spec's largest link delay τ_max = {tau} s"),
            ),
        };
        let half = match self.tau_half {
            Some(t) => format!("; it halves at {sym} = {} s", Quantity::Time.text(t)),
            None => String::new(),
        };
        format!(
            "{lead}The certificate holds for every delay: C1–C3 do not involve {involve}, so \
             γ = {} for all {sym}. The rate λ̂ falls from σ̄ − σ̲ = {} 1/s at {sym} = 0 to {} 1/s \
             at {at_spec}{half}.",
            up(self.gamma),
            down(self.lambda_zero),
            down(self.lambda_spec),
        )
    }
}

/// The trade-off of a certified certificate.
///
/// # Errors
/// [`NotCertified`] when the certificate has no rate (sigma_bar <= sigma_under).
pub fn delay_tradeoff(cert: &Certificate) -> Result<DelayTradeoff, NotCertified> {
    let (sb, su) = (cert.sigma_bar, cert.sigma_under);
    let gamma = cert.gamma.ok_or(NotCertified)?;
    if !cert.certified() {
        return Err(NotCertified);
    }
    let lambda = |tau: f64| lambda_lower(sb, su, tau).ok_or(NotCertified);
    let tau_spec = cert.tau_max;
    let tau_hi = 100.0 * if tau_spec > 0.0 { tau_spec } else { 0.1 };
    let decades = (tau_hi / TAU_MIN).log10();
    let n = (decades * PER_DECADE as f64).ceil().max(1.0) as usize;
    let taus: Vec<f64> = (0..=n)
        .map(|k| TAU_MIN * 10f64.powf(decades * k as f64 / n as f64))
        .collect();
    let lambda_hat = taus.iter().map(|&t| lambda(t)).collect::<Result<_, _>>()?;
    let g = sb - su;
    let tau_half = (su > 0.0).then(|| 2.0 / g * ((sb + su) / (2.0 * su)).ln());
    Ok(DelayTradeoff {
        taus,
        lambda_hat,
        gamma,
        kappa: cert.kappa,
        tau_spec,
        lambda_spec: lambda(tau_spec)?,
        sigma_bar: sb,
        sigma_under: su,
        lambda_zero: lambda(0.0)?,
        largest_certified_delay: None,
        tau_half,
    })
}
