//! Step-size control: the error norm, the PI controller of `DOPRI5`, the first step.

use super::{DdeSettings, SimError};
use crate::sim::par;

/// Safety factor on the predicted optimal step.
const SAFETY: f64 = 0.9;
/// The step may shrink by at most this factor after an accepted step...
const MAX_SHRINK: f64 = 5.0;
/// ...and grow by at most this one.
const MAX_GROWTH: f64 = 10.0;
/// PI exponents: err^(1/5 - 0.75 beta) / err_prev^beta.
const BETA: f64 = 0.04;
const EXPO1: f64 = 0.2 - 0.75 * BETA;

/// err = sqrt(mean((e_i / (atol + rtol max(|y_i - c_i|, |y_new_i - c_new_i|)))^2)), with
/// (c, c_new) the origin of the system's error coordinates at the step's two ends (`None`:
/// c = c_new = 0) and e_i = `e(i)`. The terms are computed in parallel into `terms` (at
/// least `y.len()` entries), then added in one pass in the order of i: the sum of the
/// sequential loop, bit for bit, for any number of threads.
pub fn error_norm(
    e: impl Fn(usize) -> f64 + Sync,
    y: &[f64],
    y_new: &[f64],
    origin: Option<(&[f64], &[f64])>,
    rtol: f64,
    atol: f64,
    terms: &mut [f64],
) -> f64 {
    let n = y.len();
    par::for_chunks(&mut terms[..n], par::COMPONENTS, |start, part| {
        for (k, term) in part.iter_mut().enumerate() {
            let i = start + k;
            let sk = match origin {
                None => atol + rtol * y[i].abs().max(y_new[i].abs()),
                Some((c, c_new)) => {
                    atol + rtol * (y[i] - c[i]).abs().max((y_new[i] - c_new[i]).abs())
                }
            };
            let q = e(i) / sk;
            *term = q * q;
        }
    });
    let sum = terms[..n].iter().fold(0.0, |sum, term| sum + term);
    (sum / n.max(1) as f64).sqrt()
}

/// The PI step-size controller with its memory of the last accepted error.
pub struct Controller {
    err_prev: f64,
    rejected_last: bool,
}

/// What the controller decided about one attempt.
pub struct Decision {
    /// Whether the step is accepted.
    pub accept: bool,
    /// The next step size to try.
    pub h_next: f64,
}

impl Controller {
    /// A controller with no history.
    pub fn new() -> Self {
        Controller {
            err_prev: 1e-4,
            rejected_last: false,
        }
    }

    /// Judges a step of size h with error norm err (finite).
    pub fn decide(&mut self, h: f64, err: f64) -> Decision {
        let fac11 = err.powf(EXPO1);
        if err <= 1.0 {
            let fac =
                (fac11 / self.err_prev.powf(BETA) / SAFETY).clamp(1.0 / MAX_GROWTH, MAX_SHRINK);
            let mut h_next = h / fac;
            if self.rejected_last {
                h_next = h_next.min(h);
            }
            self.err_prev = err.max(1e-4);
            self.rejected_last = false;
            Decision {
                accept: true,
                h_next,
            }
        } else {
            self.rejected_last = true;
            Decision {
                accept: false,
                h_next: h / (fac11 / SAFETY).min(MAX_SHRINK),
            }
        }
    }

    /// Notes a rejection forced by a non-finite error estimate.
    pub fn reject_non_finite(&mut self) {
        self.rejected_last = true;
    }
}

/// Hairer's initial step, in the weighted norm ||v|| = sqrt(mean((v_i / (atol + rtol |y0_i|))^2)):
/// h0 = 0.01 ||y0|| / ||f0||, an Euler step to estimate d2 = ||y''|| from f1 = f(t0 + h0,
/// y0 + h0 f0), and h = min(100 h0, (0.01 / max(||f0||, d2))^(1/5), h_max).
/// `f_at(h0, y, f1)` evaluates f at (t0 + h0, y) into f1; `scratch` and `f1` have dim(y0).
pub fn initial_step(
    y0: &[f64],
    f0: &[f64],
    settings: &DdeSettings,
    scratch: &mut [f64],
    f1: &mut [f64],
    mut f_at: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), SimError>,
) -> Result<f64, SimError> {
    let (rtol, atol, h_max) = (settings.rtol, settings.atol, settings.h_max);
    let norm = |v: &mut dyn Iterator<Item = f64>| {
        let mut sum = 0.0;
        let mut n = 0usize;
        for (x, y) in v.zip(y0) {
            let q = x / (atol + rtol * y.abs());
            sum += q * q;
            n += 1;
        }
        (sum / n.max(1) as f64).sqrt()
    };
    let d0 = norm(&mut y0.iter().copied());
    let d1 = norm(&mut f0.iter().copied());
    let h0 = if d0 <= 1e-10 || d1 <= 1e-10 {
        1e-6
    } else {
        0.01 * d0 / d1
    }
    .min(h_max);
    for ((s, y), f) in scratch.iter_mut().zip(y0).zip(f0) {
        *s = y + h0 * f;
    }
    f_at(h0, scratch, f1)?;
    let d2 = norm(&mut f1.iter().zip(f0).map(|(a, b)| a - b)) / h0;
    let dmax = d1.max(d2);
    let h1 = if dmax <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / dmax).powf(0.2)
    };
    Ok((100.0 * h0).min(h1).min(h_max))
}
