//! The eta that maximises the margin sigma_bar - sigma_under at a fixed transform T.
//!
//! At fixed T each agent's conditions are (the rows of [`crate::jacobian::rows`])
//!
//! ```text
//! C2_i = m_i + beta r_i(eta),   C3_i = gamma_c (d_i + r_i(eta)),   r_i(eta) = sum_j a_ij eta_j / eta_i
//! ```
//!
//! with m_i = sup mu_p(T A_bar_ii T^-1), d_i = max_k |S_ik|, a_ij = |w_ij| max_k |s_ijk| >= 0
//! ([`AgentRows::links`]) and beta, gamma_c the norms of the instant and delayed link blocks
//! per unit slope. One r_i serves both conditions: a link's instant and delayed couplings
//! share its weight w_ij and its slope enclosure, so their link factors differ only by the
//! constants beta and gamma_c. The margin is -(t1 + s) with t1 = max_i C2_i and
//! s = max_i C3_i (>= 0); [`step`] minimises t1 + s over eta > 0.
//!
//! **Targets.** For targets (t1, s) let c_i = min((t1 - m_i) / beta, s / gamma_c - d_i) (a
//! term is +inf when its factor is 0). Some eta > 0 meets them iff r_i(eta) <= c_i for all i,
//! i.e. A eta <= diag(c) eta. An agent with a link needs c_i > 0, one without (r_i = 0, the
//! root of a directed chain) needs c_i >= 0. With M = diag(c)^-1 A >= 0, strict feasibility
//! M eta < eta for some eta > 0 holds iff the spectral radius rho(M) < 1
//! (Collatz-Wielandt): then eta = (I - M)^-1 1 = sum_k M^k 1 >= 1 has M eta = eta - 1 < eta,
//! and conversely a positive solution of (I - M) eta = 1 has M eta < eta. So one sparse LU
//! solve (the equilibrium solver's LU, `crate::equilibrium::Lu`) decides a target and yields
//! its witness eta; the witness is accepted only when its own C2 and C3, recomputed, meet the
//! targets (so a floating-point solve near rho = 1 cannot pass an infeasible target).
//!
//! **Optimum.** The constraints r_i(e^u) - c_i(t1, s) <= 0 are jointly convex in
//! (u = log eta, t1, s) (r_i is a sum of exponentials of u_j - u_i, c_i a minimum of affine
//! functions), so the feasible targets form a convex set, growing in t1 and s. Hence
//! t1(s) = inf of the feasible t1 is convex and nonincreasing, found by bisection, and
//! t1(s) + s is convex: a golden-section search over s finds its minimum. Bracket:
//! s >= gamma_c max_i d_i (C3_i >= gamma_c d_i), and for
//! s >= s_max = max(s_1, gamma_c (max_i d_i + (t1_1 - min_i m_i) / beta)), with (t1_1, s_1) the
//! values at eta = 1, t1(s) <= t1_1 makes every C3 constraint slack, so t1(s) + s increases.
//! Without instant gains (beta = 0) C2 does not depend on eta and one bisection over s
//! remains; without delayed gains (gamma_c = 0) one over t1. Bisection and golden section run
//! to 1e-9 relative; each bisection starts from the brackets the earlier ones proved (t1 is
//! nonincreasing in s).
//!
//! **Backing off.** The infimum lies on the boundary rho(M) = 1 (or, on a reducible graph such
//! as a directed chain, it is approached only as eta_i / eta_j grows without bound), where the
//! witness degenerates. The step therefore returns the witnesses of targets that give back a
//! fraction theta in [`BACKOFF`] of the improvement Delta over eta = 1 (every c_i raised by
//! theta Delta / (beta + gamma_c)), normalised to min eta = 1 and with a spread at most
//! [`super::MAX_SPREAD`]; the caller picks among them (and eta = 1) by the certificate's
//! objective, since kappa carries the spread. Floating point throughout: the rigorous
//! evaluation of the chosen eta decides.

use std::collections::HashMap;

use super::super::evaluate::{general_mu, link_factors, Mode, Problem, ScalarMu};
use super::super::transform::{t_inverse, t_matrix};
use super::MAX_SPREAD;
use crate::equilibrium::{Lu, SparseRows};
use crate::interval::Interval;
use crate::jacobian::AgentRows;
use crate::measure::MeasureError;

