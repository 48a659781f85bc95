//! The convex design program at one transform, solved with good_lp (microlp):
//!
//! ```text
//! maximise   objective(x)                 (coupling: sum c_k; margin: -(u + w))
//! subject to C2_row(x) <= u  for every class and slope vertex
//!            C3(x)     <= w,   u + w <= -min_margin,   lo <= x <= hi
//! ```
//!
//! For p = 1 and inf, mu_p and the norms are maxima of affine functions, so the program is
//! an LP, written out exactly with one auxiliary variable per absolute value. For p = 2,
//! mu_2 (a largest eigenvalue) and |.|_2 are smooth convex functions whose supporting
//! hyperplanes come from the top eigenvector v of the symmetric part (v^T dP v) and from
//! y / |y|: Kelley's cutting planes add those at each LP solution until every row holds
//! within `TOL` of the LP's u and w. The LP optimum is an upper bound of the true optimum
//! (an outer approximation), and the point it returns violates the true constraints by at
//! most `TOL`, which the caller removes by backing off before the rigorous re-check.

use super::model::{Affine, Model};
use crate::spec::Norm;
use good_lp::{microlp, variable, Expression, ProblemVariables, Solution, SolverModel, Variable};

/// Rows must hold within this of u and w (absolute, in units of the margin) for p = 2.
pub const TOL: f64 = 1e-9;
/// The looser tolerance of the transform search (the winner is solved again at `TOL`).
pub const SEARCH_TOL: f64 = 1e-7;
/// At most this many cutting-plane rounds.
pub const MAX_ROUNDS: usize = 400;
/// The epigraph variables u, w live in [-BIG, BIG].
const BIG: f64 = 1e4;

/// What is maximised at a fixed transform.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Goal {
    /// sum of the delayed gains: `coupling_vars` lists their variable indices.
    Coupling,
    /// sigma_bar - sigma_under = -(u + w).
    Margin,
}

/// What to solve at one transform.
#[derive(Clone, Copy, Debug)]
pub struct Request<'a> {
    pub goal: Goal,
    /// The variable indices of the free delayed gains (the coupling objective's terms).
    pub coupling_vars: &'a [usize],
    /// Every free gain lies in [lo, hi].
    pub bounds: (f64, f64),
    /// sigma_bar - sigma_under >= min_margin.
    pub min_margin: f64,
    /// Cutting-plane tolerance (p = 2).
    pub tol: f64,
}

/// The solution at one transform.
#[derive(Clone, Debug)]
pub struct Solved {
    pub x: Vec<f64>,
    /// The goal at x: sum of the free delayed gains (coupling) or -(max C2 + C3) (margin),
    /// in floating point.
    pub value: f64,
}

/// A cut `constant + coef . x <= target`, target u (C2) or w (C3).
#[derive(Clone, Debug)]
struct Cut {
    aff: Affine,
    on_w: bool,
}

fn expr(a: &Affine, xs: &[Variable]) -> Expression {
    let mut e = Expression::from(a.constant);
    for (c, v) in a.coef.iter().zip(xs) {
        if *c != 0.0 {
            e += *c * *v;
        }
    }
    e
}

/// Solve the program; `None` when it is infeasible (no gains in the bounds reach the
/// margin at this transform) or the solver fails.
pub fn solve(model: &Model, req: &Request<'_>, pool: &mut Vec<Vec<f64>>) -> Option<Solved> {
    match model.norm {
        Norm::Two => kelley(model, req, pool),
        p => exact_lp(model, p, req),
    }
}

struct Base {
    vars: ProblemVariables,
    xs: Vec<Variable>,
    u: Variable,
    w: Variable,
}

fn base(model: &Model, bounds: (f64, f64)) -> Base {
    let mut vars = ProblemVariables::new();
    let xs: Vec<Variable> = (0..model.nvars)
        .map(|_| vars.add(variable().min(bounds.0).max(bounds.1)))
        .collect();
    let u = vars.add(variable().min(-BIG).max(BIG));
    let w = vars.add(variable().min(0.0).max(BIG));
    Base { vars, xs, u, w }
}

