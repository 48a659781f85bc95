//! Global search for the transform parameters alpha in [-B, B]^q.
//!
//! 1. a coarse grid, evaluated in parallel with fast floating-point bounds;
//! 2. Nelder-Mead refinement from the best few grid points;
//! 3. branch and bound with rigorous interval bounds over boxes of alphas, which either
//!    proves that no box can beat the incumbent by more than a tolerance (the reported
//!    optimality gap) or finds a better point and refines it. Because the bounds are
//!    rigorous, a certifying transform is found whenever one exists with a margin above the
//!    tolerance, and when none is found the search has proven that no transform in the box
//!    certifies.
//!
//! Every step is deterministic: the parallel grid keeps its order and ties break by index.

use super::centred;
use super::evaluate::{evaluate_with, positive, Evaluation, Mode, Problem};
use super::rate::{lambda_approx, lambda_lower, lambda_upper};
use crate::interval::{div_down, max_nan, Interval};
use crate::optimise::{self, Budget, Contraction, Grid, NelderMead, XTolerance};
use crate::spec::Objective;
use rayon::prelude::*;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// How an objective value compares: certifying transforms above all others, then by value
/// (for non-certifying ones the value is the margin, so the search climbs towards
/// feasibility first).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Score {
    pub feasible: bool,
    /// The objective to maximise: margin, -gamma or lambda_hat; for infeasible, the margin.
    pub value: f64,
}

impl Score {
    pub const WORST: Score = Score {
        feasible: false,
        value: f64::NEG_INFINITY,
    };

    fn cmp(&self, o: &Score) -> Ordering {
        self.feasible
            .cmp(&o.feasible)
            .then(self.value.total_cmp(&o.value))
    }

    /// Whether `self` (an upper bound over a box) may beat `incumbent` by more than `tol`.
    /// While no certifying transform is known only feasibility matters: a box whose bound
    /// says no transform in it certifies is done with, however close its margin.
    fn may_beat(&self, incumbent: &Score, tol: f64) -> bool {
        match (self.feasible, incumbent.feasible) {
            (true, false) => true,
            (false, _) => false,
            (true, true) => self.value > incumbent.value + tol,
        }
    }
}

/// The score of an evaluation: a point estimate (Approx/Upper mode) or, from a Lower-mode
/// evaluation of a box, an upper bound of the score over the box.
pub fn score(ev: &Evaluation, objective: Objective, tau: f64) -> Score {
    let margin = ev.margin();
    if margin.is_nan() || margin <= 0.0 {
        return Score {
            feasible: false,
            value: if margin.is_nan() {
                f64::NEG_INFINITY
            } else {
                margin
            },
        };
    }
    let upper = ev.mode == Mode::Lower;
    let value = match objective {
        Objective::Margin => margin,
        Objective::Gain => {
            if upper {
                -div_down(ev.kappa, margin)
            } else {
                -ev.kappa / margin
            }
        }
        Objective::Rate => {
            let (sb, su) = (ev.sigma_bar(), ev.sigma_under());
            if upper {
                lambda_upper(sb, su, tau).unwrap_or(0.0)
            } else {
                lambda_approx(sb, su, tau).unwrap_or(0.0)
            }
        }
    };
    Score {
        feasible: true,
        value,
    }
}

/// A rigorous lower bound of the score at one transform, from its rigorous (`Mode::Upper`)
/// evaluation: what the proven optimality gap is measured from. `None` when that evaluation
/// does not prove the transform certifies.
pub fn score_lower(ev: &Evaluation, objective: Objective, tau: f64) -> Option<f64> {
    debug_assert!(
        ev.mode == Mode::Upper,
        "score_lower needs rigorous upper bounds"
    );
    let margin = ev.margin();
    if !positive(margin) {
        return None;
    }
    match objective {
        Objective::Margin => Some(margin),
        Objective::Gain => Some(-crate::interval::div_up(ev.kappa, margin)),
        Objective::Rate => lambda_lower(ev.sigma_bar(), ev.sigma_under(), tau),
    }
}

/// Knobs of the search (defaults are what `certify` uses).
#[derive(Clone, Debug)]
pub struct SearchSettings {
    /// B: alphas lie in [-B, B]^q.
    pub transform_box: f64,
    pub objective: Objective,
    /// Relative optimality tolerance proven by the branch and bound.
    pub rel_tol: f64,
    /// Most boxes the branch and bound may bound before it stops with the gap it has.
    pub max_boxes: usize,
    /// Nelder-Mead runs from the best grid points that are not neighbours of a better one.
    pub local_starts: usize,
    /// Nelder-Mead steps per layer of each of those runs (half as many when a box's
    /// midpoint beats the incumbent during the branch and bound).
    pub iterations_per_layer: usize,
    /// The branch and bound starts from cells^q equal boxes.
    pub root_cells: usize,
}

