//! Jacobian bounding: enclosures of the blocks A_bar_ii, A_bar_ij, B_bar_ij of the seed's
//! eq. (4), generalised to q layers (DESIGN.md, "The model").
//!
//! With e = (x - x*, zeta_1, ..., zeta_q) and s_j = psi'(arg_j) the slope of the coupling on
//! the link i <- j, every block is a (q+1) x (q+1) scalar matrix Kronecker a diagonal n x n
//! matrix of slopes:
//!
//! ```text
//! A_bar_ii = J (x) I_n + (-a l_i e_0 - b S_i) e_0^T     S_i = sum_{j in N_i} diag(s_j)
//! A_bar_ij = b e_0^T (x) diag(s_j)                      (j in N_i, j != i)
//! B_bar_ii = -c e_0^T (x) S_i,   B_bar_ij = c e_0^T (x) diag(s_j)
//! ```
//!
//! where J is the upper shift (ones on the superdiagonal: r_k feeds the layer below), a, b, c
//! are the leader, instant and delayed gain vectors (columns) and e_0 the first unit vector.
//! f_i contributes nothing: in the hand-position model f_i = v_l(t) does not depend on x_i.
//! A permutation of coordinates (an isometry of every p-norm) makes each block diagonal over
//! the n components, so mu_p and ||.||_p of the blocks are maxima over components of the
//! (q+1) x (q+1) scalar matrices built here; the certifier combines components (see there).

mod rows;

pub use rows::{
    agent_rows, class_rows, dynamics_jacobian, rows, weight_enclosures, AgentRows, Row, Rows,
    StateDomain,
};

use crate::expr::{Expr, Tolerance, Var};
use crate::interval::Interval;
use crate::measure::IMat;

/// Why the slopes of the coupling could not be bounded.
#[derive(Debug, thiserror::Error)]
pub enum JacobianError {
    #[error(
        "the slope of the coupling psi = {psi} is unbounded on {domain} (enclosure {enclosure})"
    )]
    Unbounded {
        psi: String,
        domain: String,
        enclosure: String,
    },
    #[error("agent.dynamics[{component}]: the Jacobian entry {entry} = {expression} of agent {agent}'s dynamics is unbounded or undefined on {domain} (enclosure {enclosure}); the certificate needs it bounded: set agent.state_box to certify locally")]
    Dynamics {
        /// The index of the expression in `agent.dynamics`.
        component: usize,
        entry: String,
        expression: String,
        agent: usize,
        domain: String,
        enclosure: String,
    },
    #[error("the slope of the coupling psi = {psi} cannot be evaluated on {domain}: {reason}")]
    Undefined {
        psi: String,
        domain: String,
        reason: String,
    },
}

/// The domain of psi's argument: all of R, or [-box, box] for a local certificate.
pub fn coupling_domain(coupling_box: Option<f64>) -> Interval {
    match coupling_box {
        Some(b) => Interval::symmetric(b),
        None => Interval::ENTIRE,
    }
}

/// A tight enclosure [s_lo, s_hi] of psi'(x) over the coupling domain: within 1e-12
/// absolute or 1e-10 relative of the true inf and sup of the (generalised) derivative, by
/// branch and bound on the derivative's expression ([`slope_range`]).
pub fn coupling_slopes(psi: &Expr, coupling_box: Option<f64>) -> Result<Interval, JacobianError> {
    slope_range(psi, Var::X, coupling_domain(coupling_box), Interval::ZERO).map_err(|e| match e {
        SlopeError::Unbounded(enclosure) => JacobianError::Unbounded {
            psi: psi.to_string(),
            domain: domain_text(coupling_box),
            enclosure: enclosure.to_string(),
        },
        SlopeError::Undefined(reason) => JacobianError::Undefined {
            psi: psi.to_string(),
            domain: domain_text(coupling_box),
            reason,
        },
    })
}

fn domain_text(coupling_box: Option<f64>) -> String {
    match coupling_box {
        Some(b) => format!("the coupling box [-{b}, {b}]"),
        None => "all of R".to_string(),
    }
}

/// Why a Jacobian entry could not be enclosed.
#[derive(Clone, Debug, PartialEq)]
pub enum SlopeError {
    /// The enclosure is infinite (the entry is unbounded, or not shown bounded).
    Unbounded(Interval),
    /// The derivative cannot be evaluated somewhere in the box.
    Undefined(String),
}

/// A tight enclosure of the Jacobian entry d e / d v over the box x in `x`, t in `t`: the
/// range of the generalised derivative, subdivided until within the default
/// [`Tolerance`] (or, when the budget runs out, the rigorous enclosure reached).
pub fn slope_range(e: &Expr, v: Var, x: Interval, t: Interval) -> Result<Interval, SlopeError> {
    let slope = e.derivative(v);
    match slope.tight_range(x, t, Tolerance::default()) {
        Ok(r) if r.enclosure.is_finite() => Ok(r.enclosure),
        Ok(r) => Err(SlopeError::Unbounded(r.enclosure)),
        Err(err) => Err(SlopeError::Undefined(err.to_string())),
    }
}

