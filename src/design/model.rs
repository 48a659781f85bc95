//! The design problem at one fixed transform T: C2 and C3 as convex functions of the free
//! gains. With m = q + 1, r the first row of T^-1 and J the shift (ones above the diagonal),
//! for agent class (l, d) and slope sum S:
//!
//! ```text
//! T_i A_bar_ii T_i^-1 = P0 - (T v) r^T,   P0 = T J T^-1,   v = l a + S b
//! C2_i = max_vertices mu_p(P0 - (T v) r^T) + w_S |r|_p* |T b|_p
//! C3_i = 2 d max|s| |r|_p* |T c|_p
//! ```
//!
//! (the slope-vertex rule [`SlopeVertices`] of the certifier: its endpoints S in
//! {d s_lo, d s_hi} with w_S = d max|s|, or its counts m of links at s_hi). Every entry is
//! affine in the gains, so mu_p and the norms are convex in them: the design at fixed T is
//! a convex program.

use crate::certify::Problem;
use crate::jacobian::{Gains, SlopeVertices};
use crate::spec::{GainKind, Norm};

/// An affine function of the design variables: `constant + coef . x`.
#[derive(Clone, Debug, PartialEq)]
pub struct Affine {
    pub constant: f64,
    pub coef: Vec<f64>,
}

impl Affine {
    pub fn constant(c: f64, n: usize) -> Affine {
        Affine {
            constant: c,
            coef: vec![0.0; n],
        }
    }
    pub fn eval(&self, x: &[f64]) -> f64 {
        self.constant + self.coef.iter().zip(x).map(|(a, b)| a * b).sum::<f64>()
    }
    fn axpy(&mut self, s: f64, o: &Affine) {
        self.constant += s * o.constant;
        for (a, b) in self.coef.iter_mut().zip(&o.coef) {
            *a += s * b;
        }
    }
    fn scaled(&self, s: f64) -> Affine {
        Affine {
            constant: s * self.constant,
            coef: self.coef.iter().map(|c| s * c).collect(),
        }
    }
}

/// Where each gain comes from: a design variable or a fixed value.
#[derive(Clone, Debug)]
pub struct Layout {
    /// (kind, k) of each design variable.
    pub vars: Vec<(GainKind, usize)>,
    pub fixed: Gains,
}

impl Layout {
    pub fn new(fixed: &Gains, free: &[GainKind]) -> Layout {
        let m = fixed.leader.len();
        let mut vars = Vec::new();
        for kind in [GainKind::Leader, GainKind::Instant, GainKind::Delayed] {
            if free.contains(&kind) {
                vars.extend((0..m).map(|k| (kind, k)));
            }
        }
        Layout {
            vars,
            fixed: fixed.clone(),
        }
    }
    /// The gain vector of `kind` as affine functions of x.
    pub fn gain(&self, kind: GainKind) -> Vec<Affine> {
        let n = self.vars.len();
        let base = match kind {
            GainKind::Leader => &self.fixed.leader,
            GainKind::Instant => &self.fixed.instant,
            GainKind::Delayed => &self.fixed.delayed,
        };
        base.iter()
            .enumerate()
            .map(
                |(k, &g)| match self.vars.iter().position(|v| *v == (kind, k)) {
                    Some(j) => {
                        let mut a = Affine::constant(0.0, n);
                        a.coef[j] = 1.0;
                        a
                    }
                    None => Affine::constant(g, n),
                },
            )
            .collect()
    }
    /// The gains at design point x.
    pub fn gains(&self, x: &[f64]) -> Gains {
        let eval = |kind| self.gain(kind).iter().map(|a| a.eval(x)).collect();
        Gains {
            // The fixed gains keep the enclosures of the numbers the spec wrote.
            written: self.fixed.written.clone(),
            ..Gains::new(
                eval(GainKind::Leader),
                eval(GainKind::Instant),
                eval(GainKind::Delayed),
            )
        }
    }
    pub fn is_free(&self, kind: GainKind) -> bool {
        self.vars.iter().any(|v| v.0 == kind)
    }
}

/// A square matrix and a vector whose entries are affine in x.
pub type AffMat = Vec<Vec<Affine>>;

/// One convex term of a C2 row: mu_p of an affine matrix plus `weight` times |y|_p of an
/// affine vector.
#[derive(Clone, Debug)]
pub struct C2Row {
    pub class: usize,
    pub matrix: AffMat,
    pub weight: f64,
    pub vector: Vec<Affine>,
}

/// The model at one transform.
#[derive(Clone, Debug)]
pub struct Model {
    pub norm: Norm,
    pub nvars: usize,
    pub c2: Vec<C2Row>,
    /// C3 of the worst class: `weight * |vector|_p`.
    pub c3_weight: f64,
    pub c3_vector: Vec<Affine>,
    /// kappa = ||T||_p ||T^-1||_p (floating point; the certificate recomputes it rigorously).
    pub kappa: f64,
}