impl SearchSettings {
    pub fn new(objective: Objective) -> SearchSettings {
        SearchSettings {
            transform_box: crate::spec::DEFAULT_TRANSFORM_BOX,
            objective,
            rel_tol: 1e-6,
            max_boxes: 20_000,
            local_starts: 6,
            iterations_per_layer: 400,
            root_cells: 4,
        }
    }
}

/// What the search found and how it knows.
#[derive(Clone, Debug)]
pub struct SearchOutcome {
    pub alpha: Vec<f64>,
    pub score: Score,
    pub grid_points: usize,
    pub local_starts: usize,
    pub boxes: usize,
    /// A rigorous upper bound of the score of every certifying transform in the box: the sup
    /// of the box upper bounds over the boxes not proven uncertifiable. `None` when no box
    /// bound admits a certifying transform (or q = 0: there is nothing to search). The
    /// optimality gap is this minus a rigorous lower bound of the chosen transform's score
    /// ([`score_lower`]), computed by the caller from its rigorous evaluation.
    pub upper: Option<f64>,
    /// Every box was pruned: the gap is proven, or (nothing certifying) it is proven that no
    /// transform in the box certifies.
    pub complete: bool,
}

fn point_score(p: &Problem, a: &[f64], objective: Objective) -> Score {
    let iv: Vec<Interval> = a.iter().map(|&x| Interval::point(x)).collect();
    match evaluate_with(p, &iv, Mode::Approx, objective == Objective::Gain) {
        Ok(ev) => score(&ev, objective, p.tau_max),
        Err(_) => Score::WORST,
    }
}

/// An upper bound of the score over the box: the plain interval bound, tightened by the
/// centred form where it applies (second order near a smooth optimum).
fn box_upper(p: &Problem, b: &[Interval], objective: Objective) -> Score {
    let naive = match evaluate_with(p, b, Mode::Lower, objective == Objective::Gain) {
        Ok(ev) => score(&ev, objective, p.tau_max),
        Err(_) => Score {
            feasible: true,
            value: f64::INFINITY,
        },
    };
    if !naive.feasible {
        return naive;
    }
    match centred::upper(p, b, objective) {
        Some((margin, _)) if margin <= 0.0 => Score {
            feasible: false,
            value: margin,
        },
        Some((_, value)) => Score {
            feasible: true,
            value: naive.value.min(value),
        },
        None => naive,
    }
}

/// Grid points per axis for q layers: about 200-3,400 points in all.
fn grid_size(q: usize) -> usize {
    match q {
        1 => 201,
        2 => 41,
        3 => 15,
        4 => 9,
        _ => 5,
    }
}

impl crate::optimise::Value for Score {
    fn compare(&self, other: &Score) -> Ordering {
        self.cmp(other)
    }
    fn level(&self) -> f64 {
        self.value
    }
}

/// Nelder-Mead on the score, clamped to the box, from `start` with initial step `step`.
fn nelder_mead(
    p: &Problem,
    start: &[f64],
    step: f64,
    s: &SearchSettings,
    iterations: usize,
) -> (Vec<f64>, Score) {
    let solver = NelderMead {
        step,
        half_width: Some(s.transform_box),
        x_tolerance: XTolerance::Relative(1e-11),
        f_tolerance: None,
        contraction: Contraction::OutsideOrInside,
    };
    let f = |v: &[f64]| point_score(p, v, s.objective);
    let out = optimise::maximise(&solver, &f, start, Budget::Iterations(iterations));
    (out.x, out.value)
}