fn objective(goal: Goal, coupling_vars: &[usize], b: &Base) -> Expression {
    match goal {
        Goal::Coupling => coupling_vars
            .iter()
            .fold(Expression::from(0.0), |e, &j| e + b.xs[j]),
        Goal::Margin => Expression::from(0.0) - b.u - b.w,
    }
}

fn finish(model: &Model, goal: Goal, coupling_vars: &[usize], x: Vec<f64>) -> Solved {
    let value = match goal {
        Goal::Coupling => coupling_vars.iter().map(|&j| x[j]).sum(),
        Goal::Margin => {
            let (c2, c3) = model.evaluate(&x);
            -(c2 + c3)
        }
    };
    Solved { x, value }
}

fn kelley(model: &Model, req: &Request<'_>, pool: &mut Vec<Vec<f64>>) -> Option<Solved> {
    let Request {
        goal,
        coupling_vars,
        bounds,
        min_margin,
        tol,
    } = *req;
    let mut cuts: Vec<Cut> = Vec::new();
    // lambda_max(S(x)) >= v^T S(x) v and |y(x)|_2 >= g^T y(x) hold for every unit v, g and
    // every x, and both sides are affine in x: start from a fixed set of directions plus
    // those that were active at earlier transforms (`pool`), so few rounds remain.
    let m = model
        .c2
        .first()
        .map_or(model.c3_vector.len(), |r| r.matrix.len());
    let mut dirs = directions(m);
    dirs.extend(pool.iter().filter(|d| d.len() == m).cloned());
    for d in &dirs {
        for row in &model.c2 {
            cuts.push(Cut {
                aff: model.c2_direction_cut(row, d),
                on_w: false,
            });
        }
        cuts.push(Cut {
            aff: model.c3_direction_cut(d),
            on_w: true,
        });
    }
    // One LP, re-optimised by dual simplex from its last basis after each new cut
    // (microlp's incremental interface: good_lp rebuilds the model on every solve, which
    // cost 30 times as much here).
    let mut lp = microlp::Problem::new(microlp::OptimizationDirection::Maximize);
    let obj_x = |j: usize| match goal {
        Goal::Coupling if coupling_vars.contains(&j) => 1.0,
        _ => 0.0,
    };
    let xs: Vec<microlp::Variable> = (0..model.nvars)
        .map(|j| lp.add_var(obj_x(j), bounds))
        .collect();
    let epi = if goal == Goal::Margin { -1.0 } else { 0.0 };
    let u = lp.add_var(epi, (-BIG, BIG));
    let w = lp.add_var(epi, (0.0, BIG));
    lp.add_constraint([(u, 1.0), (w, 1.0)], microlp::ComparisonOp::Le, -min_margin);
    let row = |c: &Cut| -> (Vec<(microlp::Variable, f64)>, f64) {
        let mut e: Vec<(microlp::Variable, f64)> = xs
            .iter()
            .zip(&c.aff.coef)
            .filter(|(_, a)| **a != 0.0)
            .map(|(v, a)| (*v, *a))
            .collect();
        e.push((if c.on_w { w } else { u }, -1.0));
        (e, -c.aff.constant)
    };
    for c in &cuts {
        let (e, rhs) = row(c);
        lp.add_constraint(e, microlp::ComparisonOp::Le, rhs);
    }
    let mut sol = lp.solve().ok()?.into_solution().ok()?;
    for _ in 0..MAX_ROUNDS {
        let x: Vec<f64> = xs.iter().map(|v| sol.var_value(*v)).collect();
        let (uv, wv) = (sol.var_value(u), sol.var_value(w));
        let before = cuts.len();
        if !add_cuts(model, &x, uv, wv, &mut cuts, tol) {
            // Keep the directions of the cuts this solution needed for the next transform.
            for r in &model.c2 {
                if let Some(v) = model.c2_direction(r, &x) {
                    if !pool.iter().any(|p| p == &v) {
                        pool.push(v);
                    }
                }
            }
            if let Some(g) = model.c3_direction(&x) {
                if !pool.iter().any(|p| p == &g) {
                    pool.push(g);
                }
            }
            if pool.len() > 64 {
                let extra = pool.len() - 64;
                pool.drain(..extra);
            }
            return Some(finish(model, goal, coupling_vars, x));
        }
        for c in &cuts[before..] {
            let (e, rhs) = row(c);
            sol = sol
                .add_constraint(e, microlp::ComparisonOp::Le, rhs)
                .ok()?
                .into_solution()
                .ok()?;
        }
    }
    None
}

