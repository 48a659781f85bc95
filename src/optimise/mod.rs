//! Derivative-free maximisation over small boxes of transform parameters, shared by the
//! certifier's transform search and the design: a grid enumeration ([`Grid`]) to find
//! starting points and Nelder-Mead ([`NelderMead`]) to refine them; and on an interval, the
//! simulation's peak of a deviation within a step, Brent's method ([`maximise_on`]).
//!
//! As in argmin, the solver only knows how to take one step ([`NelderMead::step`]); one
//! executor ([`maximise`]) owns the loop, the budget and the stopping rule, and says why it
//! stopped ([`Termination`]).

mod grid;
mod line;
mod nelder_mead;

pub use grid::{best_first, Grid};
pub use line::maximise_on;
pub use nelder_mead::{Contraction, NelderMead, Simplex, XTolerance};

use std::cmp::Ordering;

/// An objective value: totally ordered (larger is better), with a numeric level for the
/// value-spread stopping rule.
pub trait Value: Copy {
    /// How `self` compares with `other`; `Greater` is better.
    fn compare(&self, other: &Self) -> Ordering;
    /// The value as a number (for [`NelderMead::f_tolerance`]).
    fn level(&self) -> f64;
}

impl Value for f64 {
    fn compare(&self, other: &f64) -> Ordering {
        self.total_cmp(other)
    }
    fn level(&self) -> f64 {
        *self
    }
}

/// How much work a run may do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Budget {
    /// At most this many steps.
    Iterations(usize),
    /// No new step once this many objective evaluations were made (a step may pass it).
    Evaluations(usize),
}

/// Why a run stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Termination {
    /// The solver's tolerance was met.
    Converged,
    /// The budget ran out first.
    BudgetExhausted,
}

/// The best point of a run.
#[derive(Clone, Debug)]
pub struct Outcome<V> {
    pub x: Vec<f64>,
    pub value: V,
    pub evaluations: usize,
    pub termination: Termination,
}

/// Maximise `f` from `x0` with `solver` within `budget`.
pub fn maximise<V: Value>(
    solver: &NelderMead,
    f: &dyn Fn(&[f64]) -> V,
    x0: &[f64],
    budget: Budget,
) -> Outcome<V> {
    let mut simplex = solver.start(f, x0);
    let mut iterations = 0;
    let termination = loop {
        let spent = match budget {
            Budget::Iterations(n) => iterations >= n,
            Budget::Evaluations(n) => simplex.evaluations >= n,
        };
        if spent {
            break Termination::BudgetExhausted;
        }
        simplex.sort();
        if solver.converged(&simplex) {
            break Termination::Converged;
        }
        solver.step(f, &mut simplex);
        iterations += 1;
    };
    simplex.sort();
    let evaluations = simplex.evaluations;
    let (x, value) = simplex.into_best();
    Outcome {
        x,
        value,
        evaluations,
        termination,
    }
}

#[cfg(test)]
mod tests;