struct Node {
    upper: Score,
    lo: Vec<f64>,
    hi: Vec<f64>,
    seq: usize,
}
impl PartialEq for Node {
    fn eq(&self, o: &Node) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Node {}
impl PartialOrd for Node {
    fn partial_cmp(&self, o: &Node) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Node {
    fn cmp(&self, o: &Node) -> Ordering {
        self.upper.cmp(&o.upper).then(o.seq.cmp(&self.seq))
    }
}

fn as_box(lo: &[f64], hi: &[f64]) -> Vec<Interval> {
    lo.iter()
        .zip(hi)
        .map(|(&a, &b)| Interval::new(a, b))
        .collect()
}

/// Search alpha in [-B, B]^q for the best score.
pub fn search(p: &Problem, s: &SearchSettings) -> SearchOutcome {
    let q = p.gains.layers();
    if q == 0 {
        return SearchOutcome {
            alpha: vec![],
            score: point_score(p, &[], s.objective),
            grid_points: 1,
            local_starts: 0,
            boxes: 0,
            upper: None,
            complete: true,
        };
    }
    let b = s.transform_box;
    let grid = Grid::new(grid_size(q), q, b);
    let step = grid.spacing();
    let total = grid.len();
    let coords = |i: usize| grid.point(i);
    let scores = grid.evaluate(|a| point_score(p, a, s.objective));
    let order = optimise::best_first(&scores);
    // Start Nelder-Mead from the best grid points that are not neighbours of a better start.
    let mut starts: Vec<Vec<f64>> = Vec::new();
    for &i in &order {
        let c = coords(i);
        let near = starts
            .iter()
            .any(|st| st.iter().zip(&c).all(|(a, b)| (a - b).abs() <= 1.5 * step));
        if !near {
            starts.push(c);
        }
        if starts.len() == s.local_starts {
            break;
        }
    }
    let refined: Vec<(Vec<f64>, Score)> = starts
        .par_iter()
        .map(|st| nelder_mead(p, st, 0.5 * step, s, s.iterations_per_layer * q))
        .collect();
    let mut best = refined
        .iter()
        .cloned()
        .reduce(|a, b| {
            if b.1.cmp(&a.1) == Ordering::Greater {
                b
            } else {
                a
            }
        })
        .expect("internal: at least one start");

    // Branch and bound over boxes of alphas.
    let tol = |inc: &Score| (s.rel_tol * inc.value.abs()).max(1e-12);
    let mut heap = BinaryHeap::new();
    let mut seq = 0usize;
    let cells = s.root_cells;
    let cw = 2.0 * b / cells as f64;
    for i in 0..cells.pow(q as u32) {
        let mut idx = i;
        let lo: Vec<f64> = (0..q)
            .map(|_| {
                let k = idx % cells;
                idx /= cells;
                -b + cw * k as f64
            })
            .collect();
        let hi: Vec<f64> = lo.iter().map(|x| (x + cw).min(b)).collect();
        let upper = box_upper(p, &as_box(&lo, &hi), s.objective);
        heap.push(Node { upper, lo, hi, seq });
        seq += 1;
    }
    let mut boxes = heap.len();
    let mut complete = true;
    // The largest upper bound among pruned boxes that might hold certifying transforms:
    // what the proven gap is measured from.
    let mut pruned_max = f64::NEG_INFINITY;
    while let Some(node) = heap.pop() {
        if !node.upper.may_beat(&best.1, tol(&best.1)) {
            heap.push(node);
            break;
        }
        if boxes >= s.max_boxes {
            complete = false;
            heap.push(node);
            break;
        }
        let mid: Vec<f64> = node
            .lo
            .iter()
            .zip(&node.hi)
            .map(|(a, b)| 0.5 * (a + b))
            .collect();
        let ms = point_score(p, &mid, s.objective);
        if ms.cmp(&best.1) == Ordering::Greater {
            let w = node
                .lo
                .iter()
                .zip(&node.hi)
                .map(|(a, b)| b - a)
                .fold(0.0, max_nan);
            let r = nelder_mead(p, &mid, 0.25 * w, s, s.iterations_per_layer / 2 * q);
            best = if r.1.cmp(&ms) == Ordering::Greater {
                r
            } else {
                (mid.clone(), ms)
            };
        }
        let k = (0..q)
            .max_by(|&i, &j| {
                (node.hi[i] - node.lo[i])
                    .total_cmp(&(node.hi[j] - node.lo[j]))
                    .then(j.cmp(&i))
            })
            .expect("internal: q >= 1");
        let split = 0.5 * (node.lo[k] + node.hi[k]);
        for half in 0..2 {
            let (mut lo, mut hi) = (node.lo.clone(), node.hi.clone());
            if half == 0 {
                hi[k] = split;
            } else {
                lo[k] = split;
            }
            let upper = box_upper(p, &as_box(&lo, &hi), s.objective);
            boxes += 1;
            if upper.may_beat(&best.1, tol(&best.1)) {
                heap.push(Node { upper, lo, hi, seq });
                seq += 1;
            } else if upper.feasible {
                pruned_max = max_nan(pruned_max, upper.value);
            }
        }
    }
    // Every box is either still open or pruned: its bound caps every certifying transform in
    // it. With no certifying incumbent boxes are pruned only when proven uncertifiable, so
    // `upper` is then `None` exactly when `complete` proved that nothing certifies.
    let upper = heap
        .iter()
        .filter(|n| n.upper.feasible)
        .map(|n| n.upper.value)
        .fold(pruned_max, max_nan);
    let upper = (upper > f64::NEG_INFINITY || upper.is_nan()).then_some(upper);
    SearchOutcome {
        alpha: best.0,
        score: best.1,
        grid_points: total,
        local_starts: starts.len(),
        boxes,
        upper,
        complete,
    }
}
