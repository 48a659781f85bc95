//! The explicit per-agent check on the instance graph: the reduced N x N matrices of the
//! seed's Lemma 1, A_hat (diagonal mu_p(T_i A_bar_ii T_i^-1), off-diagonal
//! ||T_i A_bar_ij T_j^-1||_p) and B_hat (||T_i B_bar_ij T_j^-1||_p), built row by row from the
//! graph as faer sparse matrices, and mu_inf(A_hat), ||B_hat||_inf with their worst rows.
//! With the G-norm max_i |e_i|_p (Remark 3) these are exactly the left-hand sides of C2 and
//! C3 maximised over agents. Each row is taken at the state that is worst for that row (the
//! slopes of C2Row), so the row sums are the per-agent sups.

use super::evaluate::{evaluate, Mode, Problem};
use crate::interval::Interval;
use crate::measure::{ReducedBuilder, ReducedMatrix};
use crate::network::{AgentClass, Network};
use serde_json::Value;

/// The result of the explicit check (its JSON, in `certify --json` and `check`, is this
/// struct field by field).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ExplicitCheck {
    pub agents: usize,
    /// mu_inf(A_hat): max_i C2_i over the instance, rounded up.
    pub c2_max: f64,
    pub c2_worst_agent: usize,
    /// ||B_hat||_inf: max_i C3_i over the instance, rounded up.
    pub c3_max: f64,
    pub c3_worst_agent: usize,
    /// -c2_max > c3_max >= 0.
    pub certified: bool,
    /// The per-agent maxima agree with the per-class values (to rounding of the row sums).
    pub consistent: bool,
    /// Stored entries of A_hat and B_hat.
    pub nonzeros: usize,
}

impl ExplicitCheck {
    pub fn to_json(&self) -> Value {
        serde_json::to_value(self).expect("internal: an explicit check serialises")
    }
}

/// Build A_hat and B_hat for the instance at transform `alpha` (point intervals).
pub fn reduced_matrices(
    p: &Problem,
    net: &Network,
    alpha: &[Interval],
) -> Option<(ReducedMatrix, ReducedMatrix, (f64, f64))> {
    // A general network's rows are its agents' own; the class reduction does not apply.
    if p.general.is_some() {
        return None;
    }
    let classes: Vec<AgentClass> = net.classes().keys().copied().collect();
    let local = Problem {
        classes: classes.clone(),
        ..p.clone()
    };
    let ev = evaluate(&local, alpha, Mode::Upper).ok()?;
    let g = net.graph();
    let n = net.agents();
    let mut a_hat = ReducedBuilder::new(n, g.edges() + n);
    let mut b_hat = ReducedBuilder::new(n, g.edges() + n);
    let mut off_a: Vec<(usize, f64)> = Vec::new();
    let mut off_b: Vec<(usize, f64)> = Vec::new();
    for i in 0..n {
        let k = classes.binary_search(&net.class_of(i)).ok()?;
        let (r2, r3) = (&ev.c2[k], &ev.c3[k]);
        off_a.clear();
        off_b.clear();
        for (t, &j) in g.neighbours(i).iter().enumerate() {
            let v = if t < r2.count_high {
                r2.off_high
            } else {
                r2.off_low
            };
            off_a.push((j as usize, v));
            off_b.push((j as usize, r3.per_link));
        }
        a_hat.push_row(r2.diagonal, &off_a).ok()?;
        b_hat.push_row(r3.diagonal, &off_b).ok()?;
    }
    Some((
        a_hat.finish().ok()?,
        b_hat.finish().ok()?,
        (ev.c2_max(), ev.c3_max()),
    ))
}

/// Whether `a` and `b` are the same maximum summed in different orders (the explicit row sums
/// against the per-class values): 1e-12 relative, far above rounding, far below any real
/// change.
pub fn same_sum(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300)
}

/// Whether upper bounds of max_i C2_i and max_i C3_i certify: -C2 > max(C3, 0). False when
/// either is NaN (`f64::max` would have read a NaN C3 as 0).
fn certifies(c2: f64, c3: f64) -> bool {
    -c2 > crate::interval::max_nan(c3, 0.0)
}

/// The explicit check; `None` when a verified bound fails (the verdict is then inconclusive).
pub fn explicit_check(p: &Problem, net: &Network, alpha: &[Interval]) -> Option<ExplicitCheck> {
    let (a_hat, b_hat, (c2_class, c3_class)) = reduced_matrices(p, net, alpha)?;
    let c2 = a_hat.mu_inf_upper();
    let c3 = b_hat.norm_inf_upper();
    Some(ExplicitCheck {
        agents: net.agents(),
        c2_max: c2.value,
        c2_worst_agent: c2.row,
        c3_max: c3.value,
        c3_worst_agent: c3.row,
        certified: certifies(c2.value, c3.value),
        consistent: same_sum(c2.value, c2_class) && same_sum(c3.value, c3_class),
        nonzeros: a_hat.nnz() + b_hat.nnz(),
    })
}

#[cfg(test)]
mod tests {
    use super::certifies;

    #[test]
    fn a_nan_bound_never_certifies() {
        assert!(certifies(-1.0, 0.5));
        assert!(!certifies(-1.0, f64::NAN));
        assert!(!certifies(f64::NAN, 0.5));
        assert!(!certifies(-1.0, 2.0));
    }
}