fn mat_mul(a: &[Vec<f64>], b: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let n = a.len();
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| (0..n).map(|k| a[i][k] * b[k][j]).sum())
                .collect()
        })
        .collect()
}

/// T (upper bidiagonal, alphas above the diagonal) and T^-1 in floating point.
pub fn transform(alpha: &[f64]) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let m = alpha.len() + 1;
    let mut t = vec![vec![0.0; m]; m];
    for i in 0..m {
        t[i][i] = 1.0;
        if i + 1 < m {
            t[i][i + 1] = alpha[i];
        }
    }
    // T^-1 of a unit upper bidiagonal matrix: entry (i, j) = prod_{k = i..j-1} (-alpha_k).
    let ti: Vec<Vec<f64>> = (0..m)
        .map(|i| {
            (0..m)
                .map(|j| {
                    if j < i {
                        0.0
                    } else {
                        alpha[i..j].iter().map(|a| -a).product()
                    }
                })
                .collect()
        })
        .collect();
    (t, ti)
}

pub fn vec_norm(v: &[f64], p: Norm) -> f64 {
    match p {
        Norm::One => v.iter().map(|x| x.abs()).sum(),
        Norm::Two => v.iter().map(|x| x * x).sum::<f64>().sqrt(),
        Norm::Inf => v.iter().fold(0.0, |m, x| m.max(x.abs())),
    }
}

fn mat_norm(a: &[Vec<f64>], p: Norm) -> f64 {
    let m = crate::measure::Mat::from_fn(a.len(), a.len(), |i, j| a[i][j]);
    crate::measure::norm_approx(&m, p)
}

impl Model {
    /// The model of `problem` (its gains give the fixed values) at transform `alpha`.
    pub fn new(problem: &Problem, layout: &Layout, alpha: &[f64]) -> Model {
        let n = layout.vars.len();
        let m = alpha.len() + 1;
        let p = problem.norm;
        let (t, ti) = transform(alpha);
        let mut shift = vec![vec![0.0; m]; m];
        for i in 0..m.saturating_sub(1) {
            shift[i][i + 1] = 1.0;
        }
        let p0 = mat_mul(&mat_mul(&t, &shift), &ti);
        let r: Vec<f64> = ti[0].clone();
        let rho = vec_norm(&r, p.dual());
        let tv = |v: &[Affine]| -> Vec<Affine> {
            (0..m)
                .map(|i| {
                    let mut acc = Affine::constant(0.0, n);
                    for (k, vk) in v.iter().enumerate() {
                        acc.axpy(t[i][k], vk);
                    }
                    acc
                })
                .collect()
        };
        let a = layout.gain(GainKind::Leader);
        let b = layout.gain(GainKind::Instant);
        let c = layout.gain(GainKind::Delayed);
        let tb = tv(&b);
        let instant_zero =
            !layout.is_free(GainKind::Instant) && layout.fixed.instant.iter().all(|&x| x == 0.0);
        let (s_lo, s_hi) = (problem.slopes.lo(), problem.slopes.hi());
        let smag = problem.slopes.mag();
        let mut rows = Vec::new();
        for (ci, class) in problem.classes.iter().enumerate() {
            let d = class.in_degree;
            let l = if class.hears_leader { 1.0 } else { 0.0 };
            let rule = SlopeVertices::of(problem.dimension, d, instant_zero);
            let vertices: Vec<(f64, f64)> = if rule == SlopeVertices::Endpoints {
                let s = [d as f64 * s_lo, d as f64 * s_hi];
                let mut v = vec![(s[0], d as f64 * smag)];
                if !instant_zero && (s[1] - s[0]).abs() > 0.0 {
                    v.push((s[1], d as f64 * smag));
                }
                v
            } else {
                (0..=d)
                    .map(|k| {
                        (
                            k as f64 * s_hi + (d - k) as f64 * s_lo,
                            k as f64 * s_hi.abs() + (d - k) as f64 * s_lo.abs(),
                        )
                    })
                    .collect()
            };
            for (s_sum, w) in vertices {
                // v = l a + S b, then P = P0 - (T v) r^T.
                let v: Vec<Affine> = (0..m)
                    .map(|k| {
                        let mut e = a[k].scaled(l);
                        e.axpy(s_sum, &b[k]);
                        e
                    })
                    .collect();
                let tvv = tv(&v);
                let matrix: AffMat = (0..m)
                    .map(|i| {
                        (0..m)
                            .map(|j| {
                                let mut e = tvv[i].scaled(-r[j]);
                                e.constant += p0[i][j];
                                e
                            })
                            .collect()
                    })
                    .collect();
                rows.push(C2Row {
                    class: ci,
                    matrix,
                    weight: if instant_zero { 0.0 } else { w * rho },
                    vector: tb.clone(),
                });
            }
        }
        let dmax = problem
            .classes
            .iter()
            .map(|c| c.in_degree)
            .max()
            .unwrap_or(0);
        Model {
            norm: p,
            nvars: n,
            c2: rows,
            c3_weight: 2.0 * dmax as f64 * smag * rho,
            c3_vector: tv(&c),
            kappa: mat_norm(&t, p) * mat_norm(&ti, p),
        }
    }

