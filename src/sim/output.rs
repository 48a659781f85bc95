//! Simulation and sweep results as JSON, human text and CSV (returned as values; the CLI
//! writes them).

use super::growth::{GrowthVerdict, Window};
use super::run::{Eq5Verdict, Simulation};
use super::sweep::{Amplification, Sweep, SweepRun};
use serde::Deserialize;
use serde_json::{json, Value};
use std::fmt::Write as _;

/// Significant digits, rounded up: the printed decimal is >= x.
fn up(x: f64, digits: usize) -> String {
    crate::numfmt::format(x, digits, crate::numfmt::Rounding::Up)
}

/// An estimate to `digits` significant digits, rounded to nearest.
fn near(x: f64, digits: usize) -> String {
    crate::numfmt::format(x, digits, crate::numfmt::Rounding::Nearest)
}

/// Whether `v`, known to within the allowance `a`, is right to 1%.
fn resolved(v: f64, a: f64) -> bool {
    a <= 0.01 * v
}

/// A deviation as text: `v` itself when the allowance is within 1% of it (or unknown),
/// otherwise "< v + a", an upper bound of the true value, rounded up.
fn shown(v: f64, a: Option<f64>, digits: usize) -> String {
    match a {
        Some(a) if !resolved(v, a) => format!("< {}", up(crate::interval::add_up(v, a), 2)),
        _ => format!("{v:.digits$e}"),
    }
}

