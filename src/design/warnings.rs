//! Warnings on a design that certifies but says little: the optimum sits on a constraint that
//! makes it vacuous.
//!
//! * The coupling objective pushes the margin down to `design.min_margin`; with a margin that
//!   small, gamma = kappa / margin is huge and the bound (5) amplifies the residual
//!   disturbance by more than [`GAMMA_VACUOUS`]: the certificate holds but bounds nothing
//!   useful. The constraint to add is a larger `design.min_margin` (or the gain objective).
//! * The margin and gain objectives prefer no delayed coupling at all (the delayed couplings
//!   only ever cost margin): when every designed delayed gain is 0, the network has no delayed
//!   coupling and, without instant gains, the agents are decoupled, each following the leader
//!   on its own. The constraint to add is a lower bound on the delayed gains (or keeping the
//!   spec's delayed gains fixed, or the coupling objective).

use super::Design;
use crate::spec::GainKind;

/// gamma above this with the margin at its floor makes the optimum vacuous.
pub const GAMMA_VACUOUS: f64 = 1e4;
/// "At min_margin": the certified margin is within 1% of design.min_margin.
const AT_FLOOR: f64 = 1.01;
/// A designed delayed gain this small (absolute) counts as 0.
const ZERO_GAIN: f64 = 1e-9;

/// Why a design's optimum is vacuous.
#[derive(Clone, Debug, PartialEq)]
pub enum Warning {
    /// The margin sits at design.min_margin and gamma exceeds [`GAMMA_VACUOUS`].
    MarginAtFloor {
        margin: f64,
        min_margin: f64,
        gamma: f64,
        kappa: f64,
    },
    /// Every designed delayed gain is 0; `instant_zero`: no instant coupling either; `keep`:
    /// design.free without "delayed" (as TOML), when that is not empty.
    Decoupled {
        instant_zero: bool,
        keep: Option<String>,
    },
}

/// The smallest power of ten >= x (x > 0), as a decimal ("0.01", "1", "100").
fn power_of_ten_above(x: f64) -> String {
    if !(x.is_finite() && x > 0.0) {
        return format!("{x}");
    }
    let text = |k: i32| {
        if k < 0 {
            format!("0.{}1", "0".repeat((-k - 1) as usize))
        } else {
            format!("1{}", "0".repeat(k as usize))
        }
    };
    let mut k = x.log10().floor() as i32;
    while text(k).parse::<f64>().is_ok_and(|v| v < x) {
        k += 1;
    }
    text(k)
}

impl Warning {
    pub fn kind(&self) -> &'static str {
        match self {
            Warning::MarginAtFloor { .. } => "margin_at_min_margin",
            Warning::Decoupled { .. } => "delayed_gains_zero",
        }
    }

    pub fn message(&self) -> String {
        match *self {
            Warning::MarginAtFloor {
                margin,
                min_margin,
                gamma,
                kappa,
            } => {
                let need = kappa / 1e3;
                format!(
                    "the optimum is vacuous: the margin {margin:.3e} sits at design.min_margin = {min_margin:e} and gamma = {gamma:.3e} > {GAMMA_VACUOUS:e}, so the bound (5) lets the residual disturbance grow more than 10^4-fold; add the constraint that makes the bound useful: raise design.min_margin (gamma <= 1e3 at this transform's kappa = {kappa:.4} needs a margin >= {need:.2e}, e.g. --set design.min_margin={}), or use --objective gain",
                    power_of_ten_above(need)
                )
            }
            Warning::Decoupled {
                instant_zero,
                ref keep,
            } => format!(
                "the optimum is vacuous: every designed delayed gain is 0, so the designed network has no delayed coupling{}; add a lower bound on the delayed gains (design.bounds = [lo, hi] with lo > 0; it bounds every free gain){}, or use --objective coupling with a design.min_margin that keeps gamma useful",
                if instant_zero {
                    " and, without instant gains, the agents are decoupled: each follows the leader on its own"
                } else {
                    ""
                },
                keep.as_ref().map_or(String::new(), |k| format!(
                    ", keep the spec's delayed gains (--set 'design.free={k}')"
                ))
            ),
        }
    }
}

/// The warnings that apply to `d`.
pub fn check(d: &Design) -> Vec<Warning> {
    let mut out = Vec::new();
    let c = &d.certificate;
    let mm = d.settings.min_margin;
    if let Some(gamma) = c.gamma {
        if c.margin <= AT_FLOOR * mm && gamma > GAMMA_VACUOUS {
            out.push(Warning::MarginAtFloor {
                margin: c.margin,
                min_margin: mm,
                gamma,
                kappa: c.kappa,
            });
        }
    }
    let p = &d.spec.protocol;
    if d.settings.free.contains(&GainKind::Delayed)
        && p.delayed_gains.iter().all(|g| g.abs() <= ZERO_GAIN)
    {
        let rest: Vec<String> = d
            .settings
            .free
            .iter()
            .filter(|k| **k != GainKind::Delayed)
            .map(|k| format!("\"{}\"", super::output::gain_name(*k)))
            .collect();
        out.push(Warning::Decoupled {
            instant_zero: p.instant_gains.iter().all(|g| g.abs() <= ZERO_GAIN),
            keep: (!rest.is_empty()).then(|| format!("[{}]", rest.join(", "))),
        });
    }
    out
}
