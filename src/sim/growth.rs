//! Whether a simulated deviation keeps growing: the decay of D(t) = max_i |x_i(t) - x_i*(t)|_2
//! over the horizon H, judged against the integration allowance.
//!
//! # What is recorded
//!
//! At every time the simulation samples (the start and each step's samples and end, the times
//! at which the bound (5) is judged) the recorder keeps, in O(1) per sample:
//! - over the middle third M = [H/3, 2H/3) and over the last third L = [2H/3, H] of the
//!   horizon, the sup of D over the samples in it, s_M and s_L, and the largest integration
//!   allowance there, a_M and a_L (the allowance of [`crate::sim::simulate`]'s module docs,
//!   taken to the 2-norm as `max_deviation_resolution` is). A certified run has one; an
//!   uncertified run has none (`None`: nothing damps the integrator's error) and its sups are
//!   compared as they are, with a = 0;
//! - when the bound (5) applies, its initial value b(0) = kappa (H_x + H_zeta) + gamma W
//!   (the largest value the bound takes: it decays from there) and the first sample at which
//!   max_i |x_i - x_i*|_p - A > b(0), in the certificate's norm p as the bound's own check
//!   compares (a NaN deviation counts, as it does there).
//!
//! Every window of width H/3 holds a sample: samples are at most a quarter of a step apart and
//! no step is longer than H.
//!
//! # The rule
//!
//! With REL_TOL = 1e-3 and ABS_TOL = 1e-9 (the sweep's tolerances, [`crate::sim::REL_TOL`]),
//! every sum and product rounded outward, the first that applies of:
//!
//! | verdict | when | flagged | a failure |
//! |---|---|---|---|
//! | [`AboveBound`](GrowthVerdict::AboveBound) | some deviation - A > b(0) | yes | yes |
//! | [`Grows`](GrowthVerdict::Grows) | s_L - a_L > (s_M + a_M)(1 + REL_TOL) + ABS_TOL, or a sup is not finite | yes | unless (5) holds |
//! | [`Settled`](GrowthVerdict::Settled) | s_M + a_M <= ABS_TOL and s_L + a_L <= ABS_TOL | no | no |
//! | [`NoDecay`](GrowthVerdict::NoDecay) | s_L - a_L > DECAY (s_M + a_M) | yes | unless (5) holds |
//! | [`Decays`](GrowthVerdict::Decays) | s_L + a_L <= DECAY (s_M - a_M) | no | no |
//! | [`BelowResolution`](GrowthVerdict::BelowResolution) | otherwise | no | no |
//!
//! DECAY = 1/2: a run decays when its deviation at least halves from the middle third of the
//! horizon to the last. A decay slower than that (a time constant above H / (3 ln 2), 38 s
//! for the seed's 80 s) or none at all, a constant offset, a bounded oscillation, a slow
//! creep, is "no decay": the run shows nothing settling. (A certified run's transient decays
//! like e^{-lambda_hat t}, by e^{-lambda_hat H / 3} over a third: 5.6e-4 for the seed.)
//!
//! `Grows` and `NoDecay` are claims about the true deviation only when they hold beyond the
//! allowances; `Decays` likewise. When the allowances cannot separate the two sups the run
//! says so (`BelowResolution`) and claims neither. A deviation that does not decay, or still
//! grows, under a bound (5) that holds stays within what is certified: the bound only decays
//! from b(0), and a persistent residual w_i leaves a deviation that does not decay (the term
//! gamma W), a short horizon a transient still rising. So `Grows` and `NoDecay` fail a run
//! only when (5) does not hold or does not apply ([`GrowthVerdict::fails`]); under a bound
//! that holds they flag it. A deviation above b(0) fails whatever the bound says.

use super::sweep::{ABS_TOL, REL_TOL};

/// A run decays when the sup of its deviation over the last third of the horizon is at most
/// this fraction of the sup over the middle third (module docs).
pub const DECAY: f64 = 0.5;
use crate::interval::{add_up, mul_down, mul_up, sub_down};

/// One third of the horizon and what the deviation did in it.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Window {
    /// Start (s), included.
    pub from: f64,
    /// End (s): excluded for the middle third, included (the horizon) for the last.
    pub to: f64,
    /// sup of D(t) = max_i |x_i(t) - x_i*(t)|_2 over the sample times in the window; +inf
    /// when a deviation there was not finite (a diverged run).
    #[serde(with = "crate::json::unbounded")]
    pub sup: f64,
    /// The largest integration allowance (2-norm) at those samples; `None` without C1-C3.
    #[serde(with = "crate::json::finite_option")]
    pub allowance: Option<f64>,
}

