//! The disturbances d_i(t) = w_i(t) + sum_m dbar_{i,m} t^m, residuals compiled once.

use crate::expr::Compiled;
use crate::spec::Disturbance;

/// The disturbance of one agent, with the parts the options switched off left empty.
#[derive(Clone, Debug)]
pub(super) struct Disturbed {
    pub agent: usize,
    /// dbar_{i,0}, dbar_{i,1}, ...; empty when polynomials are off.
    pub polynomial: Vec<Vec<f64>>,
    /// w_i, one program per component; empty when residuals are off or none was given.
    pub residual: Vec<Compiled>,
}

/// Every disturbed agent, sorted by agent.
#[derive(Clone, Debug, Default)]
pub(super) struct Disturbances {
    list: Vec<Disturbed>,
}

impl Disturbances {
    /// Compiles the spec's disturbances; `residual` and `polynomial` say which parts apply.
    pub(super) fn new(spec: &[Disturbance], residual: bool, polynomial: bool) -> Disturbances {
        let mut list: Vec<Disturbed> = spec
            .iter()
            .map(|d| Disturbed {
                agent: d.agent,
                polynomial: if polynomial {
                    d.polynomial.clone()
                } else {
                    Vec::new()
                },
                residual: if residual {
                    d.residual.iter().map(|w| w.compile()).collect()
                } else {
                    Vec::new()
                },
            })
            .collect();
        list.sort_by_key(|d| d.agent);
        Disturbances { list }
    }

    /// The agents renamed by `position` (the list kept sorted by agent).
    pub(super) fn renumber(&mut self, position: impl Fn(usize) -> usize) {
        for d in &mut self.list {
            d.agent = position(d.agent);
        }
        self.list.sort_by_key(|d| d.agent);
    }

    /// Every disturbed agent.
    pub(super) fn iter(&self) -> impl Iterator<Item = &Disturbed> {
        self.list.iter()
    }

    /// The disturbance of agent i, if any.
    pub(super) fn get(&self, i: usize) -> Option<&Disturbed> {
        self.list
            .binary_search_by_key(&i, |d| d.agent)
            .ok()
            .map(|k| &self.list[k])
    }
}

impl Disturbed {
    /// Component c of w_i(t) (0 without a residual).
    #[inline]
    pub(super) fn residual(&self, c: usize, t: f64) -> f64 {
        self.residual.get(c).map_or(0.0, |w| w.eval(0.0, t))
    }

    /// Component c of sum_m dbar_{i,m} t^m, by Horner's rule.
    #[inline]
    pub(super) fn polynomial(&self, c: usize, t: f64) -> f64 {
        self.polynomial
            .iter()
            .rev()
            .fold(0.0, |acc, dbar| acc * t + dbar[c])
    }

    /// Component c of the `order`-th derivative of sum_m dbar_{i,m} t^m, by Horner's rule on
    /// the coefficients m!/(m - order)! dbar_{i,m}.
    pub(super) fn polynomial_derivative(&self, c: usize, order: usize, t: f64) -> f64 {
        self.polynomial
            .iter()
            .enumerate()
            .skip(order)
            .rev()
            .fold(0.0, |acc, (m, dbar)| {
                let falling: f64 = ((m - order + 1)..=m).map(|v| v as f64).product();
                acc * t + falling * dbar[c]
            })
    }

    /// Component c of d_i(t).
    #[inline]
    pub(super) fn value(&self, c: usize, t: f64) -> f64 {
        self.residual(c, t) + self.polynomial(c, t)
    }
}