    /// C2 of one row at x, and a subgradient (for the cutting planes of p = 2).
    pub fn c2_row(&self, row: &C2Row, x: &[f64]) -> (f64, Vec<f64>) {
        let m = row.matrix.len();
        let pm = crate::measure::Mat::from_fn(m, m, |i, j| row.matrix[i][j].eval(x));
        let mut value = crate::measure::mu_approx(&pm, self.norm);
        let mut grad = vec![0.0; self.nvars];
        if let Some(v) = crate::measure::top_eigenvector_of_symmetric_part(&pm) {
            for i in 0..m {
                for j in 0..m {
                    let s = v[i] * v[j];
                    for (g, c) in grad.iter_mut().zip(&row.matrix[i][j].coef) {
                        *g += s * c;
                    }
                }
            }
        }
        if row.weight > 0.0 {
            let (nv, ng) = norm2_with_gradient(&row.vector, x);
            value += row.weight * nv;
            for (g, c) in grad.iter_mut().zip(ng) {
                *g += row.weight * c;
            }
        }
        (value, grad)
    }

    /// The top eigenvector of the symmetric part of the row's matrix at x.
    pub fn c2_direction(&self, row: &C2Row, x: &[f64]) -> Option<Vec<f64>> {
        let m = row.matrix.len();
        let pm = crate::measure::Mat::from_fn(m, m, |i, j| row.matrix[i][j].eval(x));
        crate::measure::top_eigenvector_of_symmetric_part(&pm)
    }

    /// The unit vector of T c at x (None at 0).
    pub fn c3_direction(&self, x: &[f64]) -> Option<Vec<f64>> {
        let y: Vec<f64> = self.c3_vector.iter().map(|a| a.eval(x)).collect();
        let n = vec_norm(&y, Norm::Two);
        (n > 0.0).then(|| y.iter().map(|v| v / n).collect())
    }

    /// The affine minorant v^T P(x) v of mu_2 (plus 0 for the norm term, itself >= 0), valid
    /// for every x when |v| = 1.
    pub fn c2_direction_cut(&self, row: &C2Row, v: &[f64]) -> Affine {
        let mut acc = Affine::constant(0.0, self.nvars);
        for (i, vi) in v.iter().enumerate() {
            for (j, vj) in v.iter().enumerate() {
                acc.axpy(vi * vj, &row.matrix[i][j]);
            }
        }
        acc
    }

    /// The affine minorant weight * g^T (T c)(x) of C3, valid for every x when |g| = 1.
    pub fn c3_direction_cut(&self, g: &[f64]) -> Affine {
        let mut acc = Affine::constant(0.0, self.nvars);
        for (gk, a) in g.iter().zip(&self.c3_vector) {
            acc.axpy(self.c3_weight * gk, a);
        }
        acc
    }

    /// C3 at x and a subgradient.
    pub fn c3(&self, x: &[f64]) -> (f64, Vec<f64>) {
        let (v, g) = norm2_with_gradient(&self.c3_vector, x);
        (
            self.c3_weight * v,
            g.iter().map(|c| self.c3_weight * c).collect(),
        )
    }

    /// max C2 and C3 at x in this model's norm (floating point).
    pub fn evaluate(&self, x: &[f64]) -> (f64, f64) {
        let p = self.norm;
        let c2 = self
            .c2
            .iter()
            .map(|row| {
                let m = row.matrix.len();
                let pm = crate::measure::Mat::from_fn(m, m, |i, j| row.matrix[i][j].eval(x));
                let y: Vec<f64> = row.vector.iter().map(|a| a.eval(x)).collect();
                crate::measure::mu_approx(&pm, p) + row.weight * vec_norm(&y, p)
            })
            .fold(f64::NEG_INFINITY, f64::max);
        let y: Vec<f64> = self.c3_vector.iter().map(|a| a.eval(x)).collect();
        (c2, self.c3_weight * vec_norm(&y, p))
    }
}

/// |y(x)|_2 and its gradient in x (zero at y = 0, a valid subgradient there).
fn norm2_with_gradient(y: &[Affine], x: &[f64]) -> (f64, Vec<f64>) {
    let vals: Vec<f64> = y.iter().map(|a| a.eval(x)).collect();
    let nv = vec_norm(&vals, Norm::Two);
    let mut g = vec![0.0; x.len()];
    if nv > 0.0 {
        for (yk, a) in vals.iter().zip(y) {
            for (gi, c) in g.iter_mut().zip(&a.coef) {
                *gi += yk / nv * c;
            }
        }
    }
    (nv, g)
}
