//! Second-order upper bounds of the search objective over a box of transforms: the centred
//! (mean-value) form with interval automatic differentiation.
//!
//! Plain interval evaluation over a box of width w overestimates the objective by O(w), so
//! near a smooth optimum the branch and bound would need O(1/tol) boxes. The mean-value form
//! `H(B) in H(c) + grad H(B) . (B - c)` overestimates by O(w^2) where the gradient vanishes,
//! which makes the count of boxes around the optimum independent of the tolerance.
//!
//! It is applied to a smooth majorant H of the objective, fixed by the centre c of the box:
//!
//! * mu_p(P) >= v^T P v / v^T v (p = 2, v the top eigenvector of Sym P(c)), and
//!   mu_inf(P) >= P_ii + sum_{j != i} s_j P_ij (i the worst row at c, s_j = sign P_ij(c)),
//!   likewise for p = 1 on columns;
//! * |u|_2 >= w.u / |w| (w = u(c)), |u|_1 >= sum_k s_k u_k, |u|_inf >= s_k u_k; and
//!   ||M||_2 >= x^T M y / (|x||y|) with top singular vectors at c;
//! * C2 of the class worst at c, at the slope vertex worst at c, and C3 of the class worst at
//!   c: any fixed choice bounds the maximum over classes and vertices from below.
//!
//! Each of these minorants equals the quantity at c (up to the accuracy of the directions),
//! so H(c) is the objective at c and the bound is tight to second order. Products of
//! minorants of norms are used only where every factor stays >= 0 on the box, quotients only
//! where the denominator stays > 0; otherwise no centred bound is returned and the caller
//! keeps the plain interval bound.

use super::evaluate::{evaluate_with, Mode, Problem};
use super::rate::{lambda_lower, lambda_upper};
use crate::interval::Interval;
use crate::jacobian::{a_ii, GainVector, SlopeVertices};
use crate::measure::{self, mu_approx, Mat};
use crate::spec::{Norm, Objective, MAX_LAYERS};
use std::ops::{Add, Mul, Neg, Sub};

/// A value and its gradient with respect to alpha_1..alpha_q, each enclosed over a box.
#[derive(Clone, Copy, Debug)]
struct Ad {
    v: Interval,
    g: [Interval; MAX_LAYERS],
}

impl Ad {
    fn constant(v: Interval) -> Ad {
        Ad {
            v,
            g: [Interval::ZERO; MAX_LAYERS],
        }
    }
    fn var(v: Interval, k: usize) -> Ad {
        let mut g = [Interval::ZERO; MAX_LAYERS];
        g[k] = Interval::ONE;
        Ad { v, g }
    }
    fn scale(self, c: Interval) -> Ad {
        Ad {
            v: self.v * c,
            g: self.g.map(|x| x * c),
        }
    }
    /// self / o, `None` unless o's value stays away from 0.
    fn div(self, o: Ad) -> Option<Ad> {
        if o.v.contains(0.0) {
            return None;
        }
        let v = self.v / o.v;
        let o2 = o.v.sqr();
        let mut g = [Interval::ZERO; MAX_LAYERS];
        for (k, gk) in g.iter_mut().enumerate() {
            *gk = (self.g[k] * o.v - self.v * o.g[k]) / o2;
        }
        Some(Ad { v, g })
    }
}

impl Add for Ad {
    type Output = Ad;
    fn add(self, o: Ad) -> Ad {
        let mut g = self.g;
        for (k, gk) in g.iter_mut().enumerate() {
            *gk += o.g[k];
        }
        Ad { v: self.v + o.v, g }
    }
}
impl Sub for Ad {
    type Output = Ad;
    fn sub(self, o: Ad) -> Ad {
        self + (-o)
    }
}
impl Neg for Ad {
    type Output = Ad;
    fn neg(self) -> Ad {
        Ad {
            v: -self.v,
            g: self.g.map(|x| -x),
        }
    }
}
impl Mul for Ad {
    type Output = Ad;
    fn mul(self, o: Ad) -> Ad {
        let mut g = [Interval::ZERO; MAX_LAYERS];
        for (k, gk) in g.iter_mut().enumerate() {
            *gk = self.g[k] * o.v + self.v * o.g[k];
        }
        Ad { v: self.v * o.v, g }
    }
}

/// A small dense square matrix of `Ad`.
#[derive(Clone, Debug)]
struct AdMat {
    n: usize,
    d: Vec<Ad>,
}

