//! Tests of the equilibrium solver, with small [`System`]s written out by hand.

mod imat_tests;
mod solve_tests;

use super::{SparseRows, System, Undefined};
use crate::interval::Interval;

/// A scalar equation f(x) = 0 given by the function, its derivative and their enclosures.
pub(super) struct Scalar {
    pub f: fn(f64) -> f64,
    pub df: fn(f64) -> f64,
    pub f_encl: fn(Interval) -> Result<Interval, Undefined>,
    pub df_encl: fn(Interval) -> Result<Interval, Undefined>,
}

impl System for Scalar {
    fn dim(&self) -> usize {
        1
    }
    fn eval(&self, x: &[f64], out: &mut [f64]) {
        out[0] = (self.f)(x[0]);
    }
    fn eval_interval(&self, x: &[Interval], out: &mut [Interval]) -> Result<(), Undefined> {
        out[0] = (self.f_encl)(x[0])?;
        Ok(())
    }
    fn jacobian(&self, x: &[f64]) -> SparseRows<f64> {
        let mut j = SparseRows::new(1);
        j.push_row([(0, (self.df)(x[0]))]);
        j
    }
    fn jacobian_enclosure(&self, x: &[Interval]) -> Result<SparseRows<Interval>, Undefined> {
        let mut j = SparseRows::new(1);
        j.push_row([(0, (self.df_encl)(x[0])?)]);
        Ok(j)
    }
}

/// F(x) = A x - b for a sparse A with small integer (exact) entries.
pub(super) struct Linear {
    pub a: SparseRows<f64>,
    pub b: Vec<f64>,
}

impl System for Linear {
    fn dim(&self) -> usize {
        self.b.len()
    }
    fn eval(&self, x: &[f64], out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate() {
            let (cols, vals) = self.a.row(i);
            *o = cols.iter().zip(vals).map(|(&j, &v)| v * x[j]).sum::<f64>() - self.b[i];
        }
    }
    fn eval_interval(&self, x: &[Interval], out: &mut [Interval]) -> Result<(), Undefined> {
        for (i, o) in out.iter_mut().enumerate() {
            let (cols, vals) = self.a.row(i);
            let ax: Interval = cols.iter().zip(vals).map(|(&j, &v)| v * x[j]).sum();
            *o = ax - self.b[i];
        }
        Ok(())
    }
    fn jacobian(&self, _: &[f64]) -> SparseRows<f64> {
        self.a.clone()
    }
    fn jacobian_enclosure(&self, _: &[Interval]) -> Result<SparseRows<Interval>, Undefined> {
        let m = self.b.len();
        let mut j = SparseRows::new(m);
        for i in 0..m {
            let (cols, vals) = self.a.row(i);
            j.push_row(
                cols.iter()
                    .zip(vals)
                    .map(|(&c, &v)| (c, Interval::point(v))),
            );
        }
        Ok(j)
    }
}

/// The Hopfield chain x_i' = -c x_i + w tanh(x_{i-1}) + w tanh(x_{i-2}) + u (terms with a
/// negative index left out): F is the right-hand side.
pub(super) struct HopfieldChain {
    pub n: usize,
    pub c: f64,
    pub w: f64,
    pub u: f64,
}

impl HopfieldChain {
    /// The upstream neighbours of neuron i.
    fn upstream(i: usize) -> impl Iterator<Item = usize> {
        i.saturating_sub(2)..i
    }
}

impl System for HopfieldChain {
    fn dim(&self) -> usize {
        self.n
    }
    fn eval(&self, x: &[f64], out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate() {
            let coupling: f64 = Self::upstream(i).map(|j| self.w * x[j].tanh()).sum();
            *o = -self.c * x[i] + coupling + self.u;
        }
    }
    fn eval_interval(&self, x: &[Interval], out: &mut [Interval]) -> Result<(), Undefined> {
        for (i, o) in out.iter_mut().enumerate() {
            let coupling: Interval = Self::upstream(i).map(|j| self.w * x[j].tanh()).sum();
            *o = -self.c * x[i] + coupling + self.u;
        }
        Ok(())
    }
    fn jacobian(&self, x: &[f64]) -> SparseRows<f64> {
        let mut j = SparseRows::with_capacity(self.n, self.n, 3 * self.n);
        for i in 0..self.n {
            let sech2 = |v: f64| 1.0 - v.tanh() * v.tanh();
            let row = Self::upstream(i).map(|k| (k, self.w * sech2(x[k])));
            j.push_row(row.chain([(i, -self.c)]));
        }
        j
    }
    fn jacobian_enclosure(&self, x: &[Interval]) -> Result<SparseRows<Interval>, Undefined> {
        let mut j = SparseRows::with_capacity(self.n, self.n, 3 * self.n);
        for i in 0..self.n {
            let sech2 = |v: Interval| Interval::ONE - v.tanh().sqr();
            let row = Self::upstream(i).map(|k| (k, self.w * sech2(x[k])));
            j.push_row(row.chain([(i, Interval::point(-self.c))]));
        }
        Ok(j)
    }
}

/// The paper-style chain of the brief: c = 40, w = 15 on the two upstream neighbours, u = 1.
pub(super) fn hopfield(n: usize) -> HopfieldChain {
    HopfieldChain {
        n,
        c: 40.0,
        w: 15.0,
        u: 1.0,
    }
}

/// The equilibrium of the chain by the fixed-point iteration x = (W tanh(x) + u) / c from 0,
/// run until the update is at rounding level (4 eps |x|_inf). The map is a contraction with
/// factor L = 2 w / c = 0.75 in the inf-norm, so the result is within
/// 4 eps |x| L / (1 - L) = 12 eps |x| of the equilibrium, plus the rounding of one sweep.
pub(super) fn hopfield_fixed_point(h: &HopfieldChain) -> Vec<f64> {
    let mut x = vec![0.0_f64; h.n];
    for _ in 0..10_000 {
        let next: Vec<f64> = (0..h.n)
            .map(|i| {
                let coupling: f64 = HopfieldChain::upstream(i).map(|j| h.w * x[j].tanh()).sum();
                (coupling + h.u) / h.c
            })
            .collect();
        let change = next
            .iter()
            .zip(&x)
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        let scale = next.iter().fold(0.0_f64, |m, a| m.max(a.abs()));
        x = next;
        if change <= 4.0 * f64::EPSILON * scale {
            return x;
        }
    }
    panic!("the fixed-point iteration did not settle in 10000 sweeps");
}
