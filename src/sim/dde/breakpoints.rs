//! Where derivative discontinuities sit: propagated from t0 along the delays.

use super::DdeSystem;

/// Levels of propagated discontinuities tracked: at level k the jump is in y^(k), and past
/// the order 5 of the method it no longer affects the error.
pub const LEVELS: usize = 6;

/// Most breakpoints kept (the earliest ones): with many delays the number of level-6
/// combinations grows as C(m + 6, 6), and steps landing on all of them would be slivers.
pub const MAX_BREAKPOINTS: usize = 2000;

/// The breakpoints in (t0, t_end), ascending, distinct (points closer than a few ulps of the
/// time scale merged), at most [`MAX_BREAKPOINTS`] of them.
///
/// For constant delays tau_1..tau_m they are t0 + sum_k j_k tau_k with integers j_k >= 0 and
/// 1 <= sum_k j_k <= 6 (for one delay, t0 + j tau). For time-varying delays they are the
/// levels of the tree xi -> xi' with xi' - tau_k(xi') = xi for some k, from xi_0 = t0, up to
/// 6 levels (for one delay, the chain xi_{j+1} - tau(xi_{j+1}) = xi_j).
pub fn breakpoints<S: DdeSystem + ?Sized>(sys: &S, t0: f64, t_end: f64) -> Vec<f64> {
    let mut taus = vec![0.0; sys.delay_count()];
    let merge = super::settings::time_resolution(t0, t_end);
    if sys.constant_delay() {
        sys.delays(t0, &mut taus);
        let mut positive: Vec<f64> = taus
            .into_iter()
            .filter(|tau| *tau > 0.0 && tau.is_finite())
            .collect();
        positive.sort_by(f64::total_cmp);
        positive.dedup();
        let mut out = Vec::new();
        let mut limit = t_end;
        let mut sums = Sums {
            taus: &positive,
            t0,
            merge,
            out: &mut out,
            limit: &mut limit,
        };
        sums.extend(0, 0.0, LEVELS);
        tidy(&mut out, merge);
        return out;
    }
    let tau_max = sys.max_delay();
    let mut out = Vec::new();
    if tau_max.is_nan() || tau_max <= 0.0 {
        return out;
    }
    let mut level = vec![t0];
    for _ in 0..LEVELS {
        let mut next = Vec::with_capacity(level.len() * taus.len());
        for &xi in &level {
            for k in 0..taus.len() {
                if let Some(bp) = next_breakpoint(sys, k, &mut taus, xi, tau_max, t_end) {
                    if bp < t_end {
                        next.push(bp);
                    }
                }
            }
        }
        tidy(&mut next, merge);
        if next.is_empty() {
            break;
        }
        out.extend_from_slice(&next);
        if out.len() >= MAX_BREAKPOINTS {
            break;
        }
        level = next;
    }
    tidy(&mut out, merge);
    out
}

/// Sorts, merges points within `merge` of each other (keeping the earliest) and keeps the
/// first [`MAX_BREAKPOINTS`].
fn tidy(points: &mut Vec<f64>, merge: f64) {
    points.sort_by(f64::total_cmp);
    points.dedup_by(|later, kept| *later - *kept <= merge);
    points.truncate(MAX_BREAKPOINTS);
}

/// The enumeration of t0 + sum_k j_k tau_k below `limit`.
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
    /// Adds the sums offset + sum_{k >= first} j_k tau_k with 1 <= sum_k j_k <= levels: each
    /// combination once, as the sequence of its delays with j_k > 0, ascending in k. The
    /// offset is accumulated as sum_k (j_k tau_k), so one delay gives exactly t0 + j tau.
    fn extend(&mut self, first: usize, offset: f64, levels: usize) {
        for (k, &tau) in self.taus.iter().enumerate().skip(first) {
            if self.t0 + (offset + tau) >= *self.limit {
                // The delays are ascending: the later ones pass the limit too.
                break;
            }
            for j in 1..=levels {
                let shifted = offset + j as f64 * tau;
                let t = self.t0 + shifted;
                if t >= *self.limit {
                    break;
                }
                self.push(t);
                self.extend(k + 1, shifted, levels - j);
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
/// discontinuity does not move) or the bracket starts past t_end. `taus` is scratch space
/// for the `delay_count()` delays.
fn next_breakpoint<S: DdeSystem + ?Sized>(
    sys: &S,
    k: usize,
    taus: &mut [f64],
    xi: f64,
    tau_max: f64,
    t_end: f64,
) -> Option<f64> {
    sys.delays(xi, taus);
    let tau_xi = taus[k];
    let mut g = |t: f64| {
        sys.delays(t, taus);
        t - taus[k] - xi
    };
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
