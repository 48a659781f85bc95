//! Evaluation of C2 and C3 per agent class for one transform (a point) or a box of
//! transforms, in one of three modes: approximate (fast floats, for the search), upper
//! (rigorous upper bounds of the sup over the box: what a certificate needs) and lower
//! (rigorous lower bounds of the inf over the box: what the branch and bound prunes with).
//!
//! For agent i with class (l_i, d_i) and slopes s in [s_lo, s_hi] on each of its d_i links,
//! with P(S) = T_i A_bar_ii(S) T_i^-1, beta = ||T (b e_0^T) T^-1||_p = |T b|_p |e_0^T T^-1|_p*
//! and gamma_c = |T c|_p |e_0^T T^-1|_p* (rank-one blocks):
//!
//! * C2_i is the sup of mu_p(P(S)) plus the off-diagonal norms over the slope vertices of
//!   [`SlopeVertices`]: the endpoints S in {d s_lo, d s_hi} when the blocks take their worst
//!   slopes separately (n >= 2, d = 0 or no instant gains), else the counts m of links at
//!   s_hi (n = 1).
//! * `C3_i = sum_j ||T B_bar_ij T^-1|| = gamma_c (|S_i| + sum_j |s_j|) <= 2 d gamma_c max|s|`,
//!   attained when all slopes sit at the larger magnitude.
//!
//! Both are exact sups over all states (up to the rounding of the chosen mode). A general
//! network's rows carry their own off-diagonal sums, weighed by a per-agent eta when there
//! is one ([`crate::jacobian::AgentRows::rows`]).

use super::transform::{t_inverse, t_inverse_first_row, t_matrix, t_times};
use crate::interval::{add_down, add_up, max_nan, mul_down, mul_up, Interval};
use crate::jacobian::{a_ii, delayed_column, instant_column, GainVector, Gains, SlopeVertices};
use crate::measure::{self, IMat, MeasureError};
use crate::network::AgentClass;
use crate::spec::Norm;

/// x > 0, false for NaN: a condition is taken to hold only when its bound says so.
pub(crate) fn positive(x: f64) -> bool {
    x > 0.0
}

/// Which bound an evaluation produces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Floating-point estimates, not rigorous.
    Approx,
    /// Rigorous upper bounds of the sup over the transform box.
    Upper,
    /// Rigorous lower bounds of the inf over the transform box.
    Lower,
}

impl Mode {
    fn add(self, a: f64, b: f64) -> f64 {
        match self {
            Mode::Approx => a + b,
            Mode::Upper => add_up(a, b),
            Mode::Lower => add_down(a, b),
        }
    }
    fn mul(self, a: f64, b: f64) -> f64 {
        match self {
            Mode::Approx => a * b,
            Mode::Upper => mul_up(a, b),
            Mode::Lower => mul_down(a, b),
        }
    }
    fn mu(self, m: &IMat, p: Norm) -> Result<f64, MeasureError> {
        match self {
            Mode::Approx => Ok(measure::mu_approx(&m.mid(), p)),
            Mode::Upper => measure::mu_upper(m, p),
            Mode::Lower => Ok(measure::mu_lower(m, p)),
        }
    }
    fn norm(self, m: &IMat, p: Norm) -> Result<f64, MeasureError> {
        match self {
            Mode::Approx => Ok(measure::norm_approx(&m.mid(), p)),
            Mode::Upper => measure::norm_upper(m, p),
            Mode::Lower => Ok(measure::norm_lower(m, p)),
        }
    }
    fn vec_norm(self, v: &[Interval], p: Norm) -> f64 {
        match self {
            Mode::Lower => measure::vec_norm_lower(v, p),
            _ => measure::vec_norm_upper(v, p),
        }
    }
}

/// What C2 and C3 depend on, fixed for one certificate.
#[derive(Clone, Debug)]
pub struct Problem {
    pub gains: Gains,
    pub norm: Norm,
    /// Enclosure of psi' over the coupling domain.
    pub slopes: Interval,
    /// n
    pub dimension: usize,
    /// The agent classes the certificate must cover.
    pub classes: Vec<AgentClass>,
    /// tau_max
    pub tau_max: f64,
    /// For a general network (custom dynamics, weights or the neighbour form): its rows,
    /// one per entry of `classes` (each row's agent's class), evaluated instead of the
    /// class formulas.
    pub general: Option<std::sync::Arc<super::general::General>>,
}

impl Problem {
    /// The per-agent eta the rows are weighed with (`None`: eta_i = 1).
    pub fn eta(&self) -> Option<&super::eta::Eta> {
        self.general.as_ref()?.eta.as_ref()
    }
}