/// The first sample at which the deviation exceeds the bound's initial value b(0) beyond the
/// allowance.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Exceedance {
    pub t: f64,
    /// max_i |x_i(t) - x_i*(t)|_p in the certificate's norm p (the left side of (5)); +inf
    /// when not finite.
    #[serde(with = "crate::json::unbounded")]
    pub deviation: f64,
    /// The integration allowance A(t) (p-norm) there.
    #[serde(with = "crate::json::unbounded")]
    pub allowance: f64,
}

/// What the deviation did over the last third of the horizon (module docs: the rule).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GrowthVerdict {
    /// A deviation exceeds the bound's initial value b(0) beyond the allowance.
    AboveBound,
    /// The last third's sup exceeds the middle third's beyond the tolerances and the
    /// allowances.
    Grows,
    /// The last third's sup is at least the middle third's beyond the allowances, but not
    /// beyond the tolerances: a deviation that does not decay.
    NoDecay,
    /// The last third's sup is below the middle third's beyond the allowances.
    Decays,
    /// Both sups, with their allowances, are at most ABS_TOL: nothing left to decay.
    Settled,
    /// The allowances cannot tell the two sups apart: neither growth nor decay is claimed.
    BelowResolution,
}

impl GrowthVerdict {
    /// The JSON `growth.verdict`: `above-bound`, `grows`, `no-decay`, `decays`, `settled` or
    /// `below-resolution`.
    pub fn as_str(self) -> &'static str {
        match self {
            GrowthVerdict::AboveBound => "above-bound",
            GrowthVerdict::Grows => "grows",
            GrowthVerdict::NoDecay => "no-decay",
            GrowthVerdict::Decays => "decays",
            GrowthVerdict::Settled => "settled",
            GrowthVerdict::BelowResolution => "below-resolution",
        }
    }

    /// `AboveBound`, `Grows` or `NoDecay`: the run is flagged.
    pub fn flagged(self) -> bool {
        matches!(
            self,
            GrowthVerdict::AboveBound | GrowthVerdict::Grows | GrowthVerdict::NoDecay
        )
    }

    /// Whether the flag is a failure of the run, given whether the bound (5) holds along it
    /// (`false` when it does not apply): `AboveBound` always, `Grows` and `NoDecay` unless
    /// the bound holds (then the certified bound, which only decays from b(0), contains the
    /// deviation: a transient still rising when the horizon ends, or a persistent residual;
    /// the flag stays), the others never.
    pub fn fails(self, bound_holds: bool) -> bool {
        match self {
            GrowthVerdict::AboveBound => true,
            GrowthVerdict::Grows | GrowthVerdict::NoDecay => !bound_holds,
            GrowthVerdict::Decays | GrowthVerdict::Settled | GrowthVerdict::BelowResolution => {
                false
            }
        }
    }
}

/// The growth check of one simulation (module docs).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Growth {
    pub verdict: GrowthVerdict,
    /// [H/3, 2H/3).
    pub middle: Window,
    /// [2H/3, H].
    pub last: Window,
    /// b(0), the bound (5) at t = 0 (rounded up), when (5) applies.
    #[serde(with = "crate::json::finite_option")]
    pub initial_bound: Option<f64>,
    /// The first sample whose deviation exceeds b(0) beyond the allowance.
    pub first_exceedance: Option<Exceedance>,
}

impl Growth {
    /// A run that decayed from `middle` to `last` with no allowance and no bound (for tests of
    /// what consumes growth records).
    #[cfg(test)]
    pub(crate) fn decayed(horizon: f64, middle: f64, last: f64) -> Growth {
        let window = |from: f64, to: f64, sup: f64| Window {
            from,
            to,
            sup,
            allowance: None,
        };
        let (m, l) = (
            window(horizon / 3.0, 2.0 * horizon / 3.0, middle),
            window(2.0 * horizon / 3.0, horizon, last),
        );
        Growth {
            verdict: classify(&m, &l, false),
            middle: m,
            last: l,
            initial_bound: None,
            first_exceedance: None,
        }
    }

    /// [`GrowthVerdict::flagged`] of the verdict.
    pub fn flagged(&self) -> bool {
        self.verdict.flagged()
    }

