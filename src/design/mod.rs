//! Gain and transform synthesis (`scalecert design`). At a fixed transform T the conditions
//! C2 and C3 are convex in the gains (`model`), so the best gains there come from one convex
//! program (`solve`: an exact LP for p = 1, inf; cutting planes for p = 2). The transform is
//! searched globally: a parallel grid over [-box, box]^q, then Nelder-Mead on the optimal
//! value from the best grid points. The winner is re-checked by the rigorous certifier and, if
//! floating point left it a hair outside, moved towards the most robust gains at the same T
//! until the certificate holds with the requested margin.

pub mod hints;
pub mod model;
pub mod obstruction;
pub mod output;
pub mod solve;
pub mod warnings;

use crate::certify::{certify, problem, Certificate, CertifyError, CertifyOptions};
use crate::network::Network;
use crate::optimise::{self, Budget, Contraction, Grid, NelderMead, XTolerance};
use crate::spec::{DesignObjective, DesignSettings, GainKind, Spec, TransformChoice};
use model::{Layout, Model};
use rayon::prelude::*;
use solve::{Goal, Solved};

/// A design that certifies.
#[derive(Clone, Debug)]
pub struct Design {
    pub objective: DesignObjective,
    pub settings: DesignSettings,
    /// The spec with the designed gains and the transform fixed.
    pub spec: Spec,
    pub transform: Vec<f64>,
    /// The objective's value from the rigorous certificate: sum of the delayed gains
    /// (coupling), sigma_bar - sigma_under (margin) or gamma (gain).
    pub value: f64,
    pub certificate: Certificate,
    /// Transforms evaluated (grid + local search) and how far the design was backed off
    /// towards the interior (0 = the convex optimum itself certified).
    pub evaluations: usize,
    pub backoff: f64,
    /// Why the optimum may be vacuous (margin at its floor with a huge gamma, no delayed
    /// coupling left).
    pub warnings: Vec<warnings::Warning>,
}

/// Why there is no design.
#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    #[error("{0}")]
    Input(String),
    #[error("{0}")]
    Certify(#[from] CertifyError),
    #[error("no gains in [{lo}, {hi}] reach sigma_bar - sigma_under >= {min_margin} at any transform searched in [-{transform_box}, {transform_box}]^{q} ({evaluations} transforms: a grid and local searches from its best points); widen design.bounds or design.transform_box, lower design.min_margin, or free more gain vectors")]
    Infeasible {
        lo: f64,
        hi: f64,
        min_margin: f64,
        transform_box: f64,
        q: usize,
        evaluations: usize,
    },
    /// An agent class fails C2 for every design with the free gains (proven in closed form).
    #[error("{}", .0.message())]
    Obstructed(obstruction::Obstruction),
    #[error("the best design found does not certify rigorously even after backing off to the most robust gains at its transform (margin {margin:e}); this should not happen, please report it")]
    NotCertified { margin: f64 },
}

/// Why `spec` is outside what `design` can design, if it is: its convex program models C2
/// and C3 of the formation models with unit weights and the difference form (the
/// module's [`model`]); custom dynamics add the Jacobian of f_i, weights scale each link,
/// the neighbour form changes the diagonal block, and a per-agent eta
/// (`certificate.weights`) weighs every link by eta_j / eta_i, none of which it models.
/// Designing such a spec anyway would answer a different problem.
pub fn outside(spec: &Spec, net: &Network) -> Option<String> {
    let mut what = Vec::new();
    if spec.agent.custom().is_some() {
        what.push("custom agent dynamics (the Jacobian of f_i enters C2)");
    }
    if net.weights().is_some() {
        what.push("weighted couplings");
    }
    if spec.protocol.coupling_form == crate::spec::CouplingForm::Neighbour {
        what.push("the neighbour coupling form");
    }
    if crate::certify::eta::per_agent(spec) {
        what.push("certificate.weights, a per-agent eta of the composite norm (C2 and C3 weigh each link by eta_j / eta_i)");
    }
    (!what.is_empty()).then(|| {
        format!(
            "design designs the gains of the formation models (hand-position, unicycle) with unit weights and the difference form; this spec has {}, which its convex program does not model. Choose gains and check them with `scalecert certify` (its delayed_scale says how far the delayed gains can be scaled)",
            what.join(" and ")
        )
    })
}