/// C2 of one class split as the paper's row of Lemma 1: the diagonal term mu_p(T A_ii T^-1)
/// and the off-diagonal norms, `high` of them at the larger slope and `low` at the other.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct C2Row {
    pub diagonal: f64,
    pub off_high: f64,
    pub off_low: f64,
    pub count_high: usize,
    pub value: f64,
}

/// C3 of one class as a row: diagonal block norm and the per-link norm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct C3Row {
    pub diagonal: f64,
    pub per_link: f64,
    pub value: f64,
}

/// The evaluation of all classes at one transform (or over one box).
#[derive(Clone, Debug)]
pub struct Evaluation {
    pub mode: Mode,
    pub c2: Vec<C2Row>,
    pub c3: Vec<C3Row>,
    /// Index into `Problem::classes` of the largest C2_i.
    pub c2_worst: usize,
    pub c3_worst: usize,
    /// kappa = ||T||_p ||T^-1||_p, times max eta / min eta for a per-agent eta (see
    /// [`super::eta`]).
    pub kappa: f64,
}

impl Evaluation {
    pub fn c2_max(&self) -> f64 {
        self.c2[self.c2_worst].value
    }
    pub fn c3_max(&self) -> f64 {
        self.c3[self.c3_worst].value
    }
    /// sigma_bar = -max_i C2_i.
    pub fn sigma_bar(&self) -> f64 {
        -self.c2_max()
    }
    /// sigma_under = max_i C3_i (>= 0).
    pub fn sigma_under(&self) -> f64 {
        // NaN stays NaN (f64::max would drop it), so it can never pass as a small value.
        max_nan(self.c3_max(), 0.0)
    }
    /// sigma_bar - sigma_under, rounded in the direction of the mode (a rigorous lower bound
    /// in `Upper` mode, where C2 and C3 are upper bounds; an upper bound in `Lower` mode).
    pub fn margin(&self) -> f64 {
        match self.mode {
            Mode::Approx => self.sigma_bar() - self.sigma_under(),
            Mode::Upper => crate::interval::sub_down(self.sigma_bar(), self.sigma_under()),
            Mode::Lower => crate::interval::sub_up(self.sigma_bar(), self.sigma_under()),
        }
    }
}

/// Evaluate every class at the transform box `alpha` (q intervals).
pub fn evaluate(p: &Problem, alpha: &[Interval], mode: Mode) -> Result<Evaluation, MeasureError> {
    evaluate_with(p, alpha, mode, true)
}

