//! Nelder-Mead: the simplex and one step of it; the loop is [`super::maximise`].

use super::Value;
use crate::interval::max_nan;
use std::cmp::Ordering;

/// When the simplex is small enough to stop: its inf-norm radius around the best vertex
/// against this tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum XTolerance {
    /// radius < tol.
    Absolute(f64),
    /// radius < tol (1 + |x_best|_inf).
    Relative(f64),
}

/// What a step does after a reflection that beats only the worst vertex, or none.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Contraction {
    /// Contract inside (towards the worst vertex) and keep the point only if it is strictly
    /// better than the worst; else shrink. On a plateau (infeasible transforms all score
    /// -inf) the simplex then shrinks towards the best vertex instead of wandering.
    Inside,
    /// Contract outside when the reflection beats the worst vertex, inside when it does not,
    /// and keep the point when it is no worse than the one it contracts from.
    OutsideOrInside,
}

/// The settings of a Nelder-Mead run (maximising).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NelderMead {
    /// The initial simplex: x0 and x0 + step e_k (- step e_k where + would leave the box).
    pub step: f64,
    /// Every point is clamped to [-h, h]^q; `None`: unbounded.
    pub half_width: Option<f64>,
    pub x_tolerance: XTolerance,
    /// Also stop when the values of the best and worst vertices differ by at most this
    /// relative amount (of max(|f_best|, this)); `None`: no such rule.
    pub f_tolerance: Option<f64>,
    pub contraction: Contraction,
}

/// The q + 1 vertices and their values, best first after [`Simplex::sort`].
#[derive(Clone, Debug)]
pub struct Simplex<V> {
    vertices: Vec<(Vec<f64>, V)>,
    /// Objective evaluations made so far.
    pub evaluations: usize,
}

impl<V: Value> Simplex<V> {
    /// Best vertex first; the sort is stable, so ties keep their order.
    pub fn sort(&mut self) {
        self.vertices.sort_by(|a, b| b.1.compare(&a.1));
    }

    /// The first vertex and its value.
    pub fn into_best(mut self) -> (Vec<f64>, V) {
        self.vertices.swap_remove(0)
    }
}

impl NelderMead {
    fn clamp(&self, v: &mut [f64]) {
        if let Some(h) = self.half_width {
            for x in v.iter_mut() {
                *x = x.clamp(-h, h);
            }
        }
    }

    fn eval<V: Value>(&self, f: &dyn Fn(&[f64]) -> V, s: &mut Simplex<V>, v: &[f64]) -> V {
        s.evaluations += 1;
        f(v)
    }

    /// The initial simplex around `x0`.
    pub fn start<V: Value>(&self, f: &dyn Fn(&[f64]) -> V, x0: &[f64]) -> Simplex<V> {
        let q = x0.len();
        let mut s = Simplex {
            vertices: Vec::with_capacity(q + 1),
            evaluations: 0,
        };
        let f0 = self.eval(f, &mut s, x0);
        s.vertices.push((x0.to_vec(), f0));
        for k in 0..q {
            let mut v = x0.to_vec();
            let inside = self.half_width.is_none_or(|h| v[k] + self.step <= h);
            v[k] += if inside { self.step } else { -self.step };
            self.clamp(&mut v);
            let fv = self.eval(f, &mut s, &v);
            s.vertices.push((v, fv));
        }
        s
    }

    /// Whether the sorted simplex meets the tolerances.
    pub fn converged<V: Value>(&self, s: &Simplex<V>) -> bool {
        let best = &s.vertices[0];
        let radius: f64 = s.vertices[1..]
            .iter()
            .map(|(v, _)| {
                v.iter()
                    .zip(&best.0)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, max_nan)
            })
            .fold(0.0, max_nan);
        let small = match self.x_tolerance {
            XTolerance::Absolute(tol) => radius < tol,
            XTolerance::Relative(tol) => {
                radius < tol * (1.0 + best.0.iter().fold(0.0_f64, |m, x| max_nan(m, x.abs())))
            }
        };
        let flat = self.f_tolerance.is_some_and(|tol| {
            let worst = s.vertices[s.vertices.len() - 1].1.level();
            let spread = (best.1.level() - worst).abs();
            spread.is_finite() && spread <= tol * best.1.level().abs().max(tol)
        });
        small || flat
    }

    /// One step on the sorted simplex: reflect the worst vertex through the centroid of the
    /// others, then expand, contract or shrink.
    pub fn step<V: Value>(&self, f: &dyn Fn(&[f64]) -> V, s: &mut Simplex<V>) {
        let q = s.vertices.len() - 1;
        let centroid: Vec<f64> = (0..q)
            .map(|k| s.vertices[..q].iter().map(|(v, _)| v[k]).sum::<f64>() / q as f64)
            .collect();
        let worst = s.vertices[q].0.clone();
        // c + t (w - c): t = -1 reflects, -2 expands, -0.5 contracts outside, 0.5 inside.
        let along = |t: f64| -> Vec<f64> {
            let mut v: Vec<f64> = (0..q)
                .map(|k| centroid[k] + t * (worst[k] - centroid[k]))
                .collect();
            self.clamp(&mut v);
            v
        };
        let better = |a: &V, b: &V| a.compare(b) == Ordering::Greater;
        let r = along(-1.0);
        let fr = self.eval(f, s, &r);
        if better(&fr, &s.vertices[0].1) {
            let e = along(-2.0);
            let fe = self.eval(f, s, &e);
            s.vertices[q] = if better(&fe, &fr) { (e, fe) } else { (r, fr) };
            return;
        }
        if better(&fr, &s.vertices[q - 1].1) {
            s.vertices[q] = (r, fr);
            return;
        }
        let outside =
            self.contraction == Contraction::OutsideOrInside && better(&fr, &s.vertices[q].1);
        let c = along(if outside { -0.5 } else { 0.5 });
        let fc = self.eval(f, s, &c);
        let keep = match self.contraction {
            Contraction::Inside => better(&fc, &s.vertices[q].1),
            Contraction::OutsideOrInside => {
                let from = if outside { &fr } else { &s.vertices[q].1 };
                fc.compare(from) != Ordering::Less
            }
        };
        if keep {
            s.vertices[q] = (c, fc);
            return;
        }
        let best = s.vertices[0].0.clone();
        for k in 1..=q {
            let mut v: Vec<f64> = s.vertices[k]
                .0
                .iter()
                .zip(&best)
                .map(|(x, b)| b + 0.5 * (x - b))
                .collect();
            self.clamp(&mut v);
            let fv = self.eval(f, s, &v);
            s.vertices[k] = (v, fv);
        }
    }
}