/// The design settings of `spec` (defaults when it has no `[design]` table).
pub fn settings(spec: &Spec) -> DesignSettings {
    spec.design.clone().unwrap_or_default()
}

fn grid_points(q: usize) -> usize {
    match q {
        0 => 1,
        1 => 41,
        2 => 11,
        3 => 7,
        _ => 5,
    }
}

/// What the search maximises at a transform, from the convex solution there.
fn score(objective: DesignObjective, s: &Solved, kappa: f64) -> f64 {
    match objective {
        DesignObjective::Coupling | DesignObjective::Margin => s.value,
        DesignObjective::Gain => {
            if s.value > 0.0 {
                -kappa / s.value
            } else {
                f64::NEG_INFINITY
            }
        }
    }
}

struct Search<'a> {
    problem: &'a crate::certify::Problem,
    layout: &'a Layout,
    objective: DesignObjective,
    settings: &'a DesignSettings,
    coupling_vars: Vec<usize>,
}

impl Search<'_> {
    fn goal(&self) -> Goal {
        match self.objective {
            DesignObjective::Coupling => Goal::Coupling,
            _ => Goal::Margin,
        }
    }
    /// (score, solution) at alpha; score -inf when infeasible. `pool` carries cut directions
    /// from one transform to the next.
    fn at(&self, alpha: &[f64], pool: &mut Vec<Vec<f64>>, tol: f64) -> (f64, Option<Solved>) {
        let h = self.settings.transform_box;
        if alpha.iter().any(|a| a.is_nan() || a.abs() > h) {
            return (f64::NEG_INFINITY, None);
        }
        let model = Model::new(self.problem, self.layout, alpha);
        let req = solve::Request {
            goal: self.goal(),
            coupling_vars: &self.coupling_vars,
            bounds: self.settings.bounds,
            min_margin: self.settings.min_margin,
            tol,
        };
        match solve::solve(&model, &req, pool) {
            Some(s) => (score(self.objective, &s, model.kappa), Some(s)),
            None => (f64::NEG_INFINITY, None),
        }
    }
}

/// The spec with the gains of design point x and the transform fixed at alpha.
fn apply(spec: &Spec, layout: &Layout, x: &[f64], alpha: &[f64]) -> Spec {
    let g = layout.gains(x);
    let mut s = spec.clone();
    s.protocol.leader_gains = g.leader;
    s.protocol.instant_gains = g.instant;
    s.protocol.delayed_gains = g.delayed;
    s.certificate.transform = TransformChoice::Fixed(alpha.to_vec());
    s
}