impl AdMat {
    fn identity(n: usize) -> AdMat {
        let mut d = vec![Ad::constant(Interval::ZERO); n * n];
        for i in 0..n {
            d[i * n + i] = Ad::constant(Interval::ONE);
        }
        AdMat { n, d }
    }
    fn get(&self, i: usize, j: usize) -> Ad {
        self.d[i * self.n + j]
    }
    fn set(&mut self, i: usize, j: usize, x: Ad) {
        self.d[i * self.n + j] = x;
    }
    fn mul(&self, o: &AdMat) -> AdMat {
        let n = self.n;
        let mut d = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                let mut s = Ad::constant(Interval::ZERO);
                for k in 0..n {
                    s = s + self.get(i, k) * o.get(k, j);
                }
                d.push(s);
            }
        }
        AdMat { n, d }
    }
    fn mid(&self) -> Mat {
        Mat::from_fn(self.n, self.n, |i, j| self.get(i, j).v.mid())
    }
}

/// T(alpha), T(alpha)^-1 and e_0^T T^-1 over the box.
fn transforms(alpha: &[Interval]) -> (AdMat, AdMat, Vec<Ad>) {
    let m = alpha.len() + 1;
    let a: Vec<Ad> = alpha
        .iter()
        .enumerate()
        .map(|(k, &x)| Ad::var(x, k))
        .collect();
    let mut t = AdMat::identity(m);
    let mut ti = AdMat::identity(m);
    for (k, &ak) in a.iter().enumerate() {
        t.set(k, k + 1, ak);
    }
    for k in 0..m {
        let mut p = Ad::constant(Interval::ONE);
        for (l, &al) in a.iter().enumerate().skip(k) {
            p = p * (-al);
            ti.set(k, l + 1, p);
        }
    }
    let row1 = (0..m).map(|j| ti.get(0, j)).collect();
    (t, ti, row1)
}

/// T u for a constant column u.
fn t_times(t: &AdMat, u: &[Interval]) -> Vec<Ad> {
    (0..t.n)
        .map(|i| {
            (0..t.n).fold(Ad::constant(Interval::ZERO), |s, k| {
                s + t.get(i, k).scale(u[k])
            })
        })
        .collect()
}

fn sign(x: f64) -> f64 {
    if x < 0.0 {
        -1.0
    } else {
        1.0
    }
}

/// A linear minorant of a vector p-norm, taken at the centre value `w`.
#[derive(Clone, Debug)]
enum VecDir {
    /// Coefficients c_k with |u|_p >= sum_k c_k u_k (enclosed rigorously).
    Linear(Vec<Interval>),
}

fn vec_dir(w: &[f64], p: Norm) -> VecDir {
    let c = match p {
        Norm::Two => {
            let n2 = w
                .iter()
                .map(|&x| Interval::point(x).sqr())
                .sum::<Interval>();
            match n2.sqrt() {
                Some(norm) if norm.lo() > 0.0 => {
                    w.iter().map(|&x| Interval::point(x) / norm).collect()
                }
                _ => vec![Interval::ZERO; w.len()],
            }
        }
        Norm::One => w.iter().map(|&x| Interval::point(sign(x))).collect(),
        Norm::Inf => {
            let k = (0..w.len())
                .max_by(|&a, &b| w[a].abs().total_cmp(&w[b].abs()).then(b.cmp(&a)))
                .unwrap_or(0);
            (0..w.len())
                .map(|i| {
                    if i == k {
                        Interval::point(sign(w[i]))
                    } else {
                        Interval::ZERO
                    }
                })
                .collect()
        }
    };
    VecDir::Linear(c)
}

fn vec_minorant(d: &VecDir, u: &[Ad]) -> Ad {
    let VecDir::Linear(c) = d;
    u.iter()
        .zip(c)
        .fold(Ad::constant(Interval::ZERO), |s, (&x, &ck)| s + x.scale(ck))
}

/// A bilinear minorant of mu_p or ||.||_p of a matrix: sum_ij w_ij M_ij.
#[derive(Clone, Debug)]
struct MatDir(Vec<Interval>);

fn mat_minorant(d: &MatDir, m: &AdMat) -> Ad {
    m.d.iter()
        .zip(&d.0)
        .fold(Ad::constant(Interval::ZERO), |s, (&x, &w)| {
            if w == Interval::ZERO {
                s
            } else {
                s + x.scale(w)
            }
        })
}