    /// [`GrowthVerdict::fails`] of the verdict.
    pub fn fails(&self, bound_holds: bool) -> bool {
        self.verdict.fails(bound_holds)
    }
}

/// The allowance of a window for the comparisons: 0 when none is claimed, +inf when it is not
/// a number (nothing is resolved then).
fn allowance_of(w: &Window) -> f64 {
    match w.allowance {
        None => 0.0,
        Some(a) if a.is_nan() => f64::INFINITY,
        Some(a) => a,
    }
}

/// The rule of the module docs: the verdict on the middle and last thirds of the horizon,
/// given whether some deviation exceeded b(0) beyond the allowance (`above_bound`). In order:
/// - `AboveBound` when `above_bound`;
/// - `Grows` when a sup is not finite, or s_L - a_L > (s_M + a_M)(1 + REL_TOL) + ABS_TOL;
/// - `Settled` when s_M + a_M <= ABS_TOL and s_L + a_L <= ABS_TOL;
/// - `NoDecay` when s_L - a_L > DECAY (s_M + a_M);
/// - `Decays` when s_L + a_L <= DECAY (s_M - a_M);
/// - `BelowResolution` otherwise.
///
/// Each side is rounded outward (the lower ends down, the upper ends and the tolerance up),
/// so a claim of growth, of no decay or of decay holds for the exact values too. A window
/// without an allowance (`None`) counts with a = 0; a NaN allowance resolves nothing.
pub fn classify(middle: &Window, last: &Window, above_bound: bool) -> GrowthVerdict {
    if above_bound {
        return GrowthVerdict::AboveBound;
    }
    let (s_m, s_l) = (middle.sup, last.sup);
    if !s_m.is_finite() || !s_l.is_finite() {
        return GrowthVerdict::Grows;
    }
    let (a_m, a_l) = (allowance_of(middle), allowance_of(last));
    let (lo_m, hi_m) = (sub_down(s_m, a_m), add_up(s_m, a_m));
    let (lo_l, hi_l) = (sub_down(s_l, a_l), add_up(s_l, a_l));
    let limit = add_up(add_up(hi_m, mul_up(hi_m, REL_TOL)), ABS_TOL);
    if lo_l > limit {
        GrowthVerdict::Grows
    } else if hi_m <= ABS_TOL && hi_l <= ABS_TOL {
        GrowthVerdict::Settled
    } else if lo_l > mul_up(hi_m, DECAY) {
        GrowthVerdict::NoDecay
    } else if hi_l <= mul_down(lo_m, DECAY) {
        GrowthVerdict::Decays
    } else {
        GrowthVerdict::BelowResolution
    }
}

/// The sup and the largest allowance (p-norm) of the samples in one window so far.
#[derive(Clone, Copy, Default)]
struct Tally {
    sup: f64,
    allowance: f64,
}

impl Tally {
    fn add(&mut self, d: f64, allowance: f64) {
        // A NaN deviation is a diverged run: +inf, which dominates every sup.
        let d = if d.is_nan() { f64::INFINITY } else { d };
        self.sup = self.sup.max(d);
        let a = if allowance.is_nan() {
            f64::INFINITY
        } else {
            allowance
        };
        self.allowance = self.allowance.max(a);
    }
}

/// What the simulation's recorder keeps for the growth check, updated at every sample.
pub(super) struct GrowthRecorder {
    horizon: f64,
    /// H/3 and 2H/3.
    thirds: (f64, f64),
    middle: Tally,
    last: Tally,
    initial_bound: Option<f64>,
    first_exceedance: Option<Exceedance>,
}

impl GrowthRecorder {
    /// For a horizon H, with b(0) when the bound (5) applies.
    pub(super) fn new(horizon: f64, initial_bound: Option<f64>) -> GrowthRecorder {
        GrowthRecorder {
            horizon,
            thirds: (horizon / 3.0, 2.0 * horizon / 3.0),
            middle: Tally::default(),
            last: Tally::default(),
            initial_bound,
            first_exceedance: None,
        }
    }

    /// One sample at t: D(t) = max_i |x_i - x_i*|_2 (`d2`), max_i |x_i - x_i*|_p (`dp`) and
    /// the allowance A(t) in the p-norm (`None` without C1-C3).
    pub(super) fn observe(&mut self, t: f64, d2: f64, dp: f64, allowance: Option<f64>) {
        let a = allowance.unwrap_or(0.0);
        if t >= self.thirds.1 {
            self.last.add(d2, a);
        } else if t >= self.thirds.0 {
            self.middle.add(d2, a);
        }
        if let (Some(b0), None) = (self.initial_bound, &self.first_exceedance) {
            if dp.is_nan() || a.is_nan() || sub_down(dp, a) > b0 {
                self.first_exceedance = Some(Exceedance {
                    t,
                    deviation: if dp.is_nan() { f64::INFINITY } else { dp },
                    allowance: a,
                });
            }
        }
    }

