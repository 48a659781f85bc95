//! The human summary `certify` prints: a short table and the verdict.

use super::verdict::{row_rounding, table_upper};
use super::{Certificate, SearchClaim, Verdict};
use crate::numfmt;
use crate::spec::{Objective, TransformChoice};
use std::fmt::Write as _;

impl Certificate {
    /// The human summary `certify` prints: a short table and the verdict.
    pub fn render(&self, transform_choice: &TransformChoice) -> String {
        let mut s = String::new();
        let p = self.norm.as_str();
        let _ = writeln!(s, "{}", self.name);
        let _ = writeln!(
            s,
            "  {} agents ({}), q = {} layers, n = {}, tau_max = {} s, norm {}",
            self.agents, self.topology, self.layers, self.dimension, self.tau_max, p
        );
        if let Some(d) = &self.link_delays {
            let (i, j) = d.largest_link;
            let varying = match d.time_varying {
                0 => String::new(),
                k => format!(" ({k} time-varying, counted at their bounds)"),
            };
            let from = d
                .smallest
                .map_or(String::new(), |lo| format!("from {} s ", written(lo)));
            let _ = writeln!(
                s,
                "  link delays: {} links, {} distinct{varying}, {from}up to {} s on agent {i} hearing agent {j}; C1-C3 do not involve them, lambda_hat uses tau_max",
                d.links,
                d.distinct,
                written(d.largest)
            );
        }
        let state_box = self.general.as_ref().and_then(|g| g.state_box);
        let domain = match (self.coupling_box, state_box) {
            (Some(b), _) => format!("|argument| <= {b} (local certificate)"),
            (None, Some(_)) => "all of R, enclosed per link over the state box".to_string(),
            (None, None) => "all of R (global certificate)".to_string(),
        };
        let _ = writeln!(
            s,
            "  coupling psi(x) = {}, slopes in {} over {}",
            self.coupling,
            numfmt::enclosure(self.slopes.0, self.slopes.1),
            domain
        );
        let alphas = self
            .transform
            .iter()
            .map(|a| format!("{a:.6}"))
            .collect::<Vec<_>>()
            .join(", ");
        let how = match (transform_choice, &self.search) {
            (TransformChoice::Auto, Some(sr)) => {
                let best = match sr.objective {
                    Objective::Margin => self.margin,
                    Objective::Gain => self.gamma.unwrap_or(f64::NAN),
                    Objective::Rate => self.lambda_hat.unwrap_or(f64::NAN),
                };
                let rel = |g: f64| format!("{g:.1e}, {:.1e} relative", g / best.abs());
                let gap = match sr.claim() {
                    SearchClaim::ProvenOptimal { gap } => {
                        format!("proven optimal within {}", rel(gap))
                    }
                    SearchClaim::GapOpen { gap } => format!(
                        "best found; optimality gap {} not closed within {} boxes",
                        rel(gap),
                        sr.boxes
                    ),
                    SearchClaim::ProvenNone => {
                        "proven: no transform in the box certifies".to_string()
                    }
                    SearchClaim::NotFound { exhausted: true } => format!(
                        "no transform proven to certify; search budget ({} boxes) exhausted",
                        sr.boxes
                    ),
                    SearchClaim::NotFound { exhausted: false } => {
                        "no transform proven to certify; the best one found fails the rigorous check"
                            .to_string()
                    }
                };
                format!("searched over [-{0}, {0}]^q, {gap}", sr.transform_box)
            }
            _ if self.layers == 0 => "q = 0: T_i = I".to_string(),
            _ => "fixed".to_string(),
        };
        let _ = writeln!(s, "  transform alpha = ({alphas})  [{how}]");
        if let Some(g) = &self.general {
            s.push_str(&g.render());
        }
        if let Some(e) = &self.eta {
            s.push_str(&e.render());
        }
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "  {:<28} {:>8} {:>14} {:>14}",
            "class", "agents", "C2_i", "C3_i"
        );
        for c in &self.classes {
            let leader = if c.class.hears_leader {
                "leader"
            } else {
                "no leader"
            };
            // A general network's rows are agents' own, named by their first agent.
            let name = match (&self.general, c.first_agent) {
                (Some(_), Some(a)) if !self.uniform_in_n => {
                    format!("like agent {a} (degree {}, {leader})", c.class.in_degree)
                }
                _ => format!("in-degree {}, {leader}", c.class.in_degree),
            };
            let _ = writeln!(
                s,
                "  {:<28} {:>8} {:>14} {:>14}",
                name,
                c.agents,
                table_upper(c.c2),
                table_upper(c.c3)
            );
        }
        let _ = writeln!(s);
        let row = |s: &mut String, k: &str, v: Option<f64>, note: &str| {
            let v = v.map_or("-".to_string(), |v| {
                numfmt::format(v, numfmt::TEXT_DIGITS, row_rounding(k))
            });
            let _ = writeln!(s, "  {k:<12} {v:>14}   {note}");
        };
        row(
            &mut s,
            "sigma_bar",
            Some(self.sigma_bar),
            "lower bound of -max_i C2_i",
        );
        row(
            &mut s,
            "sigma_under",
            Some(self.sigma_under),
            "upper bound of max_i C3_i",
        );
        row(
            &mut s,
            "margin",
            Some(self.margin),
            "sigma_bar - sigma_under, lower bound",
        );
        row(
            &mut s,
            "lambda_hat",
            self.lambda_hat,
            "convergence rate, lower bound",
        );
        let spread = self.eta.as_ref().and_then(|e| e.eta_spread());
        row(
            &mut s,
            "kappa",
            Some(self.kappa),
            match spread {
                Some(_) => "||T||_G ||T^-1||_G max eta / min eta, upper bound",
                None => "||T||_G ||T^-1||_G, upper bound",
            },
        );
        row(
            &mut s,
            "gamma",
            self.gamma,
            "kappa / margin: gain on max_i ||w_i||, upper bound",
        );
        if let Some(e) = &self.explicit {
            let _ = writeln!(
                s,
                "  explicit check over all {} agents: max C2_i = {} (agent {}), max C3_i = {} (agent {})",
                e.agents,
                table_upper(e.c2_max),
                e.c2_worst_agent,
                table_upper(e.c3_max),
                e.c3_worst_agent
            );
        }
        let _ = writeln!(s);
        match &self.verdict {
            Verdict::Certified => {
                let scope = if self.uniform_in_n {
                    "for every number of agents in the family"
                } else {
                    "for this graph"
                };
                let local = match (self.coupling_box, state_box) {
                    (Some(_), Some(_)) => " (local: while every argument of psi stays within the coupling box and every agent within the state box)",
                    (Some(_), None) => " (local: while every argument of psi stays within the coupling box)",
                    (None, Some(_)) => " (local: while every agent stays within the state box)",
                    (None, None) => "",
                };
                let norm = self
                    .eta
                    .as_ref()
                    .map(|e| e.verdict_clause())
                    .unwrap_or_default();
                let _ = writeln!(
                    s,
                    "CERTIFIED {scope}{local}: C1-C3 hold with sigma_bar > sigma_under{norm}."
                );
            }
            Verdict::NotCertified { failing } => {
                let _ = writeln!(s, "NOT CERTIFIED: {}", failing.message);
            }
            Verdict::Inconclusive { reason } => {
                let _ = writeln!(s, "INCONCLUSIVE: {reason}");
            }
        }
        if let Some(text) = self.polynomial.sentence(self.layers) {
            let head = if self.polynomial.rejects {
                "Disturbances"
            } else {
                "NOT REJECTED"
            };
            let _ = writeln!(s, "{head}: {text}.");
        }
        s.extend(self.headroom.as_ref().map(|h| h.render()));
        s
    }
}

/// A number of the spec as written (a delay): nearest, not a bound.
fn written(x: f64) -> String {
    numfmt::format(x, numfmt::TEXT_DIGITS, numfmt::Rounding::Nearest)
}
