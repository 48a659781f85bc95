//! Expressions as [`BoxFunction`]s: plain and tail enclosures, the mean value form, and the
//! tight ranges of an expression over a box of its environment.

use super::eval::EvalError;
use super::range::{prove_defined, tight_range, BoxFunction, Encl, Range, RangeError, Tolerance};
use super::tail::Tail;
use super::{Expr, Var};
use crate::interval::{div_down, div_up, Interval};

/// Node evaluations allowed per end of a range search; the box budget shrinks for large
/// expressions so that a long one cannot stall validation.
const WORK_PER_END: usize = 20_000_000;

/// The smallest box budget any expression gets.
const MIN_BUDGET: usize = 500;

impl Expr {
    /// The environment slots of the variables the expression mentions, ascending; an
    /// unbound parameter has none.
    fn slots(&self) -> Vec<usize> {
        let mut slots = Vec::new();
        self.root.visit_vars(&mut |v| slots.extend(v.slot()));
        slots.sort_unstable();
        slots.dedup();
        slots
    }

    /// The plain enclosure over the box `b` (indexed by slot), intersected with the
    /// order-keeping evaluation of `super::tail` for each variable among `slots` that stays
    /// away from 0 (|v| >= 1) there.
    fn enclose_far(&self, b: &[Interval], slots: &[usize]) -> Result<Encl, EvalError> {
        let plain = self.eval_interval_env(b);
        let far = |slot: usize| -> Option<(Var, Interval)> {
            let i = *b.get(slot)?;
            let var = Var::of_slot(slot)?;
            (i.mig() >= 1.0 && !i.contains(0.0)).then_some((var, i))
        };
        // Each variable far from 0 gets its own order-keeping evaluation (the others
        // enclosed plainly); all successful enclosures are intersected.
        let tails = slots.iter().filter_map(|&s| far(s)).map(|(var, i)| {
            let (sign, near, far_end) = if i.lo() > 0.0 {
                (1.0, i.lo(), i.hi())
            } else {
                (-1.0, -i.hi(), -i.lo())
            };
            let w_lo = if far_end.is_infinite() {
                0.0
            } else {
                div_down(1.0, far_end)
            };
            let w = Interval::new(w_lo, div_up(1.0, near));
            Tail {
                var,
                sign,
                w,
                env: b,
            }
            .enclose(&self.root)
        });
        let mut out: Result<Encl, EvalError> = plain.map(|value| Encl { value, diverges: 0 });
        for tail in tails.flatten() {
            out = Ok(match out {
                Ok(o) => Encl {
                    value: o
                        .value
                        .intersect(tail.value)
                        .unwrap_or(o.value.hull(tail.value)),
                    diverges: if o.diverges != 0 {
                        o.diverges
                    } else {
                        tail.diverges
                    },
                },
                Err(_) => Encl {
                    value: tail.value,
                    diverges: tail.diverges,
                },
            });
        }
        out
    }
}

impl BoxFunction for Expr {
    /// The box is the environment, indexed by [`Var::slot`] ((x, t) for an expression in x
    /// and t). Plain interval evaluation, intersected with the order-keeping evaluation of
    /// `super::tail` on a variable that stays away from 0 (|v| >= 1).
    fn enclose(&self, b: &[Interval]) -> Result<Encl, EvalError> {
        self.enclose_far(b, &self.slots())
    }

    /// The f64 value at the point is NaN or infinite (as 1/0 is).
    fn undefined_at(&self, p: &[f64]) -> bool {
        !self.eval_env(p).is_finite()
    }
}

/// An expression with its partial derivatives: on a finite box the plain (and tail)
/// enclosure is intersected with the mean value form
/// f(c) + sum_v f_v(box) (v - c_v), c the centre, whose overestimation shrinks with the
/// square of the width near a smooth extremum (plain evaluation: linearly), so the search
/// does not split a cluster of boxes around it. f_v is the generalised derivative where f
/// is only Lipschitz (Clarke's mean value theorem); where it cannot be enclosed the plain
/// enclosure stands alone.
struct Centered<'a> {
    e: &'a Expr,
    /// The slots of the variables of `e`.
    slots: Vec<usize>,
    /// (slot, d e / d var) for each variable of `e` that is differentiated.
    grads: Vec<(usize, Expr)>,
}

impl<'a> Centered<'a> {
    /// `e` with the partial derivative along each of its variables in `slots`.
    fn new(e: &'a Expr, slots: impl IntoIterator<Item = usize>) -> Centered<'a> {
        let grads = slots
            .into_iter()
            .filter_map(|s| Some((s, e.derivative(Var::of_slot(s)?))))
            .collect();
        Centered {
            e,
            slots: e.slots(),
            grads,
        }
    }

    /// Nodes evaluated per box (the expression and its gradient).
    fn work(&self) -> usize {
        self.e.root.size() + self.grads.iter().map(|(_, g)| g.root.size()).sum::<usize>()
    }
}

impl BoxFunction for Centered<'_> {
    fn enclose(&self, b: &[Interval]) -> Result<Encl, EvalError> {
        let base = self.e.enclose_far(b, &self.slots)?;
        if !b.iter().all(|i| i.is_finite()) || b.iter().all(|i| i.is_point()) {
            return Ok(base);
        }
        let c: Vec<Interval> = b.iter().map(|i| Interval::point(i.mid())).collect();
        let mean_value = || -> Result<Interval, EvalError> {
            let mut acc = self.e.eval_interval_env(&c)?;
            for (i, g) in &self.grads {
                let gi = g.eval_interval_env(b)?;
                acc += gi * (b[*i] - c[*i]);
            }
            Ok(acc)
        };
        Ok(match mean_value() {
            Ok(mv) => Encl {
                value: base.value.intersect(mv).unwrap_or(base.value),
                diverges: base.diverges,
            },
            Err(_) => base,
        })
    }