/// The fractions of the improvement over eta = 1 the candidates give back. The spread of the
/// witness falls steeply as theta grows on a chain (every ratio eta_i / eta_j shrinks), so the
/// ladder runs close to 1, where a gain objective (kappa carries the spread) often prefers it.
pub const BACKOFF: [f64; 13] = [
    1e-3, 1e-2, 0.03, 0.1, 0.2, 0.35, 0.5, 0.65, 0.8, 0.9, 0.95, 0.98, 0.99,
];

/// Relative tolerance of the bisections and the golden-section search.
const REL_TOL: f64 = 1e-9;

/// Most halvings of a bisection (and steps of the golden section).
const MAX_STEPS: usize = 200;

/// What [`step`] found at one transform.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// The supremum over eta > 0 of the margin -(t1 + s) (floating point).
    pub margin_sup: f64,
    /// The margin with eta = 1.
    pub margin_uniform: f64,
    /// Witnesses backed off by [`BACKOFF`] (each normalised to min eta = 1), best margin first.
    pub candidates: Vec<Vec<f64>>,
}

/// One evaluated C3 target s of the golden-section search: t1(s), the infeasible end `lo` of
/// its bisection and the witness at (t1, s).
struct Known {
    s: f64,
    lo: f64,
    t1: f64,
    eta: Vec<f64>,
}

/// The per-agent terms at one transform: C2_i = m_i + beta r_i, C3_i = gamma (d_i + r_i).
struct Terms<'a> {
    m: Vec<f64>,
    d: Vec<f64>,
    beta: f64,
    gamma: f64,
    agents: &'a AgentRows,
    /// Whether agent i has a link with a_ij > 0.
    linked: Vec<bool>,
}

/// The margin-maximising eta of the rows `agents` of `p` at the transform `alpha`, with
/// backed-off candidates; `None` when eta does not enter the conditions (no instant and no
/// delayed coupling, or no links) or eta = 1 is already optimal to rounding.
///
/// # Errors
/// A measure of a diagonal block that cannot be computed.
pub fn step(p: &Problem, agents: &AgentRows, alpha: &[f64]) -> Result<Option<Step>, MeasureError> {
    let terms = Terms::at(p, agents, alpha)?;
    Ok(terms.optimise())
}