fn num(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

/// `a` and `b` rounded to nearest with the fewest significant digits, 3 to 17, at which they
/// print differently (rounding to nearest keeps their order), so a printed comparison reads
/// as the numbers compare.
fn apart(a: f64, b: f64) -> (String, String) {
    let mut digits = 3;
    loop {
        let (x, y) = (near(a, digits), near(b, digits));
        if x != y || digits >= 17 {
            return (x, y);
        }
        digits += 1;
    }
}

/// A part of a result as the JSON its serde form writes.
fn to_value<T: serde::Serialize>(v: &T) -> Value {
    serde_json::to_value(v).expect("internal: the growth check serialises")
}

/// A third of the horizon as text: `[26.7, 53.3)` (the middle, its end excluded) or
/// `[53.3, 80]` (the last).
fn span(w: &Window, closed: bool) -> String {
    format!(
        "[{}, {}{}",
        near(w.from, 3),
        near(w.to, 3),
        if closed { "]" } else { ")" }
    )
}

impl Simulation {
    /// The object of `simulate --json` (DESIGN.md contract plus evidence).
    pub fn to_json(&self) -> Value {
        let bound = match &self.eq5 {
            Ok(b) => json!({
                "applicable": true,
                "holds": b.holds,
                "verdict": b.verdict.as_str(),
                "allowance": num(b.allowance),
                "tightness": num(b.tightness),
                "worst": { "t": num(b.worst.0), "deviation": num(b.worst.1), "bound": num(b.worst.2) },
                "norm": b.terms.norm.as_str(),
                "kappa": num(b.terms.kappa),
                "lambda_hat": num(b.terms.lambda_hat),
                "gamma": num(b.terms.gamma),
                "history": num(b.terms.history),
                "residual_sup": num(b.terms.residual),
            }),
            Err(why) => {
                json!({ "applicable": false, "holds": false, "tightness": Value::Null, "reason": why.to_string() })
            }
        };
        let mut v = json!({
            "agents": self.agents,
            "horizon": self.horizon,
            "max_deviation": self.max_deviation.iter().map(|&x| num(x)).collect::<Vec<_>>(),
            "max_deviation_per_circle": self.max_deviation_per_circle.as_ref().map(|v| v.iter().map(|&x| num(x)).collect::<Vec<_>>()),
            "final_deviation": num(self.final_deviation),
            "final_deviation_resolution": self.final_allowance.map(num),
            "final_deviation_resolved": self.final_allowance.map(|a| resolved(self.final_deviation, a)),
            "max_deviation_resolution": self.max_allowance.map(num),
            "bound": bound,
            "growth": self.growth_json(),
            "stayed_in_box": self.stayed_in_box,
            "steps": self.steps,
            "rejected_steps": self.rejected_steps,
            "rhs_evaluations": self.rhs_evaluations,
            "history_peak_bytes": self.history_peak_bytes,
        });
        if let Some(inside) = self.stayed_in_state_box {
            v["stayed_in_state_box"] = json!(inside);
        }
        if let Some(d) = self.distinct_delays {
            v["distinct_delays"] = json!(d);
        }
        if let Some(e) = &self.equilibrium {
            v["equilibrium"] = crate::certify::equilibrium_json(e);
        }
        v
    }

    /// The object `growth` of `simulate --json`: the verdict, whether it flags the run and
    /// whether the flag fails it, the two thirds of the horizon, b(0) and the first
    /// exceedance of it ([`crate::sim::growth`]).
    fn growth_json(&self) -> Value {
        let g = &self.growth;
        json!({
            "verdict": g.verdict.as_str(),
            "flagged": g.flagged(),
            "fails": self.growth_fails(),
            "middle": to_value(&g.middle),
            "last": to_value(&g.last),
            "initial_bound": g.initial_bound.map(num),
            "first_exceedance": g.first_exceedance.as_ref().map(to_value),
            "tolerance": { "relative": super::sweep::REL_TOL, "absolute": super::sweep::ABS_TOL },
        })
    }

    /// The line of [`Simulation::render`] that states the growth verdict with its numbers.
    fn growth_line(&self) -> String {
        let p = self.eq5.as_ref().map_or("p", |b| b.terms.norm.as_str());
        self.growth.describe(self.bound_holds(), p)
    }
}

impl super::growth::Growth {
    /// The verdict with its numbers, in one line (`simulate`'s text, `check`'s message):
    /// `bound_holds` says whether the run kept the bound (5), `p` is the certificate's norm.
    pub fn describe(&self, bound_holds: bool, p: &str) -> String {
        let g = self;
        let (m, l) = (&g.middle, &g.last);
        let (sm, sl) = (span(m, false), span(l, true));
        let largest = match (m.allowance, l.allowance) {
            (Some(a), Some(b)) => Some(a.max(b)),
            _ => None,
        };
        let tol = format!(
            "the relative tolerance {:e}, the absolute {:e}",
            super::sweep::REL_TOL,
            super::sweep::ABS_TOL
        );
        let allowance = |lead: &str| match largest {
            Some(a) => format!("{lead}the integration allowance {}", up(a, 2)),
            None => String::new(),
        };
        match g.verdict {
            GrowthVerdict::AboveBound => {
                let (e, b0) = match (&g.first_exceedance, g.initial_bound) {
                    (Some(e), Some(b0)) => (e, b0),
                    _ => return "GROWTH: a deviation exceeds the bound's initial value".into(),
                };
                let (dev, limit) = apart(e.deviation, crate::interval::add_up(b0, e.allowance));
                format!(
                    "GROWTH: the deviation exceeds the certified bound's initial value: at t = \
                     {:.4} s max_i |x_i - x_i*|_{p} = {dev} > b(0) + integration allowance = \
                     {limit} (b(0) = {}, allowance {}); the bound (5) only decays from b(0)",
                    e.t,
                    up(b0, 4),
                    up(e.allowance, 2)
                )
            }
            GrowthVerdict::Grows => {
                let (x, y) = apart(l.sup, m.sup);
                let why = if bound_holds {
                    "the bound (5) holds, so the deviation stays within the certified bound: a \
                     transient still rising when the horizon ends, or a residual that grows \
                     (flagged, not a failure; a longer horizon shows which)"
                } else {
                    "the bound (5) does not hold or does not apply, so this is a failure"
                };
                format!(
                    "GROWTH: the deviation grows over the last third of the horizon: sup over \
                     {sl} s = {x} > sup over {sm} s = {y}, beyond {tol}{}; {why}",
                    allowance(" and ")
                )
            }
            GrowthVerdict::NoDecay => {
                let (x, y) = apart(l.sup, m.sup);
                let why = if bound_holds {
                    "the bound (5) holds, so a persistent residual explains a bounded deviation \
                     that does not decay (flagged, not a failure)"
                } else {
                    "the bound (5) does not hold or does not apply, so this is a failure"
                };
                format!(
                    "GROWTH: the deviation does not decay over the last third of the horizon: \
                     sup over {sl} s = {x}, more than half the sup over {sm} s = {y}{}; {why}",
                    allowance(", beyond ")
                )
            }
            GrowthVerdict::Decays => {
                let (x, y) = apart(l.sup, m.sup);
                format!(
                    "no growth: the deviation decays over the last third of the horizon: sup \
                     over {sl} s = {x}, at most half the sup over {sm} s = {y}{}",
                    allowance(", beyond ")
                )
            }
            GrowthVerdict::Settled => format!(
                "no growth: the deviation has settled: sup over {sm} s = {} and over {sl} s = \
                 {}, both at most {:e}{}",
                near(m.sup, 3),
                near(l.sup, 3),
                super::sweep::ABS_TOL,
                largest.map_or(String::new(), |a| format!(
                    " with their integration allowance (up to {}) added",
                    up(a, 2)
                ))
            ),
            GrowthVerdict::BelowResolution => {
                let (x, y) = apart(l.sup, m.sup);
                format!(
                    "growth NOT RESOLVED: sup over {sl} s = {x} against sup over {sm} s = {y}: \
                     their integration allowances ({} and {}) leave open whether the deviation \
                     halves (below the integrator's resolution); not flagged",
                    m.allowance.map_or("none".into(), |a| up(a, 2)),
                    l.allowance.map_or("none".into(), |a| up(a, 2)),
                )
            }
        }
    }
}

impl Simulation {
    /// A short human summary.
    pub fn render(&self) -> String {
        let mut s = String::new();
        let peak = self.max_deviation.iter().fold(0.0_f64, |m, &x| m.max(x));
        let _ = writeln!(
            s,
            "  {} agents, horizon {} s: {} steps ({} rejected), {} right-hand-side evaluations",
            self.agents, self.horizon, self.steps, self.rejected_steps, self.rhs_evaluations
        );
        if let Some(d) = self.distinct_delays {
            let _ = writeln!(
                s,
                "  link delays: {d} distinct, each link's delayed coupling read exactly at its own t - tau_ij(t) (dense output, no rounding to the step)"
            );
        }
        let _ = writeln!(
            s,
            "  peak deviation max_i sup_t |x_i - x_i*|_2 = {}; at the horizon {}",
            shown(peak, self.max_allowance, 6),
            shown(self.final_deviation, self.final_allowance, 3)
        );
        let mut below = !self.max_allowance.is_none_or(|a| resolved(peak, a))
            || !self
                .final_allowance
                .is_none_or(|a| resolved(self.final_deviation, a));
        if let Some(pc) = &self.max_deviation_per_circle {
            let _ = writeln!(
                s,
                "  per circle: {}",
                pc.iter()
                    .map(|&x| shown(x, self.max_allowance, 3))
                    .collect::<Vec<_>>()
                    .join(" ")
            );
            below |= pc
                .iter()
                .any(|&x| !self.max_allowance.is_none_or(|a| resolved(x, a)));
        }
        match (self.max_allowance, self.final_allowance) {
            (Some(max), Some(last)) if below => {
                let _ = writeln!(
                    s,
                    "  values marked < are below the integrator's resolution (not right to 1%): \
                     the integration allowance is {}{unit} over the run, {}{unit} at the horizon",
                    up(max, 2),
                    up(last, 2),
                    unit = self.unit
                );
            }
            (None, _) | (_, None) => {
                let _ = writeln!(
                    s,
                    "  no integration allowance: without C1-C3 nothing damps the integrator's \
                     error, so these deviations carry no error bound"
                );
            }
            _ => {}
        }
        if let Some(inside) = self.stayed_in_box {
            let _ = writeln!(
                s,
                "  coupling arguments {} the coupling box",
                if inside { "stayed inside" } else { "LEFT" }
            );
        }
        if let Some(inside) = self.stayed_in_state_box {
            let _ = writeln!(
                s,
                "  every agent {} the state box of the local certificate{}",
                if inside { "stayed inside" } else { "LEFT" },
                if inside {
                    ""
                } else {
                    ": the certificate does not cover this run"
                }
            );
        }
        if let Some(e) = &self.equilibrium {
            let _ = writeln!(
                s,
                "  equilibrium x*: {}",
                crate::certify::equilibrium_words(e)
            );
        }
        match &self.eq5 {
            Ok(b) if b.verdict == Eq5Verdict::Holds && b.tightness == 0.0 => {
                let _ = writeln!(
                    s,
                    "BOUND (5) HOLDS: deviation + integration allowance <= bound at every \
                     sample; the deviation never exceeds its allowance (it is 0 to the \
                     integrator's resolution)"
                );
            }
            Ok(b) if b.verdict == Eq5Verdict::Holds => {
                let _ = writeln!(
                    s,
                    "BOUND (5) HOLDS: max deviation / bound <= {} (largest at t = {:.3} s), \
                     beyond the integration allowance",
                    up(b.tightness, 3),
                    b.worst.0
                );
            }
            Ok(b) if b.verdict == Eq5Verdict::BelowResolution => {
                let _ = writeln!(
                    s,
                    "BOUND (5) NOT VIOLATED, to the integrator's resolution: at t = {:.4} s the \
                     deviation {} and the bound {} differ by less than the integration \
                     allowance {}, so the run cannot tell there (below the integrator's \
                     resolution); nowhere is the bound exceeded by more than the allowance",
                    b.worst.0,
                    near(b.worst.1, 4),
                    up(b.worst.2, 4),
                    up(b.allowance, 2)
                );
            }
            Ok(b) => {
                let _ = writeln!(
                    s,
                    "BOUND (5) VIOLATED at t = {:.4} s: deviation {} > bound {} + \
                     integration allowance {}",
                    b.worst.0,
                    near(b.worst.1, 7),
                    up(b.worst.2, 7),
                    up(b.allowance, 3)
                );
            }
            Err(why) => {
                let _ = writeln!(s, "BOUND (5) NOT APPLICABLE: {why}");
            }
        }
        let _ = writeln!(s, "{}", self.growth_line());
        s
    }

    /// The recorded deviation norms as CSV: `t,agent_0,agent_1,...`; `None` when nothing was
    /// recorded.
    pub fn trajectory_csv(&self) -> Option<String> {
        let tr = self.trajectory.as_ref()?;
        let mut s = String::from("t");
        for i in 0..self.agents {
            let _ = write!(s, ",agent_{i}");
        }
        s.push('\n');
        for (r, t) in tr.times.iter().enumerate() {
            let _ = write!(s, "{t}");
            for v in &tr.deviations[r * self.agents..(r + 1) * self.agents] {
                let _ = write!(s, ",{v:e}");
            }
            s.push('\n');
        }
        Some(s)
    }
}

impl SweepRun {
    /// One entry of `runs` in `sweep --json` (and of a shard's partial result).
    pub fn to_json(&self) -> Value {
        serde_json::to_value(self).expect("internal: a sweep run serialises")
    }

    /// The inverse of [`SweepRun::to_json`] (`null` deviations are the diverged +inf); the
    /// error names the missing or mistyped field.
    pub fn from_json(v: &Value) -> Result<SweepRun, String> {
        SweepRun::deserialize(v).map_err(|e| e.to_string())
    }
}

impl Sweep {
    /// The object of `sweep --json`: `sizing` and the sizes under its name (`circles`,
    /// `agents` or `side`), the rule along graph distance for every family and, for circles, the
    /// per-circle rule under its original keys.
    pub fn to_json(&self) -> Value {
        let pair = |p: Option<(usize, usize)>, what: &str| {
            p.map(|(near, far)| json!({ format!("nearer_{what}"): near, format!("farther_{what}"): far }))
        };
        let nums = |v: &[f64]| v.iter().map(|&x| num(x)).collect::<Vec<_>>();
        let mut m = serde_json::Map::new();
        let name = self.sizing.map_or("sizes", |s| s.name());
        m.insert("sizing".into(), json!(self.sizing.map(|s| s.name())));
        m.insert(name.into(), json!(self.sizes));
        if self.circle_verdict.is_some() {
            m.insert("per_circle_max".into(), json!(nums(&self.per_circle_max)));
            m.insert(
                "per_circle_resolution".into(),
                json!(nums(&self.per_circle_resolution)),
            );
        }
        m.insert(
            "per_distance_max".into(),
            json!(nums(&self.per_distance_max)),
        );
        m.insert(
            "per_distance_resolution".into(),
            json!(nums(&self.per_distance_resolution)),
        );
        m.insert("amplified".into(), json!(self.amplified));
        if let Some(v) = self.circle_verdict {
            m.insert("amplification".into(), json!(pair(v.amplified(), "circle")));
            m.insert("amplification_verdict".into(), json!(v.as_str()));
            m.insert("unresolved".into(), json!(pair(v.unresolved(), "circle")));
        }
        let d = self.distance_verdict;
        m.insert(
            "distance_amplification".into(),
            json!({
                "verdict": d.as_str(),
                "amplification": pair(d.amplified(), "distance"),
                "unresolved": pair(d.unresolved(), "distance"),
            }),
        );
        m.insert("bound_holds".into(), json!(self.bound_holds));
        m.insert(
            "growth".into(),
            json!({ "flagged": self.growth_flagged, "failed": self.growth_failed }),
        );
        m.insert(
            "tolerance".into(),
            json!({ "relative": super::sweep::REL_TOL, "absolute": super::sweep::ABS_TOL }),
        );
        m.insert(
            "runs".into(),
            json!(self.runs.iter().map(SweepRun::to_json).collect::<Vec<_>>()),
        );
        Value::Object(m)
    }

    pub fn render(&self) -> String {
        let mut s = String::new();
        let sizes = match (self.sizes.first(), self.sizes.last()) {
            (Some(a), Some(b)) => {
                format!("{} {a}..={b}", self.sizing.map_or("sizes", |z| z.name()))
            }
            _ => "no sizes".into(),
        };
        if self.circle_verdict.is_some() {
            let _ = writeln!(
                s,
                "  {sizes}: largest deviation on each circle over all simulations"
            );
            let res = |c: usize| self.per_circle_resolution.get(c).copied();
            for (c, &v) in self.per_circle_max.iter().enumerate() {
                let _ = writeln!(s, "  circle {:>3}: {}", c + 1, shown(v, res(c), 6));
            }
        }
        let _ = writeln!(
            s,
            "  {sizes}: largest deviation at each graph distance from the disturbance (hops along the flow of information)"
        );
        let per = &self.per_distance_max;
        let dres = |d: usize| self.per_distance_resolution.get(d).copied();
        // A long string is shown by its first and last distances.
        for (d, &v) in per.iter().enumerate() {
            if per.len() > 24 && (12..per.len() - 6).contains(&d) {
                if d == 12 {
                    let _ = writeln!(s, "  {:>12}", "...");
                }
                continue;
            }
            let _ = writeln!(s, "  distance {d:>3}: {}", shown(v, dres(d), 6));
        }
        let largest = self
            .per_circle_resolution
            .iter()
            .chain(&self.per_distance_resolution)
            .fold(0.0_f64, |m, &a| m.max(a));
        let unresolved = |v: &[f64], r: &[f64]| v.iter().zip(r).any(|(&v, &a)| !resolved(v, a));
        if unresolved(&self.per_circle_max, &self.per_circle_resolution)
            || unresolved(per, &self.per_distance_resolution)
        {
            let _ = writeln!(
                s,
                "  values marked < are below the integrator's resolution (not right to 1%): the integration allowance is up to {} m",
                up(largest, 2)
            );
        }
        let tol = |what: &str| {
            format!(
                "relative tolerance {:e}, absolute {:e}, and each {what}'s integration allowance",
                super::sweep::REL_TOL,
                super::sweep::ABS_TOL
            )
        };
        if let Some(v) = self.circle_verdict {
            let tol = tol("circle");
            let _ = match v {
                Amplification::Amplified { near, far } => writeln!(
                    s,
                    "AMPLIFIED: circle {far} has a larger maximum than the nearer circle {near}, beyond the {tol}"
                ),
                Amplification::BelowResolution { near, far } => writeln!(
                    s,
                    "NOT AMPLIFIED, to the integrator's resolution: no circle exceeds a nearer one beyond the {tol}; circle {far} against the nearer circle {near} is within the allowance, so the run cannot tell there (below the integrator's resolution)"
                ),
                Amplification::NotAmplified => writeln!(
                    s,
                    "NOT AMPLIFIED: every circle stays below every circle nearer the disturbance, beyond the {tol}"
                ),
            };
        }
        let tol = tol("distance");
        let at = |d: usize| shown(per[d], dres(d), 4);
        let _ = match self.distance_verdict {
            Amplification::Amplified { near, far } => writeln!(
                s,
                "AMPLIFIED ALONG THE GRAPH: the agents at distance {far} reach {}, more than those at the nearer distance {near} ({}), beyond the {tol}",
                at(far),
                at(near)
            ),
            Amplification::BelowResolution { near, far } => writeln!(
                s,
                "NOT AMPLIFIED ALONG THE GRAPH, to the integrator's resolution: no distance exceeds a nearer one beyond the {tol}; distance {far} against distance {near} is within the allowance, so the run cannot tell there (below the integrator's resolution)"
            ),
            Amplification::NotAmplified if per.len() > 1 => writeln!(
                s,
                "NOT AMPLIFIED ALONG THE GRAPH: no agent farther from the disturbance has a larger maximum than a nearer one, beyond the {tol}"
            ),
            Amplification::NotAmplified if per.is_empty() => writeln!(
                s,
                "NOTHING TO COMPARE ALONG THE GRAPH: no agent is disturbed"
            ),
            Amplification::NotAmplified => writeln!(
                s,
                "NOTHING TO COMPARE ALONG THE GRAPH: the disturbance reaches no agent beyond distance 0"
            ),
        };
        if !self.bound_holds {
            let _ = writeln!(
                s,
                "BOUND (5) did not hold (or does not apply) in at least one simulation"
            );
        }
        let name = self.sizing.map_or("size", |z| z.name());
        // The certificate's norm is not in the runs' records: the exceedance of b(0) is
        // written with a generic p.
        for r in self.runs.iter().filter(|r| r.growth.flagged()) {
            let _ = writeln!(
                s,
                "{name} {}: {}",
                r.size,
                r.growth.describe(r.bound_holds, "p")
            );
        }
        if !self.growth_flagged.is_empty() {
            let _ = writeln!(
                s,
                "GROWTH flagged in {} of {} simulations ({} {}), failing {}",
                self.growth_flagged.len(),
                self.runs.len(),
                name,
                self.growth_flagged
                    .iter()
                    .map(|k| k.to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
                match self.growth_failed.len() {
                    0 => "none".to_string(),
                    n => format!("{n}"),
                }
            );
        }
        s
    }
}