    fn undefined_at(&self, p: &[f64]) -> bool {
        self.e.undefined_at(p)
    }
}

/// The point of `side` nearest to 0, standing for a side the expression does not read.
fn nearest_zero(side: Interval) -> Interval {
    Interval::point(0.0_f64.clamp(side.lo(), side.hi()))
}

impl Expr {
    /// A tight enclosure of the expression over x in `x`, t in `t` ([`tight_range`]), with
    /// the mean value form on finite boxes. The budget shrinks for very large expressions
    /// (at most about 2e7 node evaluations per end), so a long one cannot stall validation.
    pub fn tight_range(
        &self,
        x: Interval,
        t: Interval,
        tol: Tolerance,
    ) -> Result<Range, RangeError> {
        let used = [0, 1]
            .into_iter()
            .filter(|&s| Var::of_slot(s).is_some_and(|v| self.depends_on(v)));
        let centered = Centered::new(self, used);
        let size = self.root.size();
        let tol = Tolerance {
            budget: tol.budget.min((WORK_PER_END / size.max(1)).max(MIN_BUDGET)),
            ..tol
        };
        tight_range(&centered, &[x, t], tol)
    }

    /// A tight enclosure of the expression over the box whose side for a variable `v` is
    /// `domain[v.slot()]` (sides possibly infinite), as [`Expr::tight_range`]: the mean value
    /// form with the partial derivative along every variable used, and the order-keeping
    /// evaluation on boxes far from 0.
    ///
    /// A side the expression does not read is fixed at its point nearest 0 (the value is the
    /// same at all of them), so only the variables used are subdivided. The box budget
    /// `tol.budget` grows with the number d of subdivided sides (times max(1, d - 1): 2 sides
    /// keep it) and shrinks for large expressions (at most about 2e7 node evaluations of the
    /// expression and its gradient per end, and never below 500 boxes).
    ///
    /// An unbound parameter or a variable without a side in `domain` is
    /// [`RangeError::Undefined`] (at the point of `domain` nearest 0), found before any
    /// subdivision.
    pub fn tight_range_env(
        &self,
        domain: &[Interval],
        tol: Tolerance,
    ) -> Result<Range, RangeError> {
        let slots = self.slots();
        let box_: Vec<Interval> = domain
            .iter()
            .enumerate()
            .map(|(s, &side)| {
                if slots.binary_search(&s).is_ok() {
                    side
                } else {
                    nearest_zero(side)
                }
            })
            .collect();
        self.check_env(&box_)?;
        let centered = Centered::new(self, slots.iter().copied());
        let split = box_.iter().filter(|i| !i.is_point()).count();
        let tol = Tolerance {
            budget: tol
                .budget
                .saturating_mul(split.saturating_sub(1).max(1))
                .min((WORK_PER_END / centered.work().max(1)).max(MIN_BUDGET)),
            ..tol
        };
        tight_range(&centered, &box_, tol)
    }

    /// An error when a variable of the expression has no side in `domain` or a parameter is
    /// not bound (no subdivision can help).
    fn check_env(&self, domain: &[Interval]) -> Result<(), RangeError> {
        let mut missing: Option<Var> = None;
        self.root.visit_vars(&mut |v| {
            let absent = v.slot().is_none_or(|s| s >= domain.len());
            if absent && missing.is_none() {
                missing = Some(v);
            }
        });
        let Some(v) = missing else { return Ok(()) };
        let message = super::eval::var_enclosure(v, domain)
            .err()
            .map(|e| e.message)
            .unwrap_or_default();
        Err(RangeError::Undefined {
            at: domain.iter().map(|&i| nearest_zero(i).lo()).collect(),
            message,
        })
    }

    /// Proves the expression defined for every x in `x`, t in `t` (`prove_defined`).
    pub fn prove_defined(&self, x: Interval, t: Interval, budget: usize) -> Result<(), RangeError> {
        prove_defined(self, &[x, t], budget)
    }

    /// Proves the expression defined on every point of the box `domain` (indexed by
    /// [`Var::slot`]) within `budget` boxes, as [`Expr::prove_defined`]; an unbound parameter
    /// or a variable without a side is [`RangeError::Undefined`].
    pub fn prove_defined_env(&self, domain: &[Interval], budget: usize) -> Result<(), RangeError> {
        self.check_env(domain)?;
        prove_defined(self, domain, budget)
    }
}