/// Unit vectors of R^m along the axes, the face diagonals and the cube diagonals (both
/// signs up to symmetry): an initial outer approximation of the eigenvalue and norm cones.
fn directions(m: usize) -> Vec<Vec<f64>> {
    let mut out = Vec::new();
    let combos = 3usize.pow(m as u32);
    for code in 0..combos {
        let mut c = code;
        let v: Vec<f64> = (0..m)
            .map(|_| {
                let d = (c % 3) as f64 - 1.0;
                c /= 3;
                d
            })
            .collect();
        // One of each +-v pair (v^T S v is even in v; for norms keep both signs).
        let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if n > 0.0 {
            out.push(v.iter().map(|x| x / n).collect());
        }
    }
    out
}

/// Add a supporting hyperplane for every row violated at x by more than TOL; false when none.
fn add_cuts(model: &Model, x: &[f64], u: f64, w: f64, cuts: &mut Vec<Cut>, tol: f64) -> bool {
    let mut added = false;
    let mut push = |value: f64, grad: Vec<f64>, on_w: bool| {
        // value + g.(y - x) <= target
        let constant = value - grad.iter().zip(x).map(|(g, xi)| g * xi).sum::<f64>();
        cuts.push(Cut {
            aff: Affine {
                constant,
                coef: grad,
            },
            on_w,
        });
    };
    for row in &model.c2 {
        let (v, g) = model.c2_row(row, x);
        if v > u + tol {
            push(v, g, false);
            added = true;
        }
    }
    let (v, g) = model.c3(x);
    if v > w + tol {
        push(v, g, true);
        added = true;
    }
    added
}

/// |y|_p <= t for an affine vector y, as linear constraints with auxiliary variables.
fn norm_le(
    vars: &mut ProblemVariables,
    cons: &mut Vec<good_lp::Constraint>,
    y: &[Affine],
    xs: &[Variable],
    p: Norm,
) -> Expression {
    let abs: Vec<Variable> = y
        .iter()
        .map(|a| {
            let z = vars.add(variable().min(0.0));
            cons.push(expr(a, xs).leq(z));
            cons.push((Expression::from(0.0) - expr(a, xs)).leq(z));
            z
        })
        .collect();
    match p {
        Norm::One => abs.iter().fold(Expression::from(0.0), |e, z| e + *z),
        _ => {
            let t = vars.add(variable().min(0.0));
            for z in &abs {
                cons.push((Expression::from(0.0) + *z).leq(t));
            }
            Expression::from(0.0) + t
        }
    }
}

