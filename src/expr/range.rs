//! Tight enclosures of a function's range over a box, by branch and bound.
//!
//! [`tight_range`] encloses {f(p) : p in D} for a box D whose sides may be infinite, for any
//! function that can be enclosed on sub-boxes ([`BoxFunction`]; every [`super::Expr`] is
//! one, its box indexed by [`super::Var::slot`]). The sup is found by best-first subdivision: the box with the largest upper bound
//! is bisected until that bound is within the tolerance of the incumbent, the largest lower
//! bound of f at a single point (a point evaluation, itself enclosed as an interval); the inf
//! likewise with lower bounds. The answer [lo, hi] therefore satisfies
//! true_inf - tol <= lo <= true_inf and true_sup <= hi <= true_sup + tol, with
//! tol = max(abs, rel * |bound|) ([`Tolerance`]).
//!
//! An infinite side is subdivided in the coordinate u of x = u / (1 - |u|) (u in [-1, 1]), so
//! finitely many boxes cover R and the outermost are half-lines [M, inf] whose M grows as
//! they are split. Expressions enclose such boxes (and every box far from 0) with the
//! order-keeping evaluation of [`super::tail`], which keeps cancellations such as
//! (1 + |x|) - x finite; a function whose enclosure of a tail does not shrink cannot be
//! made tight there.
//!
//! When the budget of boxes is spent (or a box can no longer be split) before the tolerance
//! is met, the answer is the enclosure reached so far: still rigorous (every point of D lies
//! in a box whose enclosure was counted), only possibly loose, and marked so
//! ([`Range::tight`]). A box on which f cannot be enclosed (it may be undefined there) is
//! split like the others; if it cannot be split further or the budget runs out while one is
//! left, the answer is an error: the range is not known.

use super::eval::EvalError;
use crate::interval::{add_down, add_up, div_down, div_up, sub_down, sub_up, Interval};
use std::cmp::Ordering;
use std::collections::{BinaryHeap, VecDeque};

/// An enclosure of f over a box.
#[derive(Clone, Copy, Debug)]
pub struct Encl {
    /// Holds f(p) for every p in the box.
    pub value: Interval,
    /// +1 when f is proven to grow to +inf inside the box, -1 to -inf, 0 otherwise.
    pub diverges: i8,
}

/// A function that can be enclosed on boxes: one interval per variable, endpoints possibly
/// infinite.
pub trait BoxFunction {
    /// Encloses f over the box; an error when f may be undefined somewhere in it.
    fn enclose(&self, b: &[Interval]) -> Result<Encl, EvalError>;

    /// Whether f is undefined at the point (evidence for an error message, not a proof of
    /// anything the certifier uses). The default knows nothing.
    fn undefined_at(&self, _p: &[f64]) -> bool {
        false
    }
}

/// When to stop subdividing.
#[derive(Clone, Copy, Debug)]
pub struct Tolerance {
    /// Absolute gap allowed between a computed bound and the true inf / sup.
    pub abs: f64,
    /// Relative gap allowed (to the bound's magnitude).
    pub rel: f64,
    /// Largest number of box enclosures per end (inf and sup).
    pub budget: usize,
}

impl Default for Tolerance {
    /// 1e-12 absolute or 1e-10 relative, 50,000 boxes per end.
    fn default() -> Tolerance {
        Tolerance {
            abs: 1e-12,
            rel: 1e-10,
            budget: 50_000,
        }
    }
}

/// An enclosure of a range.
#[derive(Clone, Copy, Debug)]
pub struct Range {
    /// Holds {f(p) : p in D}.
    pub enclosure: Interval,
    /// Whether each end (inf, sup) met the tolerance (or was proven infinite); false when
    /// the budget ran out first: that end is rigorous but possibly loose.
    pub tight: (bool, bool),
    /// Boxes enclosed, both ends together.
    pub boxes: usize,
}

/// Why a range could not be enclosed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RangeError {
    /// The function is undefined at a point of the domain.
    #[error("{message} (at {})", show_point(at))]
    Undefined { at: Vec<f64>, message: String },
    /// Some boxes could not be enclosed within the budget.
    #[error(
        "{message} somewhere near {} (not resolved within {boxes} boxes)",
        show_point(at)
    )]
    Undecided {
        at: Vec<f64>,
        message: String,
        boxes: usize,
    },
}

fn show_point(p: &[f64]) -> String {
    let parts: Vec<String> = p.iter().map(|v| format!("{v}")).collect();
    parts.join(", ")
}

/// One side of the box D, in the coordinate that is subdivided.
#[derive(Clone, Copy, Debug)]
struct Side {
    /// The side of D.
    domain: Interval,
    /// Subdivided in u with x = u / (1 - |u|) (the side is unbounded).
    compact: bool,
    /// The side in the subdivided coordinate.
    u: Interval,
}