/// The gains of the protocol, each of length q + 1: the doubles (floating-point estimates,
/// design) and, for the rigorous blocks, enclosures of the numbers the spec wrote.
#[derive(Clone, Debug)]
pub struct Gains {
    /// a_0..a_q
    pub leader: Vec<f64>,
    /// b_0..b_q
    pub instant: Vec<f64>,
    /// c_0..c_q
    pub delayed: Vec<f64>,
    /// Enclosures of the gains as written (a decimal such as 0.3 is not a double), one per
    /// entry above or empty for exact doubles. An enclosure that does not hold its double
    /// (the double was changed since) is ignored: see [`Gains::exact`].
    pub written: [Vec<Interval>; 3],
}

/// Which gain vector.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GainVector {
    Leader,
    Instant,
    Delayed,
}

impl Gains {
    /// Gains that are exactly these doubles.
    pub fn new(leader: Vec<f64>, instant: Vec<f64>, delayed: Vec<f64>) -> Gains {
        Gains {
            leader,
            instant,
            delayed,
            written: Default::default(),
        }
    }

    /// q, the number of layers.
    pub fn layers(&self) -> usize {
        self.leader.len() - 1
    }

    /// The doubles of one vector.
    pub fn values(&self, which: GainVector) -> &[f64] {
        match which {
            GainVector::Leader => &self.leader,
            GainVector::Instant => &self.instant,
            GainVector::Delayed => &self.delayed,
        }
    }

    /// An enclosure of gain k of `which` as the spec wrote it: its recorded enclosure when
    /// that holds the double, else the double itself.
    pub fn exact(&self, which: GainVector, k: usize) -> Interval {
        let v = self.values(which)[k];
        self.written[which as usize]
            .get(k)
            .filter(|e| e.contains(v))
            .copied()
            .unwrap_or_else(|| Interval::point(v))
    }

    /// [`Gains::exact`] of every entry of `which`.
    pub fn exact_vector(&self, which: GainVector) -> Vec<Interval> {
        (0..self.values(which).len())
            .map(|k| self.exact(which, k))
            .collect()
    }
}

/// Where the sup over slopes of C2_i lies, for a class with d links (the slope-vertex rule;
/// it decides soundness, so the certifier, its centred forms and the design all take it from
/// here). P(S) = T_i A_bar_ii(S) T_i^-1 is affine in the slope sum S and mu_p is convex.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SlopeVertices {
    /// The diagonal block and the off-diagonal blocks take their worst slopes separately: n >= 2
    /// components can hold different slopes, d = 0 has no off-diagonal blocks, and without
    /// instant gains (b = 0) the diagonal block does not depend on S. So
    /// `C2_i = max_{S in {d s_lo, d s_hi}} mu_p(P(S)) + d beta max|s|`.
    Endpoints,
    /// n = 1 with instant gains couples them: C2_i is the sup of a convex function of
    /// (s_1..s_d) over a box, attained at a vertex, and by symmetry only the number m of links
    /// at s_hi matters: `max_{m=0..d} mu_p(P(m s_hi + (d-m) s_lo)) + beta (m |s_hi| + (d-m) |s_lo|)`.
    Counts,
}

impl SlopeVertices {
    /// The rule for agent dimension n = `dimension`, in-degree d = `in_degree`, and whether
    /// every instant gain is zero.
    pub fn of(dimension: usize, in_degree: usize, instant_zero: bool) -> SlopeVertices {
        if dimension >= 2 || in_degree == 0 || instant_zero {
            SlopeVertices::Endpoints
        } else {
            SlopeVertices::Counts
        }
    }
}

/// The scalar (q+1) x (q+1) block of A_bar_ii for one component, with sum of slopes `s_sum`:
/// J + (-a l_i - b S) e_0^T.
pub fn a_ii(g: &Gains, hears_leader: bool, s_sum: Interval) -> IMat {
    let m = g.leader.len();
    let mut a = IMat::zeros(m, m);
    for k in 0..m {
        if k + 1 < m {
            a.set(k, k + 1, Interval::ONE);
        }
        let lead = if hears_leader {
            g.exact(GainVector::Leader, k)
        } else {
            Interval::ZERO
        };
        let v = -(lead + g.exact(GainVector::Instant, k) * s_sum);
        a.set(k, 0, a.get(k, 0) + v);
    }
    a
}

/// The column vector u with A_bar_ij = u e_0^T s_j (instant couplings), i.e. u = b.
pub fn instant_column(g: &Gains) -> Vec<Interval> {
    g.exact_vector(GainVector::Instant)
}

/// The column vector u with B_bar_ij = u e_0^T s_j (delayed couplings), i.e. u = c.
pub fn delayed_column(g: &Gains) -> Vec<Interval> {
    g.exact_vector(GainVector::Delayed)
}

#[cfg(test)]
mod tests;
