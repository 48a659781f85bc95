//! Where derivative discontinuities sit: propagated from t0 along the delays, and which of
//! them the steps land on.
//!
//! A level-l point is t0 + sum_k j_k tau_k with sum_k j_k = l (constant delays), or the l-th
//! generation of the tree xi -> xi' with xi' - tau_k(xi') = xi (time-varying delays). With a
//! jump of y_D^(q0) at t0 (q0 = 0 when phi(t0-) != phi(t0), else q0 = 1: y' jumps), a
//! level-l point carries a jump J of y^(p), p = l + q0.
//!
//! # The rule
//! 1. **Levels first.** Points are admitted level by level, lower levels first (a jump of a
//!    lower derivative costs more when stepped across), until [`MAX_BREAKPOINTS`] are kept;
//!    the level that does not fit keeps its earliest points. Levels 1..=6: past level 6 the
//!    jump is in y^(7), beyond the method's order.
//! 2. **Exact with few delays.** When the points of levels 1 and 2 fit the budget,
//!    D (D + 3) / 2 <= [`MAX_BREAKPOINTS`] for D distinct delays, every point is exact (only
//!    points within the time resolution are merged, into the earliest): landing on them costs
//!    at most the budget in steps, and the budget truncates only levels >= 3 (while every
//!    level fits, the points are those of all levels, merged across levels into the earliest).
//! 3. **Merged with many delays.** Otherwise the points of level l closer than the radius
//!    R_l are merged into the earliest of each cluster (every point of a cluster lies within
//!    R_l after its first), and a cluster is dropped when a point already kept lies within R_l
//!    of all its points; the argument for R_l follows.
//! 4. **Crossing instead of landing, on request.** A system whose delays each carry a small
//!    jump ([`DdeSystem::cross_breakpoints`]) has its steps, in the merged regime, shortened
//!    only to the last breakpoint within their reach, crossing the ones before it: the steps
//!    are those the controller picks, each ending on a breakpoint. Not the default: a crossed
//!    kink of f at a fraction theta of the step shows in the error estimate at 1/5 to 1/50 of
//!    the error it makes (over most theta). Measured: on the ring of the `dde_reads` bench
//!    (2,000 link delays, rtol 1e-6), landing on each of the 2,000 level-1 points took 2,111
//!    steps, crossing them 115, with the same error against a run at rtol 1e-10 (3.4e-10);
//!    on u_c' = -a_c u_c(t - tau_c) with 150 delays and a_c tau_c up to 1.2 (rtol 1e-8),
//!    landing gives the method-of-steps solution to 6e-15, crossing to 9e-7.
//!
//! # The merge radius
//! Landing at r when the discontinuity is at q = r + d, d small against the step h: the
//! solution differs from the smooth continuation of its right-hand piece by at most
//! |J| d^p / p! on [r, q], and f by |J| d^(p-1) / (p-1)!; the first stage of the step sits at
//! r with weight b_1 = 35/384, so the step's local error is b_1 h |J| d^(p-1) / (p-1)! (the
//! quadrature of the kink, checked in the tests below against |J| d^p / p! for the exact
//! integral). The embedded estimate weights that stage by e_1 = 71/57600, 74 times less, so
//! the controller does not see this error: the radius must make it small a priori.
//!
//! The delay is the time scale of the delayed coupling: a loop whose delayed gain times the
//! delay is large oscillates or diverges (y' = -a y(t - tau) is stable for a tau < pi/2), so
//! the jumps of one level add up to at most |J| <= |y| / tau_max^p, and the steps near them
//! are at most tau_max. A cluster of width d then costs at most
//! b_1 |y| (d / tau_max)^(p-1) / (p-1)!, at most b_1 rtol |y| (under a tenth of the
//! tolerance) for
//!
//! ```text
//! d <= R_l = tau_max ((p - 1)! rtol)^(1/(p-1)),   p = l + q0 >= 2,
//! ```
//!
//! and R_l is the time resolution for p = 1 (a jump of y' is never merged: its cost does not
//! shrink with d). With tau_max = 0.3, rtol = 1e-6, q0 = 1: R_1 = 3e-7, R_2 = 4.2e-4,
//! R_3 = 5.5e-3, R_4 = 0.021, R_5 = 0.049, R_6 = 0.090.
//!
//! # Cost
//! Level 1 is the D delays, sorted: O(D log D) (time-varying: D root searches). Level l + 1
//! is built from the clusters of level l, first coarsened to R_(l+1) / 4: for constant delays
//! their sums with the clusters of level 1, coarsened the same way, about
//! 16 l (tau_max / R_(l+1))^2 candidates whatever D; for time-varying delays the roots from
//! both ends of each coarsened cluster along every delay. At most [`WORK`] candidates are
//! formed per level (a level cut there is complete up to where it stopped, and kept only that
//! far), so generation costs O(D log D + LEVELS WORK log WORK) time and O(D + WORK) memory
//! for any D, constant or time-varying delays (measured, `dde_reads` bench, median of the
//! setup with two evaluations of f: 0.18 ms for 2,000 constant delays, 1.0 ms for 10^4).