impl<'a> Terms<'a> {
    fn at(p: &Problem, agents: &'a AgentRows, alpha: &[f64]) -> Result<Terms<'a>, MeasureError> {
        let iv: Vec<Interval> = alpha.iter().map(|&a| Interval::point(a)).collect();
        let (t, ti) = (t_matrix(&iv), t_inverse(&iv));
        let (beta, gamma) = link_factors(p, &iv, Mode::Approx);
        // m_i depends on the row's diagonal data alone: once per distinct base.
        let mut known: HashMap<Vec<u64>, f64> = HashMap::new();
        let mut scalars = ScalarMu::default();
        let mut m = Vec::with_capacity(agents.rows.len());
        for row in &agents.rows {
            let key = row.base_key();
            let v = match known.get(&key) {
                Some(&v) => v,
                None => {
                    let v = general_mu(
                        p,
                        row,
                        agents.dimension,
                        (&t, &ti),
                        Mode::Approx,
                        &mut scalars,
                    )?;
                    known.insert(key, v);
                    v
                }
            };
            m.push(v);
        }
        let d = agents.rows.iter().map(|r| r.self_bound()).collect();
        let linked = (0..agents.rows.len())
            .map(|i| agents.links_of(i).any(|(_, a)| a > 0.0))
            .collect();
        Ok(Terms {
            m,
            d,
            beta,
            gamma,
            agents,
            linked,
        })
    }

    /// (max_i C2_i, max(max_i C3_i, 0)) at eta.
    fn values(&self, eta: &[f64]) -> (f64, f64) {
        let mut t1 = f64::NEG_INFINITY;
        let mut s = 0.0f64;
        for (i, &e) in eta.iter().enumerate() {
            let r: f64 = self
                .agents
                .links_of(i)
                .map(|(j, a)| a * eta[j])
                .sum::<f64>()
                / e;
            t1 = t1.max(self.m[i] + self.beta * r);
            s = s.max(self.gamma * (self.d[i] + r));
        }
        (t1, s)
    }

    /// c_i of the targets (t1, s).
    fn cap(&self, i: usize, t1: f64, s: f64) -> f64 {
        let c2 = if self.beta > 0.0 {
            (t1 - self.m[i]) / self.beta
        } else {
            f64::INFINITY
        };
        let c3 = if self.gamma > 0.0 {
            s / self.gamma - self.d[i]
        } else {
            f64::INFINITY
        };
        c2.min(c3)
    }

    /// The witness (I - diag(c)^-1 A)^-1 1 of the targets (t1, s), when it is positive and
    /// meets them (to 1e-9 relative); `None` when the targets are infeasible.
    fn witness(&self, t1: f64, s: f64) -> Option<Vec<f64>> {
        let n = self.m.len();
        let mut matrix = SparseRows::with_capacity(n, n, self.agents.links.len() + n);
        let mut entries: Vec<(usize, f64)> = Vec::new();
        for i in 0..n {
            let c = self.cap(i, t1, s);
            if c.is_nan() || (self.linked[i] && c <= 0.0) || c < 0.0 {
                return None;
            }
            entries.clear();
            entries.push((i, 1.0));
            if c.is_finite() {
                entries.extend(
                    self.agents
                        .links_of(i)
                        .filter(|&(_, a)| a > 0.0)
                        .map(|(j, a)| (j, -a / c)),
                );
            }
            entries.sort_by_key(|e| e.0);
            // Merge repeated columns (a link to itself, or a repeated edge).
            entries.dedup_by(|later, kept| {
                let same = later.0 == kept.0;
                if same {
                    kept.1 += later.1;
                }
                same
            });
            matrix.push_row(entries.iter().copied());
        }
        let lu = Lu::factor(&matrix).ok()?;
        let mut eta = vec![1.0; n];
        lu.solve_in_place(&mut eta).ok()?;
        if !eta.iter().all(|&e| e.is_finite() && e > 0.0) {
            return None;
        }
        let (a1, a3) = self.values(&eta);
        let meets = |got: f64, want: f64| got <= want + 1e-9 * want.abs().max(1e-300);
        (meets(a1, t1) || self.beta == 0.0 || t1.is_infinite())
            .then_some(())
            .filter(|_| meets(a3, s) || self.gamma == 0.0 || s.is_infinite())
            .map(|_| eta)
    }

    /// The smallest feasible value of a target in [lo, hi] by bisection, `test(x)` giving the
    /// achieved value and the witness of target x when feasible; `start` is feasible at hi, lo
    /// is infeasible (or a lower bound). Returns the feasible end and the infeasible one.
    fn bisect(
        lo: f64,
        start: (f64, Vec<f64>),
        test: impl Fn(f64) -> Option<(f64, Vec<f64>)>,
    ) -> ((f64, Vec<f64>), f64) {
        let (mut lo, mut best) = (lo, start);
        for _ in 0..MAX_STEPS {
            let hi = best.0;
            if hi - lo <= REL_TOL * hi.abs().max(lo.abs()).max(1e-300) {
                break;
            }
            let mid = 0.5 * (lo + hi);
            match test(mid) {
                Some((got, eta)) => best = (got.min(mid), eta),
                None => lo = mid,
            }
        }
        (best, lo)
    }

    /// t1(s), the least feasible C2 target with C3 target s, with its witness and the
    /// infeasible end of its bisection; `None` when no eta meets s. `known` are earlier
    /// results (s_k, lo_k, t1_k, witness_k): t1 is nonincreasing in s, so a witness of an
    /// s_k <= s is feasible at (t1_k, s) and an infeasible (lo_k, s_k) with s_k >= s stays
    /// infeasible at s, which narrows the bracket (a warm start).
    fn t1_at(&self, s: f64, known: &[Known]) -> Option<Known> {
        let lo = known.iter().filter(|k| k.s >= s).map(|k| k.lo).fold(
            self.m.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            f64::max,
        );
        let warm = known
            .iter()
            .filter(|k| k.s <= s)
            .min_by(|a, b| a.t1.total_cmp(&b.t1))
            .map(|k| (k.t1, k.eta.clone()));
        let start = match warm {
            Some(w) => w,
            None => {
                let eta = self.witness(f64::INFINITY, s)?;
                (self.values(&eta).0, eta)
            }
        };
        if self.beta == 0.0 {
            return Some(Known {
                s,
                lo: start.0,
                t1: start.0,
                eta: start.1,
            });
        }
        let ((t1, eta), lo) = Self::bisect(lo.min(start.0), start, |t1| {
            self.witness(t1, s).map(|e| (self.values(&e).0, e))
        });
        Some(Known { s, lo, t1, eta })
    }

    /// The minimum of t1 + s: (t1*, s*, witness).
    fn minimum(&self, uniform: (f64, f64)) -> Option<(f64, f64, Vec<f64>)> {
        let ones = vec![1.0; self.m.len()];
        let d_max = self.d.iter().copied().fold(0.0, f64::max);
        let s_lo = self.gamma * d_max;
        if self.gamma == 0.0 {
            let k = self.t1_at(0.0, &[])?;
            return Some((k.t1, 0.0, k.eta));
        }
        if self.beta == 0.0 {
            let ((s, eta), _) = Self::bisect(s_lo, (uniform.1, ones), |s| {
                self.witness(f64::INFINITY, s)
                    .map(|e| (self.values(&e).1, e))
            });
            return Some((uniform.0, s, eta));
        }
        let m_min = self.m.iter().copied().fold(f64::INFINITY, f64::min);
        let s_hi = uniform
            .1
            .max(self.gamma * (d_max + (uniform.0 - m_min) / self.beta));
        let mut known: Vec<Known> = Vec::new();
        // t1(s) + s at s (+inf where no eta meets s), keeping every result for warm starts.
        let mut f = |s: f64| -> f64 {
            match self.t1_at(s, &known) {
                Some(k) => {
                    let total = k.t1 + s;
                    known.push(k);
                    total
                }
                None => f64::INFINITY,
            }
        };
        let ratio = 0.5 * (5f64.sqrt() - 1.0);
        let (mut a, mut b) = (s_lo, s_hi);
        f(s_hi);
        let mut x1 = b - ratio * (b - a);
        let mut x2 = a + ratio * (b - a);
        let mut f1 = f(x1);
        let mut f2 = f(x2);
        for _ in 0..MAX_STEPS {
            if b - a <= REL_TOL * b.abs().max(1e-300) {
                break;
            }
            if f1 < f2 {
                b = x2;
                x2 = x1;
                f2 = f1;
                x1 = b - ratio * (b - a);
                f1 = f(x1);
            } else {
                a = x1;
                x1 = x2;
                f1 = f2;
                x2 = a + ratio * (b - a);
                f2 = f(x2);
            }
        }
        known
            .into_iter()
            .min_by(|p, q| (p.t1 + p.s).total_cmp(&(q.t1 + q.s)))
            .map(|k| (k.t1, k.s, k.eta))
    }

    fn optimise(&self) -> Option<Step> {
        let ones = vec![1.0; self.m.len()];
        if (self.beta == 0.0 && self.gamma == 0.0) || !self.linked.iter().any(|&l| l) {
            return None;
        }
        let uniform = self.values(&ones);
        let (t1, s, _) = self.minimum(uniform)?;
        let total_uniform = uniform.0 + uniform.1;
        let delta = total_uniform - (t1 + s);
        let margin_uniform = -total_uniform;
        let margin_sup = -(t1 + s);
        if delta.is_nan() || delta <= REL_TOL * total_uniform.abs().max(1.0) {
            return Some(Step {
                margin_sup: margin_sup.max(margin_uniform),
                margin_uniform,
                candidates: Vec::new(),
            });
        }
        let candidates = BACKOFF
            .iter()
            .filter_map(|&theta| {
                let eps = theta * delta / (self.beta + self.gamma);
                let eta = self.witness(t1 + self.beta * eps, s + self.gamma * eps)?;
                let min = eta.iter().copied().fold(f64::INFINITY, f64::min);
                let eta: Vec<f64> = eta.iter().map(|e| e / min).collect();
                let spread = eta.iter().copied().fold(0.0, f64::max);
                (spread.is_finite() && spread <= MAX_SPREAD).then_some(eta)
            })
            .collect();
        Some(Step {
            margin_sup,
            margin_uniform,
            candidates,
        })
    }
}
