//! The exact breakpoints of few delays: every sum t0 + sum_k j_k tau_k, every node of the tree
//! of time-varying delays, merged only within the time resolution.

use super::{admit, cluster, Span, LEVELS, MAX_BREAKPOINTS};
use crate::sim::dde::DdeSystem;

/// The points t0 + sum_k j_k tau_k, 1 <= sum_k j_k <= 6, of the distinct positive delays
/// `taus` (ascending) below t_end, by levels (module docs).
pub fn constant(taus: &[f64], t0: f64, t_end: f64, merge: f64) -> Vec<f64> {
    let mut levels = Vec::with_capacity(LEVELS);
    for order in 1..=LEVELS {
        let mut out = Vec::new();
        let mut limit = t_end;
        let mut sums = Sums {
            taus,
            t0,
            merge,
            out: &mut out,
            limit: &mut limit,
        };
        sums.extend(0, 0.0, order);
        tidy(&mut out, merge);
        levels.push(out);
    }
    by_levels(levels.into_iter().map(Ok), merge)
}

/// The tree xi -> xi' with xi' - tau_k(xi') = xi from xi_0 = t0, level by level (module
/// docs), for time-varying delays.
pub fn varying<S: DdeSystem + ?Sized>(sys: &S, t0: f64, t_end: f64, merge: f64) -> Vec<f64> {
    let tau_max = sys.max_delay();
    let mut scratch = vec![0.0; sys.delay_count()];
    let mut parents = vec![t0];
    let levels = (0..LEVELS).map(|_| {
        let mut next = Vec::with_capacity(parents.len() * scratch.len());
        for &xi in &parents {
            for k in 0..scratch.len() {
                if let Some(bp) = next_breakpoint(sys, k, &mut scratch, xi, tau_max, t_end) {
                    if bp < t_end {
                        next.push(bp);
                    }
                }
            }
        }
        tidy(&mut next, merge);
        if next.is_empty() {
            return Err(());
        }
        parents.clone_from(&next);
        Ok(next)
    });
    by_levels(levels, merge)
}

/// The levels' points (each ascending, distinct) admitted lower levels first, generated
/// lazily (an `Err` ends them): when all fit, the points of every level, merged within
/// `merge` into the earliest; else the levels that fit and the earliest of the next.
fn by_levels(levels: impl Iterator<Item = Result<Vec<f64>, ()>>, merge: f64) -> Vec<f64> {
    let mut all = Vec::new();
    let mut kept = Vec::new();
    for level in levels {
        let Ok(level) = level else { break };
        all.extend_from_slice(&level);
        let spans: Vec<Span> = level.iter().map(|&t| Span { rep: t, end: t }).collect();
        if !admit(&mut kept, &spans, merge, MAX_BREAKPOINTS) {
            return kept;
        }
        if kept.len() >= MAX_BREAKPOINTS {
            break;
        }
    }
    tidy(&mut all, merge);
    all
}

/// Sorts, merges points within `merge` of each other (keeping the earliest) and keeps the
/// first [`MAX_BREAKPOINTS`].
fn tidy(points: &mut Vec<f64>, merge: f64) {
    let mut spans: Vec<Span> = points.iter().map(|&t| Span { rep: t, end: t }).collect();
    cluster(&mut spans, merge);
    points.clear();
    points.extend(spans.iter().take(MAX_BREAKPOINTS).map(|s| s.rep));
}

/// The enumeration of t0 + sum_k j_k tau_k of one order below `limit`.
struct Sums<'a> {
    /// The distinct positive delays, ascending.
    taus: &'a [f64],
    t0: f64,
    merge: f64,
    out: &'a mut Vec<f64>,
    /// Exclusive bound on the points: t_end, lowered to the largest kept point once more
    /// than [`MAX_BREAKPOINTS`] have been found.
    limit: &'a mut f64,
}

impl Sums<'_> {
    /// Adds the sums offset + sum_{k >= first} j_k tau_k with sum_k j_k = order: each
    /// combination once, as the sequence of its delays with j_k > 0, ascending in k. The
    /// offset is accumulated as sum_k (j_k tau_k), so one delay gives exactly t0 + j tau.
    fn extend(&mut self, first: usize, offset: f64, order: usize) {
        for (k, &tau) in self.taus.iter().enumerate().skip(first) {
            // The rest of the order spent on delays >= tau: nothing later is smaller (the
            // margin keeps a sum that rounds below the bound).
            if self.t0 + (offset + order as f64 * tau) >= *self.limit + self.merge {
                break;
            }
            for j in 1..=order {
                let shifted = offset + j as f64 * tau;
                let t = self.t0 + shifted;
                if t >= *self.limit {
                    break;
                }
                if j == order {
                    self.push(t);
                } else {
                    self.extend(k + 1, shifted, order - j);
                }
            }
        }
    }

    /// Keeps t; past 4 [`MAX_BREAKPOINTS`] points, keeps the earliest ones and lowers the
    /// limit to the last of them, which bounds both memory and the enumeration.
    fn push(&mut self, t: f64) {
        self.out.push(t);
        if self.out.len() >= 4 * MAX_BREAKPOINTS {
            tidy(self.out, self.merge);
            if self.out.len() >= MAX_BREAKPOINTS {
                *self.limit = self.out[MAX_BREAKPOINTS - 1];
                // The point at the limit stays; the enumeration only adds points below it.
            }
        }
    }
}

/// The first t > xi with t - tau_k(t) >= xi (the crossing of g(t) = t - tau_k(t) - xi,
/// which is <= 0 at t = xi and >= 0 at xi + tau_max): a scan in steps of tau_max / 64
/// brackets it, bisection narrows it to a few ulps. `None` when tau_k(xi) = 0 (the
/// discontinuity does not move) or the bracket starts past t_end. `scratch` is scratch space
/// for the `delay_count()` delays.
pub fn next_breakpoint<S: DdeSystem + ?Sized>(
    sys: &S,
    k: usize,
    scratch: &mut [f64],
    xi: f64,
    tau_max: f64,
    t_end: f64,
) -> Option<f64> {
    let tau_xi = sys.delay(k, xi, scratch);
    let mut g = |t: f64| t - sys.delay(k, t, scratch) - xi;
    if tau_xi.is_nan() || tau_xi <= 0.0 {
        return None;
    }
    let dt = tau_max / 64.0;
    let mut lo = xi;
    let mut hi = xi + dt;
    let mut scans = 0;
    while g(hi) < 0.0 {
        lo = hi;
        hi += dt;
        scans += 1;
        if lo > t_end || scans > 1024 {
            return None;
        }
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if g(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(hi)
}