/// [`evaluate`], skipping kappa (left NaN) when `with_kappa` is false: the transform search
/// needs it only for the gain objective, and the two norms cost as much as C2 and C3.
pub fn evaluate_with(
    p: &Problem,
    alpha: &[Interval],
    mode: Mode,
    with_kappa: bool,
) -> Result<Evaluation, MeasureError> {
    let t = t_matrix(alpha);
    let ti = t_inverse(alpha);
    let (beta, gamma_c) = link_factors(p, alpha, mode);
    // With a per-agent eta the bound (5) in the plain norm gains max eta / min eta.
    let kappa = match (with_kappa, p.eta()) {
        (false, _) => f64::NAN,
        (true, None) => mode.mul(mode.norm(&t, p.norm)?, mode.norm(&ti, p.norm)?),
        (true, Some(eta)) => mode.mul(
            mode.mul(mode.norm(&t, p.norm)?, mode.norm(&ti, p.norm)?),
            eta.spread_in(mode),
        ),
    };
    let (s_lo, s_hi) = (p.slopes.lo(), p.slopes.hi());
    let smag = p.slopes.mag();
    let instant_zero = p.gains.instant.iter().all(|&b| b == 0.0);
    // mu_p(T A_ii(S) T^-1); without instant gains it does not depend on S.
    let mut cache: Vec<(bool, Interval, f64)> = Vec::new();
    let mut mu_of = |leader: bool, s_sum: Interval| -> Result<f64, MeasureError> {
        let key = if instant_zero { Interval::ZERO } else { s_sum };
        if let Some(&(_, _, v)) = cache.iter().find(|(l, s, _)| *l == leader && *s == key) {
            return Ok(v);
        }
        let m = &(&t * &a_ii(&p.gains, leader, key)) * &ti;
        let v = mode.mu(&m, p.norm)?;
        cache.push((leader, key, v));
        Ok(v)
    };
    let mut c2 = Vec::with_capacity(p.classes.len());
    let mut c3 = Vec::with_capacity(p.classes.len());
    if let Some(g) = &p.general {
        let mut scalars = ScalarMu::default();
        for row in &g.rows.rows {
            let diagonal = general_mu(p, row, g.rows.dimension, (&t, &ti), mode, &mut scalars)?;
            let off = mode.mul(beta, row.off);
            c2.push(C2Row {
                diagonal,
                off_high: off,
                off_low: off,
                count_high: 1,
                value: mode.add(diagonal, off),
            });
            c3.push(C3Row {
                diagonal: mode.mul(gamma_c, row.self_bound()),
                per_link: mode.mul(gamma_c, row.off),
                value: mode.mul(gamma_c, row.delayed()),
            });
        }
    }
    for class in p.classes.iter().filter(|_| p.general.is_none()) {
        let d = class.in_degree;
        let df = Interval::point(d as f64);
        let row = if SlopeVertices::of(p.dimension, d, instant_zero) == SlopeVertices::Endpoints {
            let lo = mu_of(class.hears_leader, df * Interval::point(s_lo))?;
            let hi = mu_of(class.hears_leader, df * Interval::point(s_hi))?;
            let diagonal = max_nan(lo, hi);
            let link = mode.mul(beta, smag);
            let value = mode.add(diagonal, mode.mul(d as f64, link));
            C2Row {
                diagonal,
                off_high: link,
                off_low: link,
                count_high: d,
                value,
            }
        } else {
            let (lo_mag, hi_mag) = (s_lo.abs(), s_hi.abs());
            let (off_high, off_low) = (mode.mul(beta, hi_mag), mode.mul(beta, lo_mag));
            let mut best: Option<C2Row> = None;
            for m in 0..=d {
                let s_sum = Interval::point(m as f64) * Interval::point(s_hi)
                    + Interval::point((d - m) as f64) * Interval::point(s_lo);
                let diagonal = mu_of(class.hears_leader, s_sum)?;
                let off = mode.add(
                    mode.mul(m as f64, off_high),
                    mode.mul((d - m) as f64, off_low),
                );
                let value = mode.add(diagonal, off);
                if best.is_none_or(|b| value > b.value) {
                    best = Some(C2Row {
                        diagonal,
                        off_high,
                        off_low,
                        count_high: m,
                        value,
                    });
                }
            }
            best.expect("internal: at least one vertex")
        };
        c2.push(row);
        let per_link = mode.mul(gamma_c, smag);
        let diagonal = mode.mul(d as f64, per_link);
        c3.push(C3Row {
            diagonal,
            per_link,
            value: mode.mul(2.0, diagonal),
        });
    }
    finish(mode, c2, c3, kappa)
}

/// beta = |T b|_p |e_0^T T^-1|_p* and gamma_c = |T c|_p |e_0^T T^-1|_p*, the norms of the
/// rank-one instant and delayed link blocks per unit slope, over the transform box `alpha`.
pub(super) fn link_factors(p: &Problem, alpha: &[Interval], mode: Mode) -> (f64, f64) {
    let row1 = t_inverse_first_row(alpha);
    let row1_norm = mode.vec_norm(&row1, p.norm.dual());
    let beta = mode.mul(
        mode.vec_norm(&t_times(alpha, &instant_column(&p.gains)), p.norm),
        row1_norm,
    );
    let gamma_c = mode.mul(
        mode.vec_norm(&t_times(alpha, &delayed_column(&p.gains)), p.norm),
        row1_norm,
    );
    (beta, gamma_c)
}

/// The evaluation of the rows C2 and C3 computed.
fn finish(
    mode: Mode,
    c2: Vec<C2Row>,
    c3: Vec<C3Row>,
    kappa: f64,
) -> Result<Evaluation, MeasureError> {
    // A NaN value counts as the worst (+inf), so it surfaces instead of being skipped.
    let argmax = |v: &mut dyn Iterator<Item = f64>| {
        let mut best = (0, f64::NEG_INFINITY);
        for (i, x) in v.enumerate() {
            let x = if x.is_nan() { f64::INFINITY } else { x };
            if x > best.1 {
                best = (i, x);
            }
        }
        best.0
    };
    let c2_worst = argmax(&mut c2.iter().map(|r| r.value));
    let c3_worst = argmax(&mut c3.iter().map(|r| r.value));
    Ok(Evaluation {
        mode,
        c2,
        c3,
        c2_worst,
        c3_worst,
        kappa,
    })
}

/// Most uncertain entries of D_i and S_i a row's sup of mu_p enumerates the vertices of;
/// beyond, mu_p of the interval matrix itself bounds the sup (rigorous, possibly looser).
const MAX_VERTEX_ENTRIES: usize = 10;