/// For p in {1, inf}: weights on the worst row (p = inf) or column (p = 1) of `m`, the signs
/// of its entries, so that sum w_ij M_ij equals the row's |.|-sum at `m` and is below it
/// everywhere. With `measure` the diagonal entry counts with its sign (mu_p), otherwise with
/// its magnitude (||.||_p).
fn line_weights(m: &Mat, p: Norm, measure: bool) -> Vec<Interval> {
    let n = m.rows();
    let at = |i: usize, j: usize| {
        if p == Norm::Inf {
            m.get(i, j)
        } else {
            m.get(j, i)
        }
    };
    let term = |i: usize, j: usize| {
        if measure && j == i {
            at(i, i)
        } else {
            at(i, j).abs()
        }
    };
    let line = |i: usize| (0..n).map(|j| term(i, j)).sum::<f64>();
    let i = (0..n)
        .max_by(|&a, &b| line(a).total_cmp(&line(b)).then(b.cmp(&a)))
        .unwrap_or(0);
    let mut w = vec![Interval::ZERO; n * n];
    for j in 0..n {
        let s = if measure && j == i {
            1.0
        } else {
            sign(at(i, j))
        };
        let idx = if p == Norm::Inf { i * n + j } else { j * n + i };
        w[idx] = Interval::point(s);
    }
    w
}

/// sum of squares of `v` as an interval.
fn sum_sq(v: &[f64]) -> Interval {
    v.iter()
        .map(|&x| Interval::point(x).sqr())
        .sum::<Interval>()
}

/// Weights x_i y_j / d on all entries; zeros unless d > 0.
fn outer_weights(x: &[f64], y: &[f64], d: Interval) -> Vec<Interval> {
    let n = x.len();
    let mut w = vec![Interval::ZERO; n * y.len()];
    if d.lo() > 0.0 {
        for i in 0..n {
            for j in 0..y.len() {
                w[i * y.len() + j] = Interval::point(x[i]) * Interval::point(y[j]) / d;
            }
        }
    }
    w
}

/// Weights w with mu_p(M) >= sum w_ij M_ij, exact at the centre matrix `m`
/// (p = 2: v v^T / v^T v with v the top eigenvector of the symmetric part).
fn mu_dir(m: &Mat, p: Norm) -> MatDir {
    let n = m.rows();
    MatDir(match p {
        Norm::Two => match measure::top_eigenvector_of_symmetric_part(m) {
            Some(v) => outer_weights(&v, &v, sum_sq(&v)),
            None => vec![Interval::ZERO; n * n],
        },
        Norm::Inf | Norm::One => line_weights(m, p, true),
    })
}

/// Weights w with ||M||_p >= sum w_ij M_ij, exact at the centre matrix `m`
/// (p = 2: x y^T / (|x| |y|) with the top singular vectors).
fn norm_dir(m: &Mat, p: Norm) -> MatDir {
    let n = m.rows();
    MatDir(match p {
        Norm::Two => match measure::top_singular_vectors(m) {
            Some((x, y)) => match (sum_sq(&x).sqrt(), sum_sq(&y).sqrt()) {
                (Some(nx), Some(ny)) => outer_weights(&x, &y, nx * ny),
                _ => vec![Interval::ZERO; n * n],
            },
            None => vec![Interval::ZERO; n * n],
        },
        Norm::Inf | Norm::One => line_weights(m, p, false),
    })
}

/// The pieces of the majorant, chosen at the centre of a box.
struct Pieces {
    /// Leader flag of the class worst for C2 at the centre, and its slope vertex S*.
    leader: bool,
    s_star: Interval,
    /// C2 = mu(T A(S*) T^-1) + off * |T b|_p |e_0^T T^-1|_p*.
    off: Interval,
    /// C3 = c3 * |T c|_p |e_0^T T^-1|_p* for the class worst for C3.
    c3: Interval,
    mu: MatDir,
    tb: VecDir,
    tc: VecDir,
    row1: VecDir,
    kappa: Option<(MatDir, MatDir)>,
}