/// Design gains and transform for `spec` on `net` with `objective` (the spec's `[design]`
/// settings otherwise).
///
/// # Examples
/// ```
/// let spec = scalecert::spec::parse(include_str!("../../examples/seed.toml"), "seed.toml", &[])?;
/// let net = scalecert::network::Network::build(&spec.topology)?;
/// let d = scalecert::design::design(&spec, &net, None)?;
/// // The designed gains certify, and the designed spec says so on its own.
/// assert!(d.certificate.certified());
/// assert_eq!(d.spec.certificate.transform, scalecert::spec::TransformChoice::Fixed(d.transform.clone()));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn design(
    spec: &Spec,
    net: &Network,
    objective: Option<DesignObjective>,
) -> Result<Design, DesignError> {
    if let Some(why) = outside(spec, net) {
        return Err(DesignError::Input(why));
    }
    let st = settings(spec);
    let objective = objective.unwrap_or(st.objective);
    if objective == DesignObjective::Coupling && !st.free.contains(&GainKind::Delayed) {
        return Err(DesignError::Input(
            "the coupling objective maximises the delayed gains, but design.free does not list \"delayed\"; add it or choose --objective margin|gain".into(),
        ));
    }
    let (prob, _) = problem(spec, net, spec.certificate.norm)?;
    if let Some(o) = obstruction::find(&prob, net, &st.free) {
        return Err(DesignError::Obstructed(o));
    }
    let layout = Layout::new(&prob.gains, &st.free);
    let coupling_vars: Vec<usize> = layout
        .vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.0 == GainKind::Delayed)
        .map(|(j, _)| j)
        .collect();
    let search = Search {
        problem: &prob,
        layout: &layout,
        objective,
        settings: &st,
        coupling_vars,
    };
    let q = spec.protocol.layers;
    let h = st.transform_box;
    let grid = Grid::new(grid_points(q), q, h);
    let total = grid.len();
    let scores = grid.evaluate(|a| search.at(a, &mut Vec::new(), solve::SEARCH_TOL).0);
    let mut order = optimise::best_first(&scores);
    order.retain(|&i| scores[i].is_finite());
    let mut evaluations = total;
    let best_alpha = if q == 0 {
        Some(Vec::new())
    } else {
        let step = grid.spacing();
        // The transform the certifier finds for the spec's own gains is a good start too:
        // certifying islands can be smaller than the grid's spacing (q = 3).
        let own = certify(spec, net, &CertifyOptions::from_spec(spec))?;
        let mut starts: Vec<Vec<f64>> = order.iter().take(2).map(|&i| grid.point(i)).collect();
        if own.transform.len() == q && own.transform.iter().all(|a| a.abs() <= h) {
            starts.push(own.transform.clone());
        }
        let runs: Vec<(Vec<f64>, f64, usize)> = starts
            .par_iter()
            .map(|x0| {
                let pool = std::cell::RefCell::new(Vec::new());
                let f = |a: &[f64]| search.at(a, &mut pool.borrow_mut(), solve::SEARCH_TOL).0;
                let solver = NelderMead {
                    step: 0.5 * step,
                    // Transforms outside the box score -inf (`Search::at`): not clamped.
                    half_width: None,
                    x_tolerance: XTolerance::Absolute(1e-6),
                    f_tolerance: Some(1e-12),
                    contraction: Contraction::Inside,
                };
                let out = optimise::maximise(&solver, &f, x0, Budget::Evaluations(40 * (q + 1)));
                (out.x, out.value, out.evaluations)
            })
            .collect();
        evaluations += runs.iter().map(|r| r.2).sum::<usize>();
        runs.into_iter()
            .filter(|r| r.1.is_finite())
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|r| r.0)
    };
    let infeasible = || DesignError::Infeasible {
        lo: st.bounds.0,
        hi: st.bounds.1,
        min_margin: st.min_margin,
        transform_box: h,
        q,
        evaluations,
    };
    let alpha = best_alpha.ok_or_else(infeasible)?;
    let (_, sol) = search.at(&alpha, &mut Vec::new(), solve::TOL);
    let sol = sol.ok_or_else(infeasible)?;
    // The most robust gains at this transform, to back off towards.
    let model = Model::new(&prob, &layout, &alpha);
    let robust_req = solve::Request {
        goal: Goal::Margin,
        coupling_vars: &[],
        bounds: st.bounds,
        min_margin: st.min_margin,
        tol: solve::TOL,
    };
    let robust = solve::solve(&model, &robust_req, &mut Vec::new())
        .map(|s| s.x)
        .unwrap_or_else(|| sol.x.clone());
    let opts = CertifyOptions::from_spec(spec);
    let mut last_margin = f64::NAN;
    for theta in [
        0.0, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 0.1, 0.5, 1.0,
    ] {
        let x: Vec<f64> = sol
            .x
            .iter()
            .zip(&robust)
            .map(|(a, b)| ((1.0 - theta) * a + theta * b).clamp(st.bounds.0, st.bounds.1))
            .collect();
        let candidate = apply(spec, &layout, &x, &alpha);
        let mut o = opts.clone();
        o.transform = TransformChoice::Fixed(alpha.clone());
        let cert = certify(&candidate, net, &o)?;
        last_margin = cert.margin;
        if cert.certified() && cert.margin >= st.min_margin {
            let value = match objective {
                DesignObjective::Coupling => candidate.protocol.delayed_gains.iter().sum(),
                DesignObjective::Margin => cert.margin,
                DesignObjective::Gain => cert.gamma.unwrap_or(f64::INFINITY),
            };
            let mut d = Design {
                objective,
                settings: st,
                spec: candidate,
                transform: alpha,
                value,
                certificate: cert,
                evaluations,
                backoff: theta,
                warnings: Vec::new(),
            };
            d.warnings = warnings::check(&d);
            return Ok(d);
        }
    }
    Err(DesignError::NotCertified {
        margin: last_margin,
    })
}
