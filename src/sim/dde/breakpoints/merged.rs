//! The breakpoints of many delays: each level clustered at its radius R_l, built from the
//! clusters of the level below within a bounded amount of work (module docs).

use super::exact::next_breakpoint;
use super::{admit, cluster, Resolution, Span, LEVELS, MAX_BREAKPOINTS, WORK};
use crate::sim::dde::DdeSystem;

/// Constant delays `taus` (distinct, positive, ascending): level l + 1 is the sums of the
/// clusters of level l and those of the delays.
pub fn constant(taus: &[f64], t0: f64, t_end: f64, res: &Resolution) -> Vec<f64> {
    let Some(&tau_lo) = taus.first() else {
        return Vec::new();
    };
    let mut edges: Vec<Span> = taus
        .iter()
        .map(|&tau| Span { rep: tau, end: tau })
        .collect();
    cluster(&mut edges, res.radius[0]);
    let level_1: Vec<Span> = edges
        .iter()
        .map(|e| Span {
            rep: t0 + e.rep,
            end: t0 + e.end,
        })
        .filter(|s| s.rep < t_end)
        .collect();
    let children = |parents: &mut Vec<Span>, coarse: f64, out: &mut Vec<Span>| {
        cluster(parents, coarse);
        let mut sides = edges.clone();
        cluster(&mut sides, coarse);
        for p in parents.iter() {
            if out.len() + sides.len() > WORK {
                return p.rep;
            }
            for e in &sides {
                let rep = p.rep + e.rep;
                if rep >= t_end {
                    break;
                }
                out.push(Span {
                    rep,
                    end: p.end + e.end,
                });
            }
        }
        f64::INFINITY
    };
    by_levels(level_1, tau_lo, res, children)
}

/// Time-varying delays: level l + 1 is the roots xi' - tau_k(xi') = xi from both ends of
/// every cluster of level l along every delay.
pub fn varying<S: DdeSystem + ?Sized>(sys: &S, t0: f64, t_end: f64, res: &Resolution) -> Vec<f64> {
    let tau_max = sys.max_delay();
    let mut scratch = vec![0.0; sys.delay_count()];
    let m = scratch.len();
    let mut roots = |parents: &[Span], out: &mut Vec<Span>, work: usize| {
        for p in parents {
            if out.len() + m > work {
                return p.rep;
            }
            for k in 0..m {
                let Some(rep) = next_breakpoint(sys, k, &mut scratch, p.rep, tau_max, t_end) else {
                    continue;
                };
                if rep >= t_end {
                    continue;
                }
                let end = if p.end > p.rep {
                    next_breakpoint(sys, k, &mut scratch, p.end, tau_max, t_end).unwrap_or(rep)
                } else {
                    rep
                };
                out.push(Span {
                    rep,
                    end: end.max(rep),
                });
            }
        }
        f64::INFINITY
    };
    // Level 1, from t0 along every delay, is never cut.
    let mut level_1 = Vec::with_capacity(m);
    roots(&[Span { rep: t0, end: t0 }], &mut level_1, usize::MAX);
    cluster(&mut level_1, res.radius[0]);
    let children = |parents: &mut Vec<Span>, coarse: f64, out: &mut Vec<Span>| {
        cluster(parents, coarse);
        roots(parents, out, WORK)
    };
    by_levels(level_1, 0.0, res, children)
}

/// Admits level 1 (clustered at R_1) and then each next level, built by `children` from the
/// clusters of the one below coarsened to R_(l+1) / 4: `children(parents, coarse, out)`
/// pushes the candidate spans and returns the earliest parent it did not expand (infinity
/// when it expanded all). Every child lies at least `tau_lo` after its parent, so a level is
/// complete below (the first parent not expanded, or where the level below is complete) +
/// `tau_lo`, and only that part is kept.
fn by_levels(
    level_1: Vec<Span>,
    tau_lo: f64,
    res: &Resolution,
    mut children: impl FnMut(&mut Vec<Span>, f64, &mut Vec<Span>) -> f64,
) -> Vec<f64> {
    let mut kept = Vec::new();
    let mut level = level_1;
    let mut complete = f64::INFINITY;
    for l in 0..LEVELS {
        if level.is_empty()
            || !admit(&mut kept, &level, res.radius[l], MAX_BREAKPOINTS)
            || kept.len() >= MAX_BREAKPOINTS
            || l + 1 == LEVELS
        {
            break;
        }
        let mut next = Vec::new();
        let cut = children(&mut level, res.radius[l + 1] / 4.0, &mut next);
        complete = complete.min(cut) + tau_lo;
        next.retain(|s| s.rep < complete);
        cluster(&mut next, res.radius[l + 1]);
        level = next;
    }
    kept
}