fn pieces(p: &Problem, c: &[f64], objective: Objective) -> Option<Pieces> {
    let point: Vec<Interval> = c.iter().map(|&x| Interval::point(x)).collect();
    let ev = evaluate_with(p, &point, Mode::Approx, false).ok()?;
    let class = p.classes[ev.c2_worst];
    let row = ev.c2[ev.c2_worst];
    let d = class.in_degree;
    let (s_lo, s_hi) = (p.slopes.lo(), p.slopes.hi());
    let instant_zero = p.gains.instant.iter().all(|&b| b == 0.0);
    let (t, ti, row1) = transforms(&point);
    let centre_p = |s: Interval| {
        let a = a_ii(&p.gains, class.hears_leader, s);
        let am = AdMat {
            n: a.rows(),
            d: a.as_slice().iter().map(|&x| Ad::constant(x)).collect(),
        };
        t.mul(&am).mul(&ti).mid()
    };
    let df = Interval::point(d as f64);
    let (s_star, off) =
        if SlopeVertices::of(p.dimension, d, instant_zero) == SlopeVertices::Endpoints {
            let (lo, hi) = (df * Interval::point(s_lo), df * Interval::point(s_hi));
            let s = if mu_approx(&centre_p(lo), p.norm) >= mu_approx(&centre_p(hi), p.norm) {
                lo
            } else {
                hi
            };
            (s, df * Interval::point(p.slopes.mag()))
        } else {
            let m = row.count_high;
            let mh = Interval::point(m as f64);
            let ml = Interval::point((d - m) as f64);
            (
                mh * Interval::point(s_hi) + ml * Interval::point(s_lo),
                mh * Interval::point(s_hi.abs()) + ml * Interval::point(s_lo.abs()),
            )
        };
    let mid = |v: &[Ad]| v.iter().map(|x| x.v.mid()).collect::<Vec<f64>>();
    let b3 = p.classes[ev.c3_worst].in_degree as f64;
    let kappa = (objective == Objective::Gain)
        .then(|| (norm_dir(&t.mid(), p.norm), norm_dir(&ti.mid(), p.norm)));
    Some(Pieces {
        leader: class.hears_leader,
        s_star,
        off,
        c3: Interval::point(2.0) * Interval::point(b3) * Interval::point(p.slopes.mag()),
        mu: mu_dir(&centre_p(s_star), p.norm),
        tb: vec_dir(
            &mid(&t_times(&t, &p.gains.exact_vector(GainVector::Instant))),
            p.norm,
        ),
        tc: vec_dir(
            &mid(&t_times(&t, &p.gains.exact_vector(GainVector::Delayed))),
            p.norm,
        ),
        row1: vec_dir(&mid(&row1), p.norm.dual()),
        kappa,
    })
}

/// Product of two minorants of non-negative quantities; `None` unless both stay >= 0.
fn product(a: Ad, b: Ad) -> Option<Ad> {
    (a.v.lo() >= 0.0 && b.v.lo() >= 0.0).then(|| a * b)
}

/// The primitive minorants over `alpha` (a box or a point): C2 of the chosen class and vertex,
/// C3 of the chosen class, and kappa when the objective needs it.
fn parts(p: &Problem, k: &Pieces, alpha: &[Interval]) -> Option<(Ad, Ad, Option<Ad>)> {
    let (t, ti, row1) = transforms(alpha);
    let a = a_ii(&p.gains, k.leader, k.s_star);
    let am = AdMat {
        n: a.rows(),
        d: a.as_slice().iter().map(|&x| Ad::constant(x)).collect(),
    };
    let pm = t.mul(&am).mul(&ti);
    let r1 = vec_minorant(&k.row1, &row1);
    let mut c2 = mat_minorant(&k.mu, &pm);
    if p.gains.instant.iter().any(|&b| b != 0.0) {
        c2 = c2
            + product(
                vec_minorant(
                    &k.tb,
                    &t_times(&t, &p.gains.exact_vector(GainVector::Instant)),
                ),
                r1,
            )?
            .scale(k.off);
    }
    let c3 = product(
        vec_minorant(
            &k.tc,
            &t_times(&t, &p.gains.exact_vector(GainVector::Delayed)),
        ),
        r1,
    )?
    .scale(k.c3);
    let kappa = match &k.kappa {
        Some((dt, dti)) => Some(product(mat_minorant(dt, &t), mat_minorant(dti, &ti))?),
        None => None,
    };
    Some((c2, c3, kappa))
}

/// The margin majorant and the objective majorant from the parts; `None` where the
/// objective's formula is not smooth over the whole box.
fn compose(c2: Ad, c3: Ad, kappa: Option<Ad>, objective: Objective, tau: f64) -> Option<(Ad, Ad)> {
    let margin = -c2 - c3;
    let obj = match objective {
        Objective::Margin => margin,
        Objective::Gain => -kappa?.div(margin)?,
        Objective::Rate => rate(-c2, c3, tau)?,
    };
    Some((margin, obj))
}