/// sup over D_i and S_i of mu_p(T A_bar_ii T^-1) for a general row (in the mode's sense),
/// with T = T (x) I_n. mu_p is convex and the matrix affine in the entries of D_i and S_i,
/// so the sup over their box is the max over its vertices: enumerated while there are at
/// most [`MAX_VERTEX_ENTRIES`] uncertain entries. Without D_i the matrix is block diagonal
/// over the n components (a permutation, an isometry of every p-norm), so mu_p is the max
/// over components of the scalar (q+1) x (q+1) blocks of [`a_ii`].
pub(super) fn general_mu(
    p: &Problem,
    row: &crate::jacobian::Row,
    n: usize,
    (t, ti): (&IMat, &IMat),
    mode: Mode,
    scalars: &mut ScalarMu,
) -> Result<f64, MeasureError> {
    let mut scalar = |s: Interval| -> Result<f64, MeasureError> {
        let key = (row.leader, s.lo().to_bits(), s.hi().to_bits());
        if let Some(&v) = scalars.0.get(&key) {
            return Ok(v);
        }
        let m = &(t * &a_ii(&p.gains, row.leader, s)) * ti;
        let v = mode.mu(&m, p.norm)?;
        scalars.0.insert(key, v);
        Ok(v)
    };
    let Some(d) = &row.dynamics else {
        let mut worst = f64::NEG_INFINITY;
        let slopes: Vec<Interval> = if row.self_slopes.is_empty() {
            vec![Interval::ZERO]
        } else {
            row.self_slopes.clone()
        };
        for s in slopes {
            for v in [s.lo(), s.hi()] {
                worst = max_nan(worst, scalar(Interval::point(v))?);
            }
        }
        return Ok(worst);
    };
    let q1 = p.gains.leader.len();
    let big_t = kron_identity(t, n);
    let big_ti = kron_identity(ti, n);
    // The uncertain entries: D_i's (index k * n + l) then S_i's (n * n + k).
    let mut uncertain: Vec<usize> = (0..n * n)
        .filter(|&e| !d.as_slice()[e].is_point())
        .collect();
    uncertain.extend(
        (0..row.self_slopes.len())
            .filter(|&k| !row.self_slopes[k].is_point())
            .map(|k| n * n + k),
    );
    let build = |pick: &dyn Fn(usize, Interval) -> Interval| -> IMat {
        let mut a = IMat::zeros(q1 * n, q1 * n);
        for k in 0..q1 {
            let lead = if row.leader {
                p.gains.exact(GainVector::Leader, k)
            } else {
                Interval::ZERO
            };
            let b = p.gains.exact(GainVector::Instant, k);
            for c in 0..n {
                if k + 1 < q1 {
                    a.set(k * n + c, (k + 1) * n + c, Interval::ONE);
                }
                let s = row
                    .self_slopes
                    .get(c)
                    .map_or(Interval::ZERO, |&s| pick(n * n + c, s));
                let v = -(lead + b * s);
                a.set(k * n + c, c, a.get(k * n + c, c) + v);
            }
        }
        for k in 0..n {
            for l in 0..n {
                let e = pick(k * n + l, d.get(k, l));
                a.set(k, l, a.get(k, l) + e);
            }
        }
        a
    };
    let mu_of = |a: IMat| mode.mu(&(&(&big_t * &a) * &big_ti), p.norm);
    if uncertain.len() > MAX_VERTEX_ENTRIES {
        return mu_of(build(&|_, x| x));
    }
    let mut worst = f64::NEG_INFINITY;
    for mask in 0u32..(1 << uncertain.len()) {
        let pick = |e: usize, x: Interval| match uncertain.iter().position(|&u| u == e) {
            Some(bit) if mask >> bit & 1 == 1 => Interval::point(x.hi()),
            Some(_) => Interval::point(x.lo()),
            None => x,
        };
        worst = max_nan(worst, mu_of(build(&pick))?);
    }
    Ok(worst)
}

/// mu_p(T A_bar_ii(s) T^-1) of the scalar blocks of rows without dynamics, by leader link and
/// slope sum s, for one transform and mode: rows of a weighted network share many
/// of their vertices (every S_ik.lo = 0, equal components).
#[derive(Default)]
pub(super) struct ScalarMu(std::collections::HashMap<(bool, u64, u64), f64>);

/// M (x) I_n.
fn kron_identity(m: &IMat, n: usize) -> IMat {
    let (r, c) = (m.rows(), m.cols());
    IMat::from_fn(r * n, c * n, |i, j| {
        if i % n == j % n {
            m.get(i / n, j / n)
        } else {
            Interval::ZERO
        }
    })
}