// Matrix entries are addressed by (row, column) on purpose: mu_inf sums rows, mu_1 columns.
#[allow(clippy::needless_range_loop)]
fn exact_lp(model: &Model, p: Norm, req: &Request<'_>) -> Option<Solved> {
    let Request {
        goal,
        coupling_vars,
        bounds,
        min_margin,
        ..
    } = *req;
    let mut b = base(model, bounds);
    let mut cons = Vec::new();
    cons.push((Expression::from(0.0) + b.u + b.w).leq(-min_margin));
    for row in &model.c2 {
        let m = row.matrix.len();
        // |P_ij| for the off-diagonal entries.
        let mut z = vec![vec![None; m]; m];
        for (i, zi) in z.iter_mut().enumerate() {
            for (j, zij) in zi.iter_mut().enumerate() {
                if i != j {
                    let v = b.vars.add(variable().min(0.0));
                    cons.push(expr(&row.matrix[i][j], &b.xs).leq(v));
                    cons.push((Expression::from(0.0) - expr(&row.matrix[i][j], &b.xs)).leq(v));
                    *zij = Some(v);
                }
            }
        }
        let off = if row.weight > 0.0 {
            row.weight * norm_le(&mut b.vars, &mut cons, &row.vector, &b.xs, p)
        } else {
            Expression::from(0.0)
        };
        for k in 0..m {
            // mu_inf: row sums; mu_1: column sums.
            let mut e = expr(&row.matrix[k][k], &b.xs) + off.clone();
            for l in 0..m {
                if l != k {
                    let zz = if p == Norm::Inf { z[k][l] } else { z[l][k] };
                    if let Some(v) = zz {
                        e += v;
                    }
                }
            }
            cons.push(e.leq(b.u));
        }
    }
    let c3 = model.c3_weight * norm_le(&mut b.vars, &mut cons, &model.c3_vector, &b.xs, p);
    cons.push(c3.leq(b.w));
    let obj = objective(goal, coupling_vars, &b);
    let Base { vars, xs, .. } = b;
    let mut lp = vars.maximise(obj).using(microlp);
    for c in cons {
        lp = lp.with(c);
    }
    let sol = lp.solve().ok()?;
    let x: Vec<f64> = xs.iter().map(|v| sol.value(*v)).collect();
    Some(finish(model, goal, coupling_vars, x))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::model::{Layout, Model};
    use crate::spec::GainKind;

    fn seed_model(norm: Norm, alpha: &[f64]) -> (Model, Vec<usize>) {
        let src = std::fs::read_to_string("examples/seed.toml").expect("example");
        let spec = crate::spec::parse(&src, "seed.toml", &[]).expect("parses");
        let net = crate::network::Network::build(&spec.topology).expect("builds");
        let (p, _) = crate::certify::problem(&spec, &net, norm).expect("problem");
        let layout = Layout::new(&p.gains, &[GainKind::Leader, GainKind::Delayed]);
        let coupling: Vec<usize> = (3..6).collect();
        (Model::new(&p, &layout, alpha), coupling)
    }

    /// The LP / cutting-plane optimum is feasible for the true (floating-point) conditions,
    /// and no one of 4,000 random feasible points near it (within 0.1, 0.01, 0.001 per gain) does better: a
    /// check by sampling, independent of the LP.
    #[test]
    fn optimum_is_feasible_and_unbeaten_by_random_feasible_gains() {
        let mut state = 0x2545f4914f6cdd1du64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for norm in [Norm::Inf, Norm::One, Norm::Two] {
            let alpha = match norm {
                Norm::Two => [-0.64, -1.55],
                Norm::Inf => [-1.57, -4.6],
                Norm::One => [-0.1, -9.9],
            };
            let (model, coupling) = seed_model(norm, &alpha);
            let req = Request {
                goal: Goal::Coupling,
                coupling_vars: &coupling,
                bounds: (0.0, 10.0),
                min_margin: 1e-6,
                tol: TOL,
            };
            let s = solve(&model, &req, &mut Vec::new()).expect("feasible");
            let (c2, c3) = model.evaluate(&s.x);
            assert!(c2 + c3 <= -1e-6 + 2.0 * TOL, "{norm:?}: {c2} + {c3}");
            let mut feasible = 0;
            for k in 0..4000 {
                // Around the optimum (the feasible leader gains are a small part of the box).
                let spread = [0.1, 0.01, 0.001][k % 3];
                let x: Vec<f64> =
                    s.x.iter()
                        .map(|xi| (xi + spread * (2.0 * next() - 1.0)).clamp(0.0, 10.0))
                        .collect();
                // Shrink the delayed gains until feasible (C3 scales linearly with c).
                let (c2, c3) = model.evaluate(&x);
                if c2 >= 0.0 {
                    continue;
                }
                feasible += 1;
                let scale = ((-c2 - 1e-6) / c3).min(1.0);
                let value: f64 = x[3..].iter().map(|c| c * scale).sum();
                assert!(
                    value <= s.value * (1.0 + 1e-9),
                    "{norm:?}: random {value} beats {}",
                    s.value
                );
            }
            assert!(
                feasible >= 100,
                "{norm:?}: only {feasible} feasible samples"
            );
        }
    }
}