mod exact;
mod merged;

use super::DdeSystem;

/// Levels of propagated discontinuities tracked: at level l the jump is in y^(l + q0), and past
/// the order 5 of the method it no longer affects the error.
pub const LEVELS: usize = 6;

/// Most breakpoints kept: steps landing on more of them would be slivers.
pub const MAX_BREAKPOINTS: usize = 2000;

/// Most candidates (merged regime) formed per level.
pub const WORK: usize = 64 * MAX_BREAKPOINTS;

/// How finely breakpoints are told apart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resolution {
    /// The time resolution: points closer than this are one point.
    pub merge: f64,
    /// The merge radii R_1..R_6 of the merged regime (module docs).
    pub radius: [f64; LEVELS],
}

impl Resolution {
    /// The radii for the largest delay `tau_max`, the relative tolerance `rtol`, and whether
    /// y_D itself jumps at t0 (q0 = 0) or only its derivative (q0 = 1).
    pub fn new(tau_max: f64, rtol: f64, merge: f64, jump_at_t0: bool) -> Self {
        let q0 = if jump_at_t0 { 0 } else { 1 };
        let radius = std::array::from_fn(|i| {
            let p = i + 1 + q0;
            if p < 2 {
                return merge;
            }
            let factorial: f64 = (1..p).map(|k| k as f64).product();
            let r = tau_max * (factorial * rtol).powf(1.0 / (p - 1) as f64);
            if r.is_finite() {
                r.max(merge)
            } else {
                merge
            }
        });
        Resolution { merge, radius }
    }
}

/// A cluster of breakpoints: its earliest point `rep` (the one landed on) and its latest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    pub rep: f64,
    pub end: f64,
}

/// The breakpoints of a system: where they are, and whether they are those of many delays.
pub struct Breakpoints {
    /// In (t0, t_end), ascending, at most [`MAX_BREAKPOINTS`].
    pub points: Vec<f64>,
    /// Whether the delays are many (merged regime): a system may then let its steps cross
    /// breakpoints (module docs).
    pub many: bool,
}

/// The breakpoints in (t0, t_end) by the rule of the module docs.
pub fn breakpoints<S: DdeSystem + ?Sized>(
    sys: &S,
    t0: f64,
    t_end: f64,
    res: &Resolution,
) -> Breakpoints {
    let (points, many) = points(sys, t0, t_end, res);
    Breakpoints { points, many }
}

fn points<S: DdeSystem + ?Sized>(
    sys: &S,
    t0: f64,
    t_end: f64,
    res: &Resolution,
) -> (Vec<f64>, bool) {
    let mut taus = vec![0.0; sys.delay_count()];
    if sys.constant_delay() {
        sys.delays(t0, &mut taus);
        let mut positive: Vec<f64> = taus
            .into_iter()
            .filter(|tau| *tau > 0.0 && tau.is_finite())
            .collect();
        positive.sort_by(f64::total_cmp);
        positive.dedup();
        return if few(positive.len()) {
            (exact::constant(&positive, t0, t_end, res.merge), false)
        } else {
            (merged::constant(&positive, t0, t_end, res), true)
        };
    }
    let tau_max = sys.max_delay();
    if tau_max.is_nan() || tau_max <= 0.0 {
        return (Vec::new(), false);
    }
    if few(taus.len()) {
        (exact::varying(sys, t0, t_end, res.merge), false)
    } else {
        (merged::varying(sys, t0, t_end, res), true)
    }
}

/// Whether D distinct delays are few: their level-1 and level-2 points fit the budget.
fn few(delays: usize) -> bool {
    delays.saturating_mul(delays.saturating_add(3)) / 2 <= MAX_BREAKPOINTS
}

