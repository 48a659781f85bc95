//! Structural obstructions: agent classes whose C2 fails for every choice of the designable
//! gains and every transform, so that `design` can say why no design exists without
//! searching (and without suggesting wider bounds that cannot help).
//!
//! For agent i without a leader link (l_i = 0) the diagonal block is
//! `A_bar_ii = J - S_i b e_0^T` (J the (q+1) x (q+1) shift with ones above the diagonal, b the
//! instant gains, S_i the sum of the slopes psi' on its links): the leader gains a do not
//! reach it and the delayed gains c enter only C3. Whenever `A_bar_ii = J` at some admissible
//! slope, `T J T^-1` is nilpotent for every T, every eigenvalue is 0, and a matrix measure is
//! at least the largest real part of an eigenvalue, so
//! `C2_i >= mu_p(T J T^-1) >= 0` for every T in R^q (not only in the search box), every a and
//! every c: sigma_bar <= 0 and nothing certifies. That happens when
//!
//! * the agent has no neighbours (S_i = 0): whatever b is;
//! * the slope range [s_lo, s_hi] that C2 is checked over contains 0: C2_i is the sup over
//!   S_i in [d s_lo, d s_hi], which contains S_i = 0, whatever b is;
//! * b = 0 and b is not designed (`"instant"` not in design.free): S_i b = 0 for every slope.
//!
//! In the last case only the instant gains could act on C2_i, so the claim is "no leader or
//! delayed gains can help", not "no gains".

use crate::certify::Problem;
use crate::network::{AgentClass, Network};
use crate::spec::GainKind;

/// Why an agent's C2 fails for every design.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cause {
    /// No leader link and no neighbours: A_bar_ii = J whatever the gains.
    Isolated,
    /// No leader link, and the slope range of psi' contains 0: at S_i = 0, A_bar_ii = J
    /// whatever the instant gains.
    SlopeReachesZero { lo: f64, hi: f64 },
    /// No leader link, instant gains zero and not designed: A_bar_ii = J for every slope.
    NoInstantCoupling,
}

/// An agent class that fails C2 for every design (module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct Obstruction {
    pub class: AgentClass,
    /// The first agent of the class in this instance (None: only larger instances of the
    /// family have it).
    pub agent: Option<usize>,
    pub cause: Cause,
}

impl Obstruction {
    /// Whether no gain of the protocol at all can help (otherwise the instant gains could).
    pub fn no_gains_help(&self) -> bool {
        !matches!(self.cause, Cause::NoInstantCoupling)
    }

    /// The `obstruction` object of `design --json` when no design exists.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "agent": self.agent,
            "class": { "hears_leader": self.class.hears_leader, "in_degree": self.class.in_degree },
            "cause": match self.cause {
                Cause::Isolated => "isolated",
                Cause::SlopeReachesZero { .. } => "slope_reaches_zero",
                Cause::NoInstantCoupling => "no_instant_coupling",
            },
            "no_gains_help": self.no_gains_help(),
        })
    }

    fn who(&self) -> String {
        match self.agent {
            Some(a) => format!(
                "agent {a} (in-degree {}, no leader link)",
                self.class.in_degree
            ),
            None => format!(
                "agents of in-degree {} without a leader link (in larger instances of the family)",
                self.class.in_degree
            ),
        }
    }

    /// The explanation `design` (and `certify`'s hint) prints.
    pub fn message(&self) -> String {
        let base = "without a leader link its diagonal block is A_bar_ii = J - S_i b e_0^T (J the shift of the layers, b the instant gains, S_i the sum of the slopes psi' on its links; the leader gains do not reach it and the delayed gains enter only C3)";
        let at_j = "A_bar_ii = J is nilpotent, so mu_p(T A_bar_ii T^-1) >= 0 for every transform T (a matrix measure is at least the largest real part of an eigenvalue) and C2 >= 0";
        match self.cause {
            Cause::Isolated => format!(
                "{} fails C2 for every choice of gains and every transform: it has no leader link and no neighbours, so {at_j}; no gains in the protocol can help: give it a leader link (topology.leader) or neighbours",
                self.who()
            ),
            Cause::SlopeReachesZero { lo, hi } => format!(
                "{} fails C2 for every choice of gains (leader, instant and delayed) and every transform: {base}, and the slope range [{lo}, {hi}] of psi' that C2 is checked over contains 0, where {at_j}; no gains in the protocol can help: give the agent a leader link (topology.leader), or use a coupling whose slope is bounded away from 0 (e.g. over a coupling_box) and design instant gains",
                self.who()
            ),
            Cause::NoInstantCoupling => format!(
                "{} fails C2 for every choice of the leader and delayed gains and every transform: {base}, and the instant gains are 0 and not designed, so {at_j}; no leader or delayed gains can help: give the agent a leader link (topology.leader), or add \"instant\" to design.free (delay-free couplings are the only gains that act on its C2)",
                self.who()
            ),
        }
    }
}

/// The first agent class of `p` (those present in `net` first) that no design with the
/// gains `free` can make satisfy C2; `None` when there is none.
pub fn find(p: &Problem, net: &Network, free: &[GainKind]) -> Option<Obstruction> {
    let present = net.classes();
    let instant_fixed_zero =
        !free.contains(&GainKind::Instant) && p.gains.instant.iter().all(|&b| b == 0.0);
    let (lo, hi) = (p.slopes.lo(), p.slopes.hi());
    let mut candidates: Vec<&AgentClass> = p.classes.iter().filter(|c| !c.hears_leader).collect();
    // Classes of this instance first, by their first agent (they name one), then by in-degree.
    candidates.sort_by_key(|c| {
        (
            present.get(c).map_or(usize::MAX, |i| i.first_agent),
            c.in_degree,
        )
    });
    candidates.into_iter().find_map(|c| {
        let cause = if c.in_degree == 0 {
            Cause::Isolated
        } else if lo <= 0.0 && hi >= 0.0 {
            Cause::SlopeReachesZero { lo, hi }
        } else if instant_fixed_zero {
            Cause::NoInstantCoupling
        } else {
            return None;
        };
        Some(Obstruction {
            class: *c,
            agent: present.get(c).map(|i| i.first_agent),
            cause,
        })
    })
}
