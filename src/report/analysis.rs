//! Everything a report shows, computed once: the certificate, the simulation (recorded for
//! the figures), the sweep over the sizes of the spec's family (circles, ring, path or square
//! grid), the certificate landscape over the transform and the delay trade-off.

use super::delay::{self, DelayTradeoff, SpecDelay};
use super::landscape::{self, Landscape};
use super::link_delays::{link_delay_facts, LinkDelayFacts};
use crate::certify::{certify, Certificate, CertifyOptions};
use crate::network::{Family, Network};
use crate::sim::{self, Simulation, Sweep, SweepRun};
use crate::spec::{Spec, TopologyKind};

/// Trajectory sampling for the deviation figures (the seed's Fig. 4 resolves 0.1 s easily).
pub const RECORD_EVERY: f64 = 0.1;

/// The most instances the report's sweep simulates. A family with more sizes from its
/// smallest to the spec's (a ring of 50 has 48) is swept at this many sizes evenly spread
/// over that range, the smallest and the spec's own included ([`sweep_sizes`]); the report
/// names the sizes it ran. Twenty keep the report of a ring of 50 within twice the seed's
/// time, and every example but the ring is swept at every size.
pub const MAX_SWEEP_RUNS: usize = 20;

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
    /// The spec's family simulated at the sizes of [`sweep_sizes`]; `None` for a network that
    /// is no family's instance ([`Analysis::no_sweep`] says why).
    pub sweep: Option<Sweep>,
    /// Why there is no sweep, in words that follow "not run: ".
    pub no_sweep: Option<String>,
    /// How many sizes the family has from its smallest to the spec's; the sweep ran all of
    /// them or [`MAX_SWEEP_RUNS`] evenly spread (0 without a sweep).
    pub family_sizes: usize,
    /// The report's own simulation concluded on its own, as a sweep of one run: its
    /// deviation along graph distance from the disturbance (the per-distance figure when
    /// there is no sweep).
    pub single: Sweep,
    pub landscape: Option<Landscape>,
    pub delay: Option<DelayTradeoff>,
    /// The links' own delays (`topology.delays`); `None` when every link has
    /// `protocol.delay`.
    pub link_delays: Option<LinkDelayFacts>,
}

impl Analysis {
    /// What the spec's delay is: one on every link, or the links' own, of which the
    /// certificate's tau_max is the largest.
    pub fn spec_delay(&self) -> SpecDelay {
        match self.link_delays {
            Some(_) => SpecDelay::LargestLink,
            None => SpecDelay::Single,
        }
    }
}

/// Stages reported to a progress display.
pub const STAGES: [&str; 5] = [
    "certificate",
    "simulation",
    "sweep over the family's sizes",
    "landscape",
    "figures and documents",
];

/// The sizes the report sweeps the family of `kind` over: its smallest instance (3 agents
/// for a ring, else 1) to the spec's own, circles by their number, rings and paths by their
/// agents, square grids by their side; every size when there are at most
/// [`MAX_SWEEP_RUNS`], else that many evenly spread (size `lo + round(k (hi - lo) / (M - 1))`
/// for k = 0..M), with the number of sizes in the whole range. `Err` says why a topology
/// has no sweep.
pub fn sweep_sizes(kind: &TopologyKind) -> Result<(Vec<usize>, usize), String> {
    let family = Family::of(kind)
        .ok_or_else(|| "an explicit edge list is one network, not a family of sizes".to_string())?;
    if family.sizing().is_none() {
        let TopologyKind::Grid { rows, cols } = kind else {
            return Err("the topology has no size to sweep".into());
        };
        return Err(format!(
            "the {rows} × {cols} grid is not square: its sizes have two parameters, rows and \
             columns, and a sweep runs one (a square grid is swept over its side)"
        ));
    }
    let (lo, hi) = (family.smallest(), family.size());
    if hi < lo {
        return Err(format!(
            "the family's smallest instance has size {lo}, the spec's {hi}"
        ));
    }
    let all = hi - lo + 1;
    if all <= MAX_SWEEP_RUNS {
        return Ok(((lo..=hi).collect(), all));
    }
    let m = MAX_SWEEP_RUNS;
    let sizes = (0..m)
        .map(|k| lo + ((k * (hi - lo)) as f64 / (m - 1) as f64).round() as usize)
        .collect();
    Ok((sizes, all))
}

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
    let single = sim::conclude(None, vec![SweepRun::new(&spec, &net, &sim)]);
    progress(2);
    // A family whose delays or parameters are written per link or agent of its own network
    // has no other sizes to run.
    let runnable = sweep_sizes(&spec.topology.kind).and_then(|(sizes, all)| {
        let (_, sizing) = sim::sizing_of(&spec).map_err(|e| e.to_string())?;
        match sim::check_sizes(&spec, sizing, &sizes) {
            Ok(()) => Ok((sizes, all)),
            Err(sim::SweepError::BadSize { why, .. }) => Err(why),
            Err(e) => Err(e.to_string()),
        }
    });
    let (sweep, no_sweep, family_sizes) = match runnable {
        Ok((sizes, all)) => {
            let plain = sim::SimOptions::from_spec(&spec);
            let sw = sim::sweep(&spec, &cert, &sizes, &plain, &|| {})
                .map_err(|e| AnalysisError::Internal(e.to_string()))?;
            (Some(sw), None, all)
        }
        Err(why) => (None, Some(why), 0),
    };
    progress(3);
    let landscape = landscape::landscape(&spec, &net, &cert)
        .map_err(|e| AnalysisError::Internal(e.to_string()))?;
    let delay = delay::delay_tradeoff(&cert).ok();
    let link_delays = link_delay_facts(&spec, &net);
    Ok(Analysis {
        spec,
        net,
        cert,
        sim,
        sweep,
        no_sweep,
        family_sizes,
        single,
        landscape,
        delay,
        link_delays,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_size_up_to_the_cap_and_an_even_spread_beyond() {
        let circles = sweep_sizes(&TopologyKind::Circles { circles: 10 }).unwrap();
        assert_eq!(circles, ((1..=10).collect(), 10));
        let path = sweep_sizes(&TopologyKind::Path { agents: 20 }).unwrap();
        assert_eq!(path, ((2..=20).collect(), 19));
        let (ring, all) = sweep_sizes(&TopologyKind::Ring { agents: 50 }).unwrap();
        assert_eq!(all, 48);
        assert_eq!(ring.len(), MAX_SWEEP_RUNS);
        assert_eq!((ring[0], ring[MAX_SWEEP_RUNS - 1]), (3, 50));
        assert!(ring.windows(2).all(|w| w[1] > w[0]), "{ring:?}");
        // Even: consecutive sizes differ by 47/19 rounded, 2 or 3.
        assert!(ring.windows(2).all(|w| (2..=3).contains(&(w[1] - w[0]))));
        let grid = sweep_sizes(&TopologyKind::Grid { rows: 4, cols: 4 }).unwrap();
        assert_eq!(grid, ((2..=4).collect(), 3));
    }

    #[test]
    fn a_network_that_is_no_family_says_why() {
        let e = sweep_sizes(&TopologyKind::Grid { rows: 3, cols: 5 }).unwrap_err();
        assert!(e.starts_with("the 3 × 5 grid is not square"), "{e}");
        let e = sweep_sizes(&TopologyKind::Edges {
            agents: 2,
            edges: vec![(0, 1), (1, 0)],
        })
        .unwrap_err();
        assert_eq!(
            e,
            "an explicit edge list is one network, not a family of sizes"
        );
    }
}