/// Sorts the spans by their earliest point and merges, into the earliest of each run, every
/// span lying within `radius` after it (a span wider than `radius` stays alone).
pub fn cluster(spans: &mut Vec<Span>, radius: f64) {
    spans.sort_by(|a, b| a.rep.total_cmp(&b.rep));
    let mut kept = 0;
    for i in 0..spans.len() {
        if i > 0 && spans[i].end - spans[kept].rep <= radius {
            spans[kept].end = spans[kept].end.max(spans[i].end);
        } else {
            if i > 0 {
                kept += 1;
            }
            spans[kept] = spans[i];
        }
    }
    spans.truncate(if spans.is_empty() { 0 } else { kept + 1 });
}

/// Level-priority admission: `kept` (ascending) takes the spans of one more level whose
/// points are not all within `radius` of a point already kept, at most up to `budget` points
/// (the earliest ones when they do not all fit). Returns whether the level fitted.
pub fn admit(kept: &mut Vec<f64>, level: &[Span], radius: f64, budget: usize) -> bool {
    let covered = |s: &Span| {
        // A kept point k covers the span when every point of it is within radius: k in
        // [end - radius, rep + radius].
        let i = kept.partition_point(|&k| k < s.end - radius);
        kept.get(i).is_some_and(|&k| k <= s.rep + radius)
    };
    let new: Vec<f64> = level
        .iter()
        .filter(|s| !covered(s))
        .map(|s| s.rep)
        .collect();
    let room = budget.saturating_sub(kept.len());
    let fits = new.len() <= room;
    kept.extend_from_slice(&new[..new.len().min(room)]);
    kept.sort_by(f64::total_cmp);
    fits
}

#[cfg(test)]
mod tests {
    use super::super::tableau::{A, C};
    use super::*;

    #[test]
    fn landing_short_of_a_kink_costs_b1_h_jump_d_to_the_p_minus_1() {
        // One step of y' = g(t) over [0, 1] where g = (d - t)_+^(p-1) / (p-1)!: y jumps by
        // d^p / p! less than the smooth continuation, a jump of y^(p) of size 1 at d. The
        // quadrature error is b_1 d^(p-1) / (p-1)! up to O(d^p): the first stage dominates.
        let b = A[6];
        for p in 2..=4 {
            let fact = |n: usize| (1..=n).map(|k| k as f64).product::<f64>();
            for d in [1e-2, 1e-3, 1e-4] {
                let g = |t: f64| {
                    if t < d {
                        (d - t).powi(p as i32 - 1) / fact(p - 1)
                    } else {
                        0.0
                    }
                };
                let exact = d.powi(p as i32) / fact(p);
                let quad: f64 = b.iter().zip(C).map(|(b, c)| b * g(c)).sum();
                let predicted = b[0] * d.powi(p as i32 - 1) / fact(p - 1);
                let error = (quad - exact).abs();
                assert!(
                    (error - predicted).abs() <= 1.1 * exact,
                    "p {p}, d {d}: error {error:e}, predicted {predicted:e}"
                );
            }
        }
    }

    #[test]
    fn radii_grow_with_the_level_and_leave_room_for_the_sums() {
        // The radius of level l + 1 holds a cluster of level l plus one of level 1, so a
        // candidate sum is never wider than the radius it is merged at.
        for rtol in [1e-14, 1e-10, 1e-6, 1e-3, 1e-2] {
            for jump in [false, true] {
                let r = Resolution::new(0.3, rtol, 1e-15, jump).radius;
                for l in 1..LEVELS {
                    assert!(r[l] >= r[l - 1] + r[0], "rtol {rtol}, jump {jump}: {r:?}");
                }
            }
        }
        let r = Resolution::new(0.3, 1e-6, 1e-15, false).radius;
        assert!((r[0] - 3e-7).abs() < 1e-12 && (r[1] - 0.3 * 2e-6f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn clusters_keep_their_earliest_point_and_reach() {
        let mut spans: Vec<Span> = [0.3, 0.0, 0.05, 0.1, 0.16, 0.11]
            .iter()
            .map(|&t| Span { rep: t, end: t })
            .collect();
        cluster(&mut spans, 0.1);
        let want = [(0.0, 0.1), (0.11, 0.16), (0.3, 0.3)];
        assert_eq!(spans.len(), 3);
        for (s, (rep, end)) in spans.iter().zip(want) {
            assert_eq!((s.rep, s.end), (rep, end));
        }
    }
}