impl Side {
    fn new(domain: Interval) -> Side {
        if domain.is_finite() {
            return Side {
                domain,
                compact: false,
                u: domain,
            };
        }
        let (lo, hi) = (to_u(domain.lo(), false), to_u(domain.hi(), true));
        Side {
            domain,
            compact: true,
            u: Interval::new(lo, hi),
        }
    }

    /// The part of D covered by [u_lo, u_hi], or `None` when it holds no point of D.
    fn covered(&self, u: Interval) -> Option<Interval> {
        if !self.compact {
            return Some(u);
        }
        let lo = from_u(u.lo(), false).max(self.domain.lo());
        let hi = from_u(u.hi(), true).min(self.domain.hi());
        Interval::try_new(lo, hi)
    }

    /// A point of the x-interval near the image of the u-midpoint.
    fn point(&self, u: Interval, x: Interval) -> f64 {
        let m = u.mid();
        let p = if self.compact { m / (1.0 - m.abs()) } else { m };
        if p.is_finite() {
            p.clamp(x.lo(), x.hi())
        } else {
            x.mid()
        }
    }
}

/// A bound of u = x / (1 + |x|) in [-1, 1]: an upper bound when `up`, else a lower one.
fn to_u(x: f64, up: bool) -> f64 {
    if x.is_infinite() {
        return x.signum();
    }
    if x < 0.0 {
        return -to_u(-x, !up);
    }
    let u = if up {
        div_up(x, add_down(1.0, x))
    } else {
        div_down(x, add_up(1.0, x))
    };
    u.clamp(-1.0, 1.0)
}

/// A bound of x = u / (1 - |u|) for u in [-1, 1] (+-inf at +-1).
fn from_u(u: f64, up: bool) -> f64 {
    if u < 0.0 {
        return -from_u(-u, !up);
    }
    let d = if up { sub_down(1.0, u) } else { sub_up(1.0, u) };
    if d <= 0.0 {
        return if up { f64::INFINITY } else { f64::MAX };
    }
    if up {
        div_up(u, d)
    } else {
        div_down(u, d)
    }
}

/// A box in subdivision coordinates.
#[derive(Clone, Debug)]
struct UBox {
    u: Vec<Interval>,
}

/// The domain D as sides, and the conversions of boxes.
struct Boxes<'a> {
    sides: &'a [Side],
}

impl Boxes<'_> {
    fn to_x(&self, b: &UBox) -> Option<Vec<Interval>> {
        self.sides
            .iter()
            .zip(&b.u)
            .map(|(s, u)| s.covered(*u))
            .collect()
    }

    fn point(&self, b: &UBox, x: &[Interval]) -> Vec<f64> {
        self.sides
            .iter()
            .zip(&b.u)
            .zip(x)
            .map(|((s, u), x)| s.point(*u, *x))
            .collect()
    }

    /// The two halves along the side widest relative to its start; `None` when no side
    /// can be split.
    fn split(&self, b: &UBox) -> Option<(UBox, UBox)> {
        let mut best: Option<(usize, f64)> = None;
        for (i, (s, u)) in self.sides.iter().zip(&b.u).enumerate() {
            let m = u.mid();
            if !(u.lo() < m && m < u.hi()) {
                continue;
            }
            let rel = (u.hi() - u.lo()) / (s.u.hi() - s.u.lo());
            if best.is_none_or(|(_, r)| rel > r) {
                best = Some((i, rel));
            }
        }
        let (i, _) = best?;
        let m = b.u[i].mid();
        let (mut l, mut r) = (b.clone(), b.clone());
        l.u[i] = Interval::new(b.u[i].lo(), m);
        r.u[i] = Interval::new(m, b.u[i].hi());
        Some((l, r))
    }
}

/// A box in the queue of one end, ordered by its key (largest first), ties by insertion.
struct Entry {
    key: f64,
    seq: usize,
    b: UBox,
    /// The enclosure failed: the message.
    error: Option<String>,
}

impl PartialEq for Entry {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    fn cmp(&self, o: &Self) -> Ordering {
        self.key
            .total_cmp(&o.key)
            .then_with(|| o.seq.cmp(&self.seq))
    }
}

/// The result of one end: the bound of s * f's sup, whether tight, boxes used.
struct End {
    bound: f64,
    tight: bool,
    boxes: usize,
}

/// A tight enclosure of {f(p) : p in domain} (see the module documentation).
pub fn tight_range(
    f: &impl BoxFunction,
    domain: &[Interval],
    tol: Tolerance,
) -> Result<Range, RangeError> {
    let sides: Vec<Side> = domain.iter().map(|&d| Side::new(d)).collect();
    let boxes = Boxes { sides: &sides };
    let hi = sup(f, &boxes, tol, 1.0)?;
    let lo = sup(f, &boxes, tol, -1.0)?;
    // Both ends are bounds over a nonempty domain, so lo <= hi; an empty domain (no box
    // holds a point of it) has no range and gets the whole line.
    let enclosure = Interval::try_new(-lo.bound, hi.bound).unwrap_or(Interval::ENTIRE);
    Ok(Range {
        enclosure,
        tight: (lo.tight, hi.tight),
        boxes: lo.boxes + hi.boxes,
    })
}