/// The mean-value enclosure over the box `b` with centre `c`: value at c plus the gradient
/// over the box times (b - c), intersected with the plain enclosure.
fn centred(at_c: Ad, over: Ad, b: &[Interval], c: &[f64]) -> Interval {
    let mut s = at_c.v;
    for (j, &bj) in b.iter().enumerate() {
        s += over.g[j] * (bj - Interval::point(c[j]));
    }
    s.intersect(over.v).unwrap_or(over.v)
}

/// `over` with its value enclosure tightened by the centred form.
fn tightened(at_c: Ad, over: Ad, b: &[Interval], c: &[f64]) -> Ad {
    Ad {
        v: centred(at_c, over, b, c),
        g: over.g,
    }
}

/// lambda_hat(sigma_bar, sigma_under) as an `Ad`: its value enclosed by monotonicity (it
/// increases with sigma_bar and decreases with sigma_under) and its gradient by implicit
/// differentiation of lambda - sigma_bar + sigma_under e^{lambda tau} = 0:
/// d lambda = (d sigma_bar - e^{lambda tau} d sigma_under) / (1 + sigma_under tau e^{lambda tau}).
fn rate(sb: Ad, su: Ad, tau: f64) -> Option<Ad> {
    if su.v.lo() < 0.0 || sb.v.lo() <= su.v.hi() {
        return None;
    }
    // Both ends rigorous: the root at the extreme corners, bracketed by interval
    // evaluations of the defining function (`rate`).
    let lo = lambda_lower(sb.v.lo(), su.v.hi(), tau)?;
    let hi = lambda_upper(sb.v.hi(), su.v.lo(), tau)?;
    let lam = Interval::new(lo, hi.max(lo));
    let tau_i = Interval::point(tau);
    let e = (lam * tau_i).exp();
    let den = Interval::ONE + su.v * tau_i * e;
    let mut g = [Interval::ZERO; MAX_LAYERS];
    for (j, gj) in g.iter_mut().enumerate() {
        *gj = (sb.g[j] - e * su.g[j]) / den;
    }
    Some(Ad { v: lam, g })
}

/// Rigorous upper bounds (margin, objective) over the box `b` by the centred form, or `None`
/// where the majorant does not apply (see the module documentation).
pub fn upper(p: &Problem, b: &[Interval], objective: Objective) -> Option<(f64, f64)> {
    // The majorants follow the class formulas; a general network keeps the plain bound.
    if p.general.is_some() {
        return None;
    }
    let c: Vec<f64> = b.iter().map(|x| x.mid()).collect();
    let k = pieces(p, &c, objective)?;
    let point: Vec<Interval> = c.iter().map(|&x| Interval::point(x)).collect();
    let (c2c, c3c, kc) = parts(p, &k, &point)?;
    let (c2b, c3b, kb) = parts(p, &k, b)?;
    // Second-order value enclosures of the parts make the quotient (gain) and the root
    // (rate) applicable on larger boxes, and their gradient bounds tighter.
    let c2b = tightened(c2c, c2b, b, &c);
    let c3b = tightened(c3c, c3b, b, &c);
    let kb = match (kc, kb) {
        (Some(a), Some(o)) => Some(tightened(a, o, b, &c)),
        _ => None,
    };
    let margin_c = -c2c - c3c;
    let margin_b = -c2b - c3b;
    let m = centred(margin_c, margin_b, b, &c).hi();
    let o = match (
        compose(c2c, c3c, kc, objective, p.tau_max),
        compose(c2b, c3b, kb, objective, p.tau_max),
    ) {
        (Some((_, o_c)), Some((_, o_b))) => centred(o_c, o_b, b, &c).hi(),
        // Where the composite is not smooth on the whole box (the margin may reach 0 in
        // it), bound the objective by monotonicity from the tight enclosures of its parts:
        // gamma decreases with the margin and grows with kappa, lambda_hat grows with
        // sigma_bar = -C2 and decreases with sigma_under = C3.
        _ if m <= 0.0 => m,
        _ => match objective {
            Objective::Margin => m,
            Objective::Gain => -crate::interval::div_down(kb?.v.lo().max(0.0), m),
            Objective::Rate => lambda_upper(-c2b.v.lo(), c3b.v.lo().max(0.0), p.tau_max)?,
        },
    };
    (m.is_finite() && o.is_finite()).then_some((m, o))
}
