//! The links' own delays tau_ij (`topology.delays`, DESIGN.md "General networks") as the
//! report shows them, computed once from the spec and the network: the figure, the words of
//! the model section, the table of the links and its LaTeX all read these facts. C1-C3 do not
//! involve the delays; only the rate lambda_hat does, through tau_max, the largest bound, so
//! the facts name the link (or links) that attains it.

use super::numbers::Quantity;
use crate::network::Network;
use crate::spec::{Delay, Spec};

/// Up to this many links the report draws one bar per link and lists the links in a table
/// (each row of a bar chart needs about 10 pt for its 8 pt label, and a column figure is at
/// most 252 pt tall); more links are drawn as their cumulative count and not listed.
pub const FEW_LINKS: usize = 20;

/// One link's delay: agent `listener` hears agent `heard` with a delay of at most `bound`.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkDelay {
    /// i, the listening agent.
    pub listener: usize,
    /// j, the agent heard.
    pub heard: usize,
    /// tau_ij for a constant delay, the spec's `max` of a time-varying one.
    pub bound: f64,
    /// The expression tau_ij(t) of a time-varying delay (canonical form); `None` for a
    /// constant.
    pub expr: Option<String>,
}

impl LinkDelay {
    /// `i ← j`.
    pub fn name(&self) -> String {
        format!("{} ← {}", self.listener, self.heard)
    }
}

/// The links' delays and what the report says of them.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkDelayFacts {
    /// Every link, in the spec's order (`topology.delays[k]`: the edges' order, or the CSV
    /// matrix row by row).
    pub links: Vec<LinkDelay>,
    /// How many distinct delays the links have (the network's: constants by value,
    /// time-varying ones by expression and bound).
    pub distinct: usize,
    /// The smallest bound over the links.
    pub smallest: f64,
    /// tau_max, the largest bound over the links, as written.
    pub largest: f64,
    /// The indices into `links` of the links whose bound is `largest`, in the spec's order.
    pub attaining: Vec<usize>,
    /// How many links have a time-varying delay.
    pub varying: usize,
    /// The CSV file the delays came from, as the spec wrote its path; `None` inline.
    pub file: Option<String>,
}

impl LinkDelayFacts {
    /// Few enough links to draw one bar and one table row each ([`FEW_LINKS`]).
    pub fn few(&self) -> bool {
        self.links.len() <= FEW_LINKS
    }

    /// Whether link k attains tau_max.
    pub fn attains(&self, k: usize) -> bool {
        self.attaining.binary_search(&k).is_ok()
    }

    /// The link that attains tau_max in words: `link 1 ← 2 (agent 1 hears agent 2)` (with
    /// `; the bound of its time-varying delay` for one), or `3 links, the first link 1 ← 2
    /// (agent 1 hears agent 2)` when several share it.
    pub fn attaining_words(&self) -> String {
        let Some(&k) = self.attaining.first() else {
            return String::new();
        };
        let l = &self.links[k];
        let varying = if l.expr.is_some() {
            "; the bound of its time-varying delay"
        } else {
            ""
        };
        let one = format!(
            "link {} (agent {} hears agent {}{varying})",
            l.name(),
            l.listener,
            l.heard
        );
        match self.attaining.len() {
            1 => one,
            n => format!("{n} links, the first {one}"),
        }
    }

    /// The model section's sentence on the delays: where they came from, how many links and
    /// distinct delays, the smallest and the largest, the link that attains tau_max, and what
    /// the certificate does with them; `figure` is the number of the links' figure when it
    /// is drawn.
    pub fn words(&self, figure: Option<usize>) -> String {
        let plain = |x| Quantity::LinkDelay.text(x);
        let from = match &self.file {
            Some(file) => format!(
                "from the N × N matrix in {file} (row i, column j: the delay with which agent \
                 i hears agent j)"
            ),
            None => "given per edge in topology.delays, in the order of the edges".to_string(),
        };
        let distinct = match self.distinct {
            1 => "one delay shared by all".to_string(),
            k => format!("{k} distinct delays"),
        };
        let range = if self.smallest < self.largest {
            format!(
                "from {} s to {} s",
                plain(self.smallest),
                plain(self.largest)
            )
        } else {
            format!("each {} s", plain(self.largest))
        };
        let varying = match self.varying {
            0 => String::new(),
            1 => ", one of them time-varying (counted by its bound)".to_string(),
            k => format!(", {k} of them time-varying (each counted by its bound)"),
        };
        let refs = match (figure, self.few()) {
            (Some(n), true) => format!(" (drawn in Fig. {n}; Table 4 lists the links)"),
            (Some(n), false) => format!(" (drawn in Fig. {n})"),
            (None, true) => " (Table 4 lists the links)".to_string(),
            (None, false) => String::new(),
        };
        format!(
            "Each link has its own delay τ_ij(t), {from}: {} links, {distinct}, {range}{varying}. \
             The largest, τ_max = {} s, is the delay of {}. C1–C3 do not involve the delays; \
             the rate λ̂ of the bound (5) is computed with τ_max{refs}.",
            self.links.len(),
            plain(self.largest),
            self.attaining_words(),
        )
    }
}

/// The facts of `spec`'s link delays; `None` when every link has `protocol.delay` (then the
/// report is the single-delay one).
pub fn link_delay_facts(spec: &Spec, net: &Network) -> Option<LinkDelayFacts> {
    let d = spec.topology.delays.as_ref()?;
    let links: Vec<LinkDelay> = d
        .links
        .iter()
        .zip(&d.delays)
        .map(|(&(i, j), tau)| LinkDelay {
            listener: i,
            heard: j,
            bound: tau.max(),
            expr: match tau {
                Delay::Constant(_) => None,
                Delay::Varying { expr, .. } => Some(expr.to_string()),
            },
        })
        .collect();
    let largest = links.iter().map(|l| l.bound).fold(0.0, f64::max);
    let smallest = links.iter().map(|l| l.bound).fold(f64::INFINITY, f64::min);
    let attaining = (0..links.len())
        .filter(|&k| links[k].bound.total_cmp(&largest).is_eq())
        .collect();
    Some(LinkDelayFacts {
        distinct: net.delays().map_or(links.len(), |n| n.distinct.len()),
        varying: links.iter().filter(|l| l.expr.is_some()).count(),
        smallest,
        largest,
        attaining,
        file: d.file.clone(),
        links,
    })
}