/// Encloses s * f on a box (s = +-1): its upper bound and whether it diverges upwards.
fn upper(f: &impl BoxFunction, x: &[Interval], s: f64) -> Result<(f64, f64, bool), EvalError> {
    let e = f.enclose(x)?;
    let (lo, hi) = if s > 0.0 {
        (e.value.lo(), e.value.hi())
    } else {
        (-e.value.hi(), -e.value.lo())
    };
    let diverges = f64::from(e.diverges) * s > 0.0;
    Ok((lo, hi, diverges))
}

/// The sup of s * f over the domain, to the tolerance.
fn sup(f: &impl BoxFunction, boxes: &Boxes<'_>, tol: Tolerance, s: f64) -> Result<End, RangeError> {
    let mut heap = BinaryHeap::new();
    let mut incumbent = f64::NEG_INFINITY;
    let mut used = 0usize;
    let mut seq = 0usize;
    let root = UBox {
        u: boxes.sides.iter().map(|s| s.u).collect(),
    };
    // Boxes to enclose, each with its parent's bound (which holds on the child too).
    let mut pending = vec![(root, f64::INFINITY)];
    loop {
        for (b, parent) in pending.drain(..) {
            let Some(x) = boxes.to_x(&b) else { continue };
            used += 1;
            let entry = match upper(f, &x, s) {
                Ok((_, _, true)) => {
                    return Ok(End {
                        bound: f64::INFINITY,
                        tight: true,
                        boxes: used,
                    })
                }
                Ok((lo, hi, false)) => {
                    // sup >= every value in the box.
                    incumbent = incumbent.max(lo);
                    Entry {
                        key: hi.min(parent),
                        seq,
                        b,
                        error: None,
                    }
                }
                Err(e) => Entry {
                    key: f64::INFINITY,
                    seq,
                    b,
                    error: Some(e.message),
                },
            };
            seq += 1;
            let p = boxes.point(&entry.b, &x);
            let px: Vec<Interval> = p.iter().map(|&v| Interval::point(v)).collect();
            if let Ok((lo, _, _)) = upper(f, &px, s) {
                incumbent = incumbent.max(lo);
            }
            heap.push(entry);
        }
        let Some(top) = heap.pop() else {
            // Every box lies outside D: D is empty (cannot happen for a valid box).
            return Ok(End {
                bound: f64::NEG_INFINITY,
                tight: true,
                boxes: used,
            });
        };
        let gap_ok = top.error.is_none() && {
            // The smaller magnitude: an infinite incumbent or bound never passes.
            let scale = top.key.abs().min(incumbent.abs());
            top.key <= incumbent || sub_up(top.key, incumbent) <= tol.abs.max(tol.rel * scale)
        };
        if gap_ok {
            return Ok(End {
                bound: top.key,
                tight: true,
                boxes: used,
            });
        }
        let halves = if used >= tol.budget {
            None
        } else {
            boxes.split(&top.b)
        };
        match halves {
            Some((l, r)) => pending.extend([(l, top.key), (r, top.key)]),
            None => {
                if let Some(message) = top.error {
                    let at = boxes
                        .to_x(&top.b)
                        .map(|x| boxes.point(&top.b, &x))
                        .unwrap_or_default();
                    return Err(RangeError::Undecided {
                        at,
                        message,
                        boxes: used,
                    });
                }
                return Ok(End {
                    bound: top.key,
                    tight: false,
                    boxes: used,
                });
            }
        }
    }
}

/// Proves f defined (enclosable) on every box of a subdivision of the domain, or finds a
/// point where it is undefined, within `budget` boxes.
pub fn prove_defined(
    f: &impl BoxFunction,
    domain: &[Interval],
    budget: usize,
) -> Result<(), RangeError> {
    let sides: Vec<Side> = domain.iter().map(|&d| Side::new(d)).collect();
    let boxes = Boxes { sides: &sides };
    let mut queue = VecDeque::from([UBox {
        u: sides.iter().map(|s| s.u).collect(),
    }]);
    let mut used = 0usize;
    while let Some(b) = queue.pop_front() {
        let Some(x) = boxes.to_x(&b) else { continue };
        used += 1;
        let Err(e) = f.enclose(&x) else { continue };
        let p = boxes.point(&b, &x);
        let px: Vec<Interval> = p.iter().map(|&v| Interval::point(v)).collect();
        if let Err(pe) = f.enclose(&px) {
            if f.undefined_at(&p) {
                return Err(RangeError::Undefined {
                    at: p,
                    message: pe.message,
                });
            }
        }
        match (used < budget).then(|| boxes.split(&b)).flatten() {
            Some((l, r)) => queue.extend([l, r]),
            None => {
                return Err(RangeError::Undecided {
                    at: p,
                    message: e.message,
                    boxes: used,
                })
            }
        }
    }
    Ok(())
}
