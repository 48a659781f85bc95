//! Everything a report shows, computed once: the certificate, the simulation (recorded for
//! the figures), the sweep over the number of circles, the certificate landscape over the
//! transform and the delay trade-off.

use super::delay::{self, DelayTradeoff};
use super::landscape::{self, Landscape};
use crate::certify::{certify, Certificate, CertifyOptions};
use crate::network::Network;
use crate::sim::{self, Simulation, Sweep};
use crate::spec::{Spec, TopologyKind};

/// Trajectory sampling for the deviation figures (the seed's Fig. 4 resolves 0.1 s easily).
pub const RECORD_EVERY: f64 = 0.1;

/// Why a report could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    /// The spec describes something the library rejects (bad input).
    #[error("{0}")]
    Input(String),
    /// A computation failed (an internal error).
    #[error("{0}")]
    Internal(String),
}

/// The results a report is made of.
pub struct Analysis {
    pub spec: Spec,
    pub net: Network,
    pub cert: Certificate,
    pub sim: Simulation,
    /// The circles family simulated for 1..=K circles (circles topology only).
    pub sweep: Option<Sweep>,
    pub landscape: Option<Landscape>,
    pub delay: Option<DelayTradeoff>,
}

/// Stages reported to a progress display.
pub const STAGES: [&str; 5] = [
    "certificate",
    "simulation",
    "sweep over circles",
    "landscape",
    "figures and documents",
];

/// Certify, simulate, sweep and map the landscape of `spec`. `progress(stage)` is called as
/// each stage of [`STAGES`] starts.
pub fn analyse(spec: Spec, progress: &dyn Fn(usize)) -> Result<Analysis, AnalysisError> {
    progress(0);
    let net = Network::build(&spec.topology).map_err(|e| AnalysisError::Input(e.to_string()))?;
    let cert = certify(&spec, &net, &CertifyOptions::from_spec(&spec))
        .map_err(|e| AnalysisError::Input(e.to_string()))?;
    progress(1);
    let mut opts = sim::SimOptions::from_spec(&spec);
    opts.record_every = Some(RECORD_EVERY);
    let sim = sim::simulate(&spec, &net, &cert, &opts, None)
        .map_err(|e| AnalysisError::Internal(e.to_string()))?;
    progress(2);
    let sweep = match spec.topology.kind {
        TopologyKind::Circles { circles } => {
            let ks: Vec<usize> = (1..=circles).collect();
            let plain = sim::SimOptions::from_spec(&spec);
            Some(
                sim::sweep(&spec, &cert, &ks, &plain, &|| {})
                    .map_err(|e| AnalysisError::Internal(e.to_string()))?,
            )
        }
        _ => None,
    };
    progress(3);
    let landscape = landscape::landscape(&spec, &net, &cert)
        .map_err(|e| AnalysisError::Internal(e.to_string()))?;
    let delay = delay::delay_tradeoff(&cert).ok();
    Ok(Analysis {
        spec,
        net,
        cert,
        sim,
        sweep,
        landscape,
        delay,
    })
}