    /// The check, with the allowances taken to the 2-norm by the factor `to_two`
    /// (|v|_2 <= to_two |v|_p) when the run `certified` (C1-C3 hold: it has an allowance).
    pub(super) fn finish(self, to_two: f64, certified: bool) -> Growth {
        let window = |from: f64, to: f64, t: Tally| Window {
            from,
            to,
            sup: t.sup,
            allowance: certified.then(|| mul_up(t.allowance, to_two)),
        };
        let middle = window(self.thirds.0, self.thirds.1, self.middle);
        let last = window(self.thirds.1, self.horizon, self.last);
        let verdict = classify(&middle, &last, self.first_exceedance.is_some());
        Growth {
            verdict,
            middle,
            last,
            initial_bound: self.initial_bound,
            first_exceedance: self.first_exceedance,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn w(sup: f64, allowance: Option<f64>) -> Window {
        Window {
            from: 0.0,
            to: 1.0,
            sup,
            allowance,
        }
    }

    fn v(middle: (f64, f64), last: (f64, f64)) -> GrowthVerdict {
        classify(
            &w(middle.0, Some(middle.1)),
            &w(last.0, Some(last.1)),
            false,
        )
    }

    /// The growth limit s_M (1 + REL_TOL) + ABS_TOL of a middle third without allowance,
    /// rounded up as the rule rounds it: the boundary itself.
    fn limit(s: f64) -> f64 {
        add_up(add_up(s, mul_up(s, REL_TOL)), ABS_TOL)
    }

    #[test]
    fn a_deviation_above_the_initial_bound_is_above_bound_whatever_the_thirds_do() {
        let m = w(1.0, Some(0.0));
        let l = w(1e-3, Some(0.0));
        assert_eq!(classify(&m, &l, true), GrowthVerdict::AboveBound);
        assert_eq!(classify(&m, &l, false), GrowthVerdict::Decays);
        let s = w(0.0, Some(0.0));
        assert_eq!(classify(&s, &s, true), GrowthVerdict::AboveBound);
    }

    #[test]
    fn growth_beyond_the_tolerances_and_allowances_is_grows() {
        assert_eq!(v((1.0, 0.0), (2.0, 0.0)), GrowthVerdict::Grows);
        // 1e-2 + 1e-4 against at least 2e-2 - 1e-4.
        assert_eq!(v((1e-2, 1e-4), (2e-2, 1e-4)), GrowthVerdict::Grows);
        // The same sups with allowances that cover the difference: growth is not resolved,
        // but the deviation certainly does not halve.
        assert_eq!(v((1e-2, 6e-3), (2e-2, 6e-3)), GrowthVerdict::NoDecay);
    }

    #[test]
    fn growth_at_the_limit_is_no_decay_just_beyond_it_grows() {
        for s in [1.0, 3.4, 1e-6, 7e-12] {
            // The boundary is not growth; one part in 1e12 beyond it is.
            assert_eq!(v((s, 0.0), (limit(s), 0.0)), GrowthVerdict::NoDecay, "{s}");
            let beyond = limit(s) * (1.0 + 1e-12);
            assert_eq!(v((s, 0.0), (beyond, 0.0)), GrowthVerdict::Grows, "{s}");
        }
        // The relative tolerance: 0.05% more is flat, 0.2% more grows.
        assert_eq!(v((1.0, 0.0), (1.0005, 0.0)), GrowthVerdict::NoDecay);
        assert_eq!(v((1.0, 0.0), (1.002, 0.0)), GrowthVerdict::Grows);
        // The absolute tolerance: 1e-6 (1 + 1e-3) = 1.001e-6 is exceeded by 1.0015e-6, but
        // not by more than 1e-9.
        assert_eq!(v((1e-6, 0.0), (1.0015e-6, 0.0)), GrowthVerdict::NoDecay);
        assert_eq!(v((1e-6, 0.0), (1.0025e-6, 0.0)), GrowthVerdict::Grows);
        // On a middle third that is 0: up to 1e-9 has settled, beyond it grows.
        assert_eq!(v((0.0, 0.0), (0.9e-9, 0.0)), GrowthVerdict::Settled);
        assert_eq!(v((0.0, 0.0), (1.1e-9, 0.0)), GrowthVerdict::Grows);
        // Both allowances count: (1 + 0.25)(1 + 1e-3) + 1e-9 = 1.25125..., against
        // s_L - 0.25.
        assert_eq!(v((1.0, 0.25), (1.5012, 0.25)), GrowthVerdict::NoDecay);
        assert_eq!(v((1.0, 0.25), (1.5013, 0.25)), GrowthVerdict::Grows);
        assert_eq!(v((1.0, 0.0), (1.5012, 0.0)), GrowthVerdict::Grows);
    }

    #[test]
    fn a_deviation_that_does_not_halve_is_no_decay() {
        assert_eq!(v((1.0, 0.0), (1.0, 0.0)), GrowthVerdict::NoDecay);
        assert_eq!(v((1.0, 0.0), (0.6, 0.0)), GrowthVerdict::NoDecay);
        // s_L - a_L = DECAY (s_M + a_M) exactly (0.625 = 1.25 / 2): not beyond it, and not a
        // decay either.
        assert_eq!(
            v((1.0, 0.25), (0.875, 0.25)),
            GrowthVerdict::BelowResolution
        );
        assert_eq!(
            v((1.0, 0.25), (0.875f64.next_up(), 0.25)),
            GrowthVerdict::NoDecay
        );
        // Growth the allowances cannot resolve is still resolved as no decay.
        assert_eq!(v((1e-6, 1e-7), (1.1e-6, 1e-7)), GrowthVerdict::NoDecay);
    }

    #[test]
    fn a_halving_beyond_the_allowances_is_decays() {
        assert_eq!(v((1.0, 0.0), (0.5, 0.0)), GrowthVerdict::Decays);
        // s_L + a_L = 0.75 against DECAY (s_M - a_M) = 0.375: not resolved.
        assert_eq!(v((1.0, 0.25), (0.5, 0.25)), GrowthVerdict::BelowResolution);
        // s_L + a_L = 0.375 = DECAY (s_M - a_M): a decay; one ulp more is not resolved.
        assert_eq!(v((1.0, 0.25), (0.125, 0.25)), GrowthVerdict::Decays);
        assert_eq!(
            v((1.0, 0.25), (0.125f64.next_up(), 0.25)),
            GrowthVerdict::BelowResolution
        );
        // Without an allowance the halving decides alone.
        assert_eq!(
            classify(&w(1.0, None), &w(0.5, None), false),
            GrowthVerdict::Decays
        );
        assert_eq!(
            classify(&w(1.0, None), &w(0.5f64.next_up(), None), false),
            GrowthVerdict::NoDecay
        );
    }

    #[test]
    fn deviations_within_abs_tol_with_their_allowances_are_settled() {
        assert_eq!(v((0.0, 0.0), (0.0, 0.0)), GrowthVerdict::Settled);
        assert_eq!(v((4e-10, 5e-10), (5e-10, 4e-10)), GrowthVerdict::Settled);
        // 1e-9 exactly with the allowance is settled; beyond it is not.
        assert_eq!(v((1e-9, 0.0), (0.0, 1e-9)), GrowthVerdict::Settled);
        assert_eq!(
            v((1e-9, 0.0), (1e-9f64.next_up(), 0.0)),
            GrowthVerdict::NoDecay
        );
        assert_eq!(v((1e-9, 1e-10), (0.0, 0.0)), GrowthVerdict::Decays);
    }

    #[test]
    fn sups_within_each_others_allowance_are_below_resolution() {
        // Halving, but not beyond the allowances.
        assert_eq!(
            v((1e-6, 2e-7), (0.5e-6, 2e-7)),
            GrowthVerdict::BelowResolution
        );
        // Increasing, but by less than the allowances.
        assert_eq!(
            v((1e-6, 1e-6), (1.1e-6, 1e-6)),
            GrowthVerdict::BelowResolution
        );
        // A NaN allowance resolves nothing.
        assert_eq!(
            classify(&w(1.0, Some(f64::NAN)), &w(0.5, Some(0.0)), false),
            GrowthVerdict::BelowResolution
        );
    }

    #[test]
    fn a_deviation_that_is_not_finite_grows() {
        for (m, l) in [(1.0, f64::INFINITY), (f64::INFINITY, 1.0), (1.0, f64::NAN)] {
            assert_eq!(v((m, 0.0), (l, 0.0)), GrowthVerdict::Grows, "{m} {l}");
        }
    }

    #[test]
    fn flags_and_failures_follow_the_verdict_and_the_bound() {
        use GrowthVerdict::*;
        for (verdict, flagged, fails_holding, fails_otherwise) in [
            (AboveBound, true, true, true),
            (Grows, true, false, true),
            (NoDecay, true, false, true),
            (Decays, false, false, false),
            (Settled, false, false, false),
            (BelowResolution, false, false, false),
        ] {
            assert_eq!(verdict.flagged(), flagged, "{verdict:?}");
            assert_eq!(verdict.fails(true), fails_holding, "{verdict:?}");
            assert_eq!(verdict.fails(false), fails_otherwise, "{verdict:?}");
            let json = serde_json::to_value(verdict).unwrap();
            assert_eq!(json, verdict.as_str());
        }
    }

    #[test]
    fn the_recorder_splits_the_horizon_in_thirds_and_finds_the_first_exceedance() {
        // H = 3: the middle third is [1, 2), the last [2, 3].
        let mut r = GrowthRecorder::new(3.0, Some(1.0));
        for (t, d2, dp, a) in [
            (0.0, 5.0, 0.5, 0.0),  // first third: not in a window
            (1.0, 2.0, 0.9, 0.1),  // middle
            (1.5, 3.0, 1.05, 0.1), // middle; 1.05 - 0.1 <= 1: not an exceedance
            (2.0, 1.0, 1.25, 0.2), // last (2H/3 belongs to it); 1.25 - 0.2 > 1
            (3.0, 0.5, 2.0, 0.3),  // last; a later exceedance
        ] {
            r.observe(t, d2, dp, Some(a));
        }
        let g = r.finish(2.0, true);
        assert_eq!((g.middle.from, g.middle.to, g.middle.sup), (1.0, 2.0, 3.0));
        assert_eq!((g.last.from, g.last.to, g.last.sup), (2.0, 3.0, 1.0));
        assert_eq!(g.middle.allowance, Some(0.2));
        assert_eq!(g.last.allowance, Some(0.6));
        assert_eq!(g.initial_bound, Some(1.0));
        let e = g.first_exceedance.as_ref().expect("exceeded at t = 2");
        assert_eq!((e.t, e.deviation, e.allowance), (2.0, 1.25, 0.2));
        assert_eq!(g.verdict, GrowthVerdict::AboveBound);
        // The same samples without the bound: the last third decays beyond the allowances.
        let mut r = GrowthRecorder::new(3.0, None);
        r.observe(1.5, 3.0, 1.05, Some(0.1));
        r.observe(2.5, 1.0, 1.05, Some(0.1));
        let g = r.finish(1.0, true);
        assert_eq!(g.verdict, GrowthVerdict::Decays);
        assert_eq!(g.first_exceedance, None);
        // Uncertified: no allowance is claimed.
        let g = GrowthRecorder::new(3.0, None).finish(1.0, false);
        assert_eq!((g.middle.allowance, g.last.allowance), (None, None));
        assert_eq!(g.verdict, GrowthVerdict::Settled);
    }

    #[test]
    fn a_nan_deviation_is_an_exceedance_and_an_infinite_sup() {
        let mut r = GrowthRecorder::new(3.0, Some(1.0));
        r.observe(2.5, f64::NAN, f64::NAN, Some(0.0));
        let g = r.finish(1.0, true);
        assert_eq!(g.last.sup, f64::INFINITY);
        assert_eq!(g.first_exceedance.as_ref().map(|e| e.t), Some(2.5));
        assert_eq!(g.verdict, GrowthVerdict::AboveBound);
    }

    #[test]
    fn the_growth_round_trips_through_json_with_null_for_infinity() {
        let g = Growth {
            verdict: GrowthVerdict::Grows,
            middle: w(1.0, Some(1e-9)),
            last: w(f64::INFINITY, None),
            initial_bound: None,
            first_exceedance: None,
        };
        let j = serde_json::to_value(&g).unwrap();
        assert_eq!(j["verdict"], "grows");
        assert_eq!(j["last"]["sup"], serde_json::Value::Null);
        assert_eq!(j["last"]["allowance"], serde_json::Value::Null);
        assert_eq!(j["initial_bound"], serde_json::Value::Null);
        let back: Growth = serde_json::from_value(j).unwrap();
        assert_eq!(back, g);
    }
}
