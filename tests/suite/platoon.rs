//! The platoon (`examples/platoon.toml`, certified) and the amplifying string
//! (`examples/platoon-amplifying.toml`, not certified) through the real binary, against an
//! independent fixed-step reference written here from DESIGN.md's model, not from the
//! library's model or integrator: the certified platoon's per-vehicle maxima agree with it to
//! 1e-5 and decrease along the string; the amplifying string's grow, on both, and `certify`
//! refuses it on C3.
//!
//! # The reference
//!
//! DESIGN.md's model with n = 1, q = 2, no instant gains (b = 0), every vehicle hearing the
//! leader (l_i = 1) and the hand-position dynamics f_i = v_l. The leader moves as
//! x_l = v_l t and the desired positions are x_i* = v_l t + p_i*, so delta_li = -p_i* and
//! delta_ji = p_j* - p_i*. In the deviations e_i = x_i - x_i* the leader term
//! a_k (x_l - x_i - delta_li) is -a_k e_i, psi's argument x_j - x_i - delta_ji is e_j - e_i, and
//! x_i' - x_i*' = x_i' - v_l cancels f_i:
//!
//! ```text
//! e_i'    = -a_0 e_i + c_0 S_i(t - tau) + r_{i,1} + d_i(t)
//! r_{i,1}' = -a_1 e_i + c_1 S_i(t - tau) + r_{i,2}
//! r_{i,2}' = -a_2 e_i + c_2 S_i(t - tau)
//! S_i(s)  = sum_{j in N_i} psi(e_j(s) - e_i(s)),   N_i = {i - 1, i + 1} on the path
//! ```
//!
//! (the path's vehicle i hears the ones just ahead and behind; the lead vehicle 0 and the last
//! one hear one neighbour). The history is DESIGN.md's and the seed's: every vehicle at its
//! desired position and every layer at zero, e_i(s) = r_{i,k}(s) = 0 for s <= 0; d_i is
//! applied from t = 0. Working in deviations rather than positions is what makes the
//! comparison possible at all: at 25 m/s the positions reach 2000 m, whose rounding,
//! 2000 eps ~ 4e-13 m at each of 8000 steps, would swamp 1e-5 of the fifth vehicle's 6e-8 m
//! peak.
//!
//! Classical RK4 with h = tau / m: tau is a whole number of steps, so the delayed state at a
//! step's start and end is a stored grid value, exactly; the midpoint stage needs the delayed
//! state half a step off the grid, taken from the cubic Hermite interpolant of that past step
//! (stored values and derivatives at its ends), whose error h^4/384 max|e''''| keeps RK4's
//! order 4. The grid is aligned with the breakpoints t = k tau, where the solution loses
//! smoothness (e' jumps at t = 0 where d_0 switches on), so every step lies within one smooth
//! piece. The sup over t is taken over the same Hermite interpolant on every step (endpoints
//! and the roots of its quadratic derivative): sampling the grid alone would be off by
//! O(h^2) near a peak, the interpolant by O(h^4).

use crate::util::cli;
use crate::util::load;

/// A path of vehicles, all hearing the leader, with the protocol of DESIGN.md's model in one
/// dimension, q = 2 layers, psi(x) = tanh(k x), one disturbed vehicle: the numbers the test
/// writes down itself (and checks against the example file, [`Platoon::matches`]).
struct Platoon {
    vehicles: usize,
    /// a_0, a_1, a_2.
    leader: [f64; 3],
    /// c_0, c_1, c_2.
    delayed: [f64; 3],
    /// k of psi(x) = tanh(k x), and psi's text in the spec.
    slope: f64,
    coupling_text: &'static str,
    delay: f64,
    horizon: f64,
    disturbed: usize,
    /// dbar_0, dbar_1 of the disturbed vehicle.
    polynomial: [f64; 2],
    /// w(t) of the disturbed vehicle, in closed form, and its text in the spec.
    residual: fn(f64) -> f64,
    residual_text: &'static str,
}

/// The seed's gains and protocol on a 20-vehicle path (`examples/platoon.toml`).
fn platoon() -> Platoon {
    Platoon {
        vehicles: 20,
        leader: [1.4342, 1.536, 0.4937],
        delayed: [0.321, 0.436, 0.213],
        slope: 0.1,
        coupling_text: "tanh(0.1*x)",
        delay: 0.33,
        horizon: 80.0,
        disturbed: 0,
        polynomial: [0.07, 0.02],
        residual: |t| 0.05 * t.sin() * (-0.3 * t).exp(),
        residual_text: "0.05*sin(t)*exp(-0.3*t)",
    }
}

/// `examples/platoon-amplifying.toml`: the same platoon with the seed's delayed gains four
/// times over and psi(x) = tanh(x).
fn amplifying() -> Platoon {
    Platoon {
        delayed: [1.284, 1.744, 0.852],
        slope: 1.0,
        coupling_text: "tanh(x)",
        ..platoon()
    }
}

impl Platoon {
    /// Asserts that the example at `path` describes this platoon: the same topology, gains,
    /// delay, coupling, disturbance and horizon, so the reference and the file cannot drift
    /// apart silently.
    fn matches(&self, path: &str) {
        use scalecert::spec::{AgentModel, Delay, LeaderLinks, TopologyKind};
        let spec = load(path, &[]);
        assert_eq!(spec.dimension, 1, "{path}: dimension");
        assert_eq!(
            spec.topology.kind,
            TopologyKind::Path {
                agents: self.vehicles
            },
            "{path}: topology"
        );
        assert_eq!(
            spec.topology.leader,
            LeaderLinks::All,
            "{path}: leader links"
        );
        assert_eq!(spec.agent, AgentModel::HandPosition, "{path}: agent model");
        let p = &spec.protocol;
        assert_eq!(p.layers, 2, "{path}: layers");
        same(path, "leader gains", &p.leader_gains, &self.leader);
        same(path, "delayed gains", &p.delayed_gains, &self.delayed);
        same(path, "instant gains", &p.instant_gains, &[0.0; 3]);
        match p.delay {
            Delay::Constant(tau) => same(path, "delay", &[tau], &[self.delay]),
            Delay::Varying { .. } => panic!("{path}: a constant delay"),
        }
        assert_eq!(
            p.coupling.to_string(),
            self.coupling_text,
            "{path}: coupling"
        );
        assert_eq!(spec.disturbances.len(), 1, "{path}: one disturbance");
        let d = &spec.disturbances[0];
        assert_eq!(d.agent, self.disturbed, "{path}: disturbed vehicle");
        let poly: Vec<f64> = d.polynomial.iter().flatten().copied().collect();
        assert_eq!(d.polynomial.len(), 2, "{path}: dbar_0, dbar_1");
        same(path, "polynomial part", &poly, &self.polynomial);
        assert_eq!(d.residual.len(), 1, "{path}: residual");
        assert_eq!(
            d.residual[0].to_string(),
            self.residual_text,
            "{path}: residual"
        );
        same(path, "horizon", &[spec.simulation.horizon], &[self.horizon]);
    }

    /// d_i(t) for t >= 0.
    fn disturbance(&self, i: usize, t: f64) -> f64 {
        if i == self.disturbed {
            self.polynomial[0] + self.polynomial[1] * t + (self.residual)(t)
        } else {
            0.0
        }
    }

    /// dy = f(t, y, z) with y = [e_i, r_{i,1}, r_{i,2}] per vehicle and z the e_i at t - tau.
    fn rhs(&self, t: f64, y: &[f64], z: &[f64], dy: &mut [f64]) {
        let n = self.vehicles;
        let psi = |v: f64| (self.slope * v).tanh();
        for i in 0..n {
            let mut s = 0.0;
            if i > 0 {
                s += psi(z[i - 1] - z[i]);
            }
            if i + 1 < n {
                s += psi(z[i + 1] - z[i]);
            }
            let (e, r1, r2) = (y[3 * i], y[3 * i + 1], y[3 * i + 2]);
            let [a0, a1, a2] = self.leader;
            let [c0, c1, c2] = self.delayed;
            dy[3 * i] = -a0 * e + c0 * s + r1 + self.disturbance(i, t);
            dy[3 * i + 1] = -a1 * e + c1 * s + r2;
            dy[3 * i + 2] = -a2 * e + c2 * s;
        }
    }

    /// Classical RK4 with h = tau / m over [0, horizon] (a whole number of steps), returning
    /// sup_t |e_i(t)| per vehicle.
    fn reference(&self, m: usize) -> Vec<f64> {
        let n = self.vehicles;
        let dim = 3 * n;
        let h = self.delay / m as f64;
        let steps = (self.horizon / h).round() as usize;
        assert!(
            (steps as f64 * h - self.horizon).abs() < 1e-9,
            "the horizon is a whole number of steps"
        );
        // e_i and e_i' at every grid point t_k = k h, k = 0..=steps.
        let mut e_grid: Vec<Vec<f64>> = Vec::with_capacity(steps + 1);
        let mut de_grid: Vec<Vec<f64>> = Vec::with_capacity(steps + 1);
        // e at t_k - tau + theta h, theta in {0, 1/2, 1}: grid index k - m (+1), Hermite in
        // between; zero history before t = 0.
        let delayed = |e_grid: &[Vec<f64>], de_grid: &[Vec<f64>], k: usize, half: u8| {
            let zero = vec![0.0; n];
            if k < m {
                // [t_k - tau, t_{k+1} - tau] lies in the history (up to t = 0, e = 0 there).
                return zero;
            }
            let j = k - m;
            match half {
                0 => e_grid[j].clone(),
                2 => e_grid[j + 1].clone(),
                _ => (0..n)
                    .map(|i| {
                        (e_grid[j][i] + e_grid[j + 1][i]) / 2.0
                            + h * (de_grid[j][i] - de_grid[j + 1][i]) / 8.0
                    })
                    .collect(),
            }
        };
        let mut y = vec![0.0; dim];
        let mut k1 = vec![0.0; dim];
        let (mut k2, mut k3, mut k4) = (vec![0.0; dim], vec![0.0; dim], vec![0.0; dim]);
        let mut tmp = vec![0.0; dim];
        let mut max = vec![0.0_f64; n];
        for k in 0..=steps {
            let t = k as f64 * h;
            let z0 = delayed(&e_grid, &de_grid, k, 0);
            self.rhs(t, &y, &z0, &mut k1);
            e_grid.push((0..n).map(|i| y[3 * i]).collect());
            de_grid.push((0..n).map(|i| k1[3 * i]).collect());
            if k > 0 {
                hermite_sup(
                    &e_grid[k - 1],
                    &de_grid[k - 1],
                    &e_grid[k],
                    &de_grid[k],
                    h,
                    &mut max,
                );
            }
            if k == steps {
                break;
            }
            // The midpoint and end stages read e_grid[k - m + 1] and de_grid[k - m + 1],
            // stored already (m >= 1).
            let zh = delayed(&e_grid, &de_grid, k, 1);
            let z1 = delayed(&e_grid, &de_grid, k, 2);
            axpy(&y, 0.5 * h, &k1, &mut tmp);
            self.rhs(t + 0.5 * h, &tmp, &zh, &mut k2);
            axpy(&y, 0.5 * h, &k2, &mut tmp);
            self.rhs(t + 0.5 * h, &tmp, &zh, &mut k3);
            axpy(&y, h, &k3, &mut tmp);
            self.rhs(t + h, &tmp, &z1, &mut k4);
            for c in 0..dim {
                y[c] += h / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c]);
            }
        }
        max
    }
}

/// The spec's numbers are the test's, bit for bit: both are the same decimals read by a
/// correctly rounding parser.
fn same(path: &str, what: &str, got: &[f64], want: &[f64]) {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(
        bits(got),
        bits(want),
        "{path}: {what} {got:?}, the test has {want:?}"
    );
}

/// out = y + s k.
fn axpy(y: &[f64], s: f64, k: &[f64], out: &mut [f64]) {
    for ((o, y), k) in out.iter_mut().zip(y).zip(k) {
        *o = y + s * k;
    }
}

/// Raises `max[i]` to sup |p_i| over one step of length h, p_i the cubic Hermite interpolant of
/// (e0, de0) and (e1, de1): its values at both ends and at the roots in (0, 1) of p'(s), a
/// quadratic in s = (t - t_k)/h.
fn hermite_sup(e0: &[f64], de0: &[f64], e1: &[f64], de1: &[f64], h: f64, max: &mut [f64]) {
    for i in 0..max.len() {
        let (y0, y1, m0, m1) = (e0[i], e1[i], h * de0[i], h * de1[i]);
        // p(s) = y0 + m0 s + (3(y1 - y0) - 2 m0 - m1) s^2 + (2(y0 - y1) + m0 + m1) s^3.
        let c2 = 3.0 * (y1 - y0) - 2.0 * m0 - m1;
        let c3 = 2.0 * (y0 - y1) + m0 + m1;
        let p = |s: f64| y0 + s * (m0 + s * (c2 + s * c3));
        let mut best = y0.abs().max(y1.abs());
        // p'(s) = m0 + 2 c2 s + 3 c3 s^2.
        let (qa, qb, qc) = (3.0 * c3, 2.0 * c2, m0);
        let mut roots = Vec::with_capacity(2);
        if qa.abs() > 1e-300 {
            let disc = qb * qb - 4.0 * qa * qc;
            if disc >= 0.0 {
                let sq = disc.sqrt();
                roots.push((-qb + sq) / (2.0 * qa));
                roots.push((-qb - sq) / (2.0 * qa));
            }
        } else if qb.abs() > 1e-300 {
            roots.push(-qc / qb);
        }
        for s in roots {
            if s > 0.0 && s < 1.0 {
                best = best.max(p(s).abs());
            }
        }
        max[i] = max[i].max(best);
    }
}

/// `scalecert simulate PATH --json`'s max_deviation and max_deviation_resolution (`None` for
/// a run without C1-C3, which claims no resolution).
fn simulated(path: &str, code: i32) -> (Vec<f64>, Option<f64>) {
    let (out, _) = cli::run(&["simulate", path, "--json"], code);
    let v: serde_json::Value = serde_json::from_str(&out).expect("one JSON object");
    let max = v["max_deviation"]
        .as_array()
        .expect("max_deviation")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect();
    (max, v["max_deviation_resolution"].as_f64())
}

/// Asserts that the first `count` of `got` agree with the reference `want` to `tol`
/// relative; `what` names an entry in the message (`vehicle`, `distance`).
fn agree(what: &str, got: &[f64], want: &[f64], count: usize, tol: f64) {
    for i in 0..count {
        let rel = relative(got[i], want[i]);
        assert!(
            rel < tol,
            "{what} {i}: simulated {:e}, reference {:e} (relative {rel:e})",
            got[i],
            want[i]
        );
    }
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The reference at h = tau / m, its error estimated against h/2 and asserted below `budget`
/// relative on the first `count` vehicles: at order 4 the coarse run's error is 16/15 of the
/// difference of the two (Richardson), the order being measured in
/// [`the_reference_converges_at_fourth_order`].
fn reference_within(p: &Platoon, m: usize, budget: f64, count: usize) -> Vec<f64> {
    let coarse = p.reference(m);
    let fine = p.reference(2 * m);
    for i in 0..count {
        let error = 16.0 / 15.0 * relative(coarse[i], fine[i]);
        assert!(
            error < budget,
            "vehicle {i}: reference at h = tau/{m} off by {error:e} relative, {budget:e} wanted"
        );
    }
    coarse
}

/// RK4's order, measured on both examples: the maxima at h = tau/11, tau/22, tau/44 differ
/// by ratios near 2^4 = 16 (13 to 23 measured; the sup's location moves with h, so the ratio
/// is not exactly 16). A reference read from a wrong grid point (the delay off by a step),
/// or a midpoint stage that misses the delayed state, would drop to order 1 or 2, ratios 2 or 4.
#[test]
fn the_reference_converges_at_fourth_order() {
    // 79.2 s = 240 tau: a whole number of steps for every h.
    for (name, p) in [("platoon", platoon()), ("amplifying", amplifying())] {
        let p = Platoon { horizon: 79.2, ..p };
        let [a, b, c] = [11, 22, 44].map(|m| p.reference(m));
        for i in 0..5 {
            let ratio = (a[i] - b[i]) / (b[i] - c[i]);
            assert!(
                (8.0..=32.0).contains(&ratio),
                "{name}, vehicle {i}: error ratio {ratio} between halvings of h, 16 expected"
            );
        }
    }
}

/// The certified platoon: `simulate --json`'s per-vehicle maxima against the reference, on
/// the first five vehicles (peaks 0.044 m down to 6.1e-8 m), to 1e-5 relative.
///
/// The tolerance. The reference: RK4 at h = tau/33 = 0.01 s, its error (h^4 ~ 1e-8 times the
/// solution's fourth derivative, and the Hermite sup's of the same order) estimated against
/// h/2 and asserted below 1e-8 relative (2e-10 measured). The simulation: DOPRI5 at the
/// spec's rtol 1e-8 (atol 1e-11), its sup taken on its continuous extension. The deviations
/// stay in tanh's linear range and every vehicle's error is driven by its neighbours' errors
/// through the same coupling as its deviation by theirs, so the error is relative per vehicle:
/// rtol times the contraction's gain kappa ~ 5 and the few dozen steps not yet damped, ~1e-6
/// at most (2e-9 to 4e-9 measured). 1e-5 leaves a factor 10 over that, and is 76 to 460 times
/// below what a delay of 0.30 s instead of 0.33 s changes
/// ([`platoon_comparison_tells_a_delay_of_0_30_from_0_33`]). The run's own
/// `max_deviation_resolution` (2.7e-7 m) is an absolute allowance for the largest deviation,
/// over the run and over all vehicles: it promises 6e-6 relative on the lead vehicle and
/// nothing on the fourth and fifth (whose peaks lie below it), so it is checked as what it
/// claims, an absolute bound on every vehicle's error, not used as the tolerance.
#[test]
fn platoon_simulation_matches_the_reference() {
    let p = platoon();
    p.matches("examples/platoon.toml");
    let (sim, resolution) = simulated("examples/platoon.toml", 0);
    let resolution = resolution.expect("certified: a resolution");
    assert_eq!(sim.len(), p.vehicles);
    let r = reference_within(&p, 33, 1e-8, 5);
    agree("vehicle", &sim, &r, 5, 1e-5);
    for i in 0..p.vehicles {
        assert!(
            (sim[i] - r[i]).abs() <= resolution + 1e-8 * r[i],
            "vehicle {i}: simulated {:e}, reference {:e}, beyond the resolution {resolution:e}",
            sim[i],
            r[i]
        );
    }
    // Not amplified: each of the first five vehicles peaks below the one ahead (by a factor
    // of about 30 per vehicle; 1e-3 is above what either run could blur).
    for i in 1..5 {
        assert!(
            r[i] < r[i - 1] * (1.0 - 1e-3),
            "vehicle {i} peaks at {:e}, not below vehicle {} at {:e}",
            r[i],
            i - 1,
            r[i - 1]
        );
    }
}

/// The comparison above can fail: the same reference with the delay 0.30 s (h = 0.01 s again,
/// 30 steps) is more than 1e-4 away from the simulation on each of the first five vehicles,
/// ten times the tolerance (7.6e-4 on the lead vehicle, up to 4.6e-3 on the fifth, measured).
#[test]
fn platoon_comparison_tells_a_delay_of_0_30_from_0_33() {
    let p = Platoon {
        delay: 0.30,
        ..platoon()
    };
    let (sim, _) = simulated("examples/platoon.toml", 0);
    let r = p.reference(30);
    for i in 0..5 {
        let rel = relative(sim[i], r[i]);
        assert!(
            rel > 1e-4,
            "vehicle {i}: tau = 0.30 gives {:e}, the simulation (tau = 0.33) {:e}: relative {rel:e}",
            r[i],
            sim[i]
        );
    }
}

/// The amplifying string grows along the first vehicles, on the independent reference and in
/// `simulate --json`: each of the first five vehicles peaks at least 5% above the one ahead of
/// it (by 2.7, 1.4, 1.15 and 1.06 times, measured), the fifth at over four times the lead
/// vehicle's peak. The reference's error at h = tau/33 is asserted below 1e-6 relative, so the
/// growth is four orders of magnitude above anything the integration could make up.
#[test]
fn amplifying_string_grows_along_the_reference_and_the_simulation() {
    let p = amplifying();
    p.matches("examples/platoon-amplifying.toml");
    let r = reference_within(&p, 33, 1e-6, 5);
    // Not certified: simulate exits 1 and claims no resolution.
    let (sim, resolution) = simulated("examples/platoon-amplifying.toml", 1);
    assert_eq!(resolution, None, "no allowance without C1-C3");
    for (what, m) in [("reference", &r), ("simulation", &sim)] {
        for i in 1..5 {
            assert!(
                m[i] > 1.05 * m[i - 1],
                "{what}: vehicle {i} peaks at {:e}, not 5% above vehicle {} at {:e}",
                m[i],
                i - 1,
                m[i - 1]
            );
        }
        assert!(
            m[4] > 4.0 * m[0],
            "{what}: the fifth vehicle's peak {:e} against the lead's {:e}",
            m[4],
            m[0]
        );
    }
}

/// `certify` refuses the amplifying string, naming C3 (exit 1), with C2 holding; and it must:
/// whatever the transform T_i, C3 and C2 cannot meet. For the in-degree-2 class
/// (psi' up to k = 1, the two neighbours' blocks and the own one, -2 k c e_1^T)
/// C3_i = 4 k |T c|_2 |T^-T e_1|_2 >= 4 k |<T c, T^-T e_1>| = 4 k c_0 = 5.136 (Cauchy-Schwarz),
/// while -C2_i = -mu_2(T A_bar_ii T^-1) <= -(trace A_bar_ii)/3 = a_0/3 = 0.478 (mu_2 is at
/// least the spectral abscissa, which is at least the mean real part of the eigenvalues).
/// The reported sigma_under and sigma_bar must respect both bounds.
#[test]
fn amplifying_string_is_not_certified_because_c3_fails() {
    let p = amplifying();
    let (out, _) = cli::run(&["certify", "examples/platoon-amplifying.toml"], 1);
    assert!(
        out.contains("NOT CERTIFIED: C3 fails at agent 1 (in-degree 2, hears the leader)"),
        "{out}"
    );
    let (json, _) = cli::run(
        &["certify", "examples/platoon-amplifying.toml", "--json"],
        1,
    );
    let v: serde_json::Value = serde_json::from_str(&json).expect("one JSON object");
    assert_eq!(v["certified"], false);
    assert_eq!(v["verdict"]["kind"], "not_certified");
    assert_eq!(v["verdict"]["condition"], "C3");
    assert_eq!(v["conditions"]["c1"]["holds"], true);
    assert_eq!(v["conditions"]["c2"]["holds"], true);
    assert_eq!(v["conditions"]["c3"]["holds"], false);
    let sigma_under = v["sigma_under"].as_f64().expect("sigma_under");
    let sigma_bar = v["sigma_bar"].as_f64().expect("sigma_bar");
    let c3_floor = 4.0 * p.slope * p.delayed[0];
    let sigma_bar_ceiling = p.leader[0] / 3.0;
    assert!(
        sigma_under >= c3_floor,
        "sigma_under {sigma_under} below 4 k c_0 = {c3_floor}"
    );
    assert!(
        sigma_bar <= sigma_bar_ceiling,
        "sigma_bar {sigma_bar} above a_0/3 = {sigma_bar_ceiling}"
    );
    assert!(c3_floor > sigma_bar_ceiling, "no transform can certify");
}

/// The amplifying string's maxima against the reference (h = tau/66, error below 1e-7
/// relative), to 1e-5 relative on the first ten vehicles, as for the certified platoon (the
/// oscillation stays in tanh's range where the runs agree to 2e-8 once the simulator locates
/// every peak). This test found that the recorder (src/sim/run.rs, `Recorder::step`) located
/// a peak between samples only when the step's largest sample reached the running maximum:
/// this oscillation's peaks (period 0.65 s) grow by about 1.5e-4 per period near the horizon,
/// less than the 1e-3 a sample h/8 from a peak loses, so vehicles 2 and 6 came out 1.9e-4 and
/// 2.2e-4 low. The recorder now searches whenever the parabola through the largest sample and
/// its neighbours could reach the running maximum.
#[test]
fn amplifying_string_maxima_match_the_reference() {
    let p = amplifying();
    let r = reference_within(&p, 66, 1e-7, 10);
    let (sim, _) = simulated("examples/platoon-amplifying.toml", 1);
    agree("vehicle", &sim, &r, 10, 1e-5);
}

const PLATOON: &str = "examples/platoon.toml";
const AMPLIFYING: &str = "examples/platoon-amplifying.toml";

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

/// `sweep --agents` along the string: at one length (20 vehicles) vehicle d is the only agent
/// at distance d from the disturbed lead vehicle, so `per_distance_max[d]` is its maximum,
/// and the first five agree with the reference to 1e-5 relative (the tolerance of
/// [`platoon_simulation_matches_the_reference`]). Over 2..=24 vehicles each distance takes
/// the largest over the lengths, so it is at least the 20-vehicle value; the maxima decrease
/// along the string wherever the run resolves them, and the sweep says not amplified.
#[test]
fn platoon_sweep_decreases_along_the_string_and_matches_the_reference() {
    let p = platoon();
    let (one, _) = cli::run(&["sweep", PLATOON, "--agents", "20", "--json"], 0);
    let one: serde_json::Value = serde_json::from_str(&one).expect("one JSON object");
    assert_eq!(one["sizing"], "agents");
    assert_eq!(one["agents"], serde_json::json!([20]));
    let per = numbers(&one["per_distance_max"]);
    assert_eq!(per.len(), p.vehicles, "distances 0..=19 along the string");
    let r = reference_within(&p, 33, 1e-8, 5);
    agree("distance", &per, &r, 5, 1e-5);
    let (all, _) = cli::run(&["sweep", PLATOON, "--agents", "2..=24", "--json"], 0);
    let all: serde_json::Value = serde_json::from_str(&all).expect("one JSON object");
    assert_eq!(all["amplified"], false);
    assert_ne!(all["distance_amplification"]["verdict"], "amplified");
    assert!(all.get("per_circle_max").is_none(), "no circles in a path");
    let wide = numbers(&all["per_distance_max"]);
    let res = numbers(&all["per_distance_resolution"]);
    assert_eq!(wide.len(), 24);
    for d in 0..per.len() {
        assert!(wide[d] >= per[d], "distance {d}: {} < {}", wide[d], per[d]);
    }
    let resolved = (0..wide.len())
        .take_while(|&d| res[d] <= 0.01 * wide[d])
        .count();
    assert!(resolved >= 2, "{wide:?} {res:?}");
    for d in 1..resolved {
        assert!(
            wide[d] < wide[d - 1],
            "distance {d}: {:e} not below {:e}",
            wide[d],
            wide[d - 1]
        );
    }
    // The human text says so, with the family's words.
    let (text, _) = cli::run(&["sweep", PLATOON, "--agents", "2..=24"], 0);
    assert!(
        text.contains("agents 2..=24: largest deviation at each graph distance"),
        "{text}"
    );
    assert!(text.contains("NOT AMPLIFIED ALONG THE GRAPH"), "{text}");
}

/// `check --agents --junit` of the platoon passes: one testsuite per length and one for the
/// family, every testcase passed; and the same check split into shards merges into the same
/// JSON and JUnit bytes.
#[test]
fn platoon_check_passes_with_junit_and_merges_from_shards() {
    let dir = tempfile::tempdir().unwrap();
    let xml = dir.path().join("check.xml");
    let xml_s = xml.to_str().unwrap();
    let (whole, _) = cli::run(
        &[
            "check", PLATOON, "--agents", "2..=9", "--junit", xml_s, "--json",
        ],
        0,
    );
    let v: serde_json::Value = serde_json::from_str(&whole).expect("one JSON object");
    assert_eq!(v["passed"], true);
    assert_eq!(v["agents"], serde_json::json!([2, 3, 4, 5, 6, 7, 8, 9]));
    assert_eq!(v["tests"], 8 * 5 + 1);
    let junit = std::fs::read_to_string(&xml).unwrap();
    let doc = roxmltree::Document::parse(&junit).expect("well-formed JUnit");
    let suites: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("testsuite"))
        .filter_map(|n| n.attribute("name"))
        .collect();
    assert_eq!(suites.len(), 9, "{suites:?}");
    assert!(
        suites.iter().any(|s| s.ends_with(": 9 agents")),
        "{suites:?}"
    );
    assert!(
        doc.descendants().all(|n| !n.has_tag_name("failure")),
        "{junit}"
    );
    // Three shards, merged (given out of order).
    let mut parts = Vec::new();
    for i in [3, 1, 2] {
        let shard = format!("{i}/3");
        let (part, _) = cli::run(
            &[
                "check", PLATOON, "--agents", "2..=9", "--shard", &shard, "--json",
            ],
            0,
        );
        let p = dir.path().join(format!("part-{i}.json"));
        std::fs::write(&p, part).unwrap();
        parts.push(p);
    }
    let out = dir.path().join("merged.json");
    let merged_xml = dir.path().join("merged.xml");
    let mut args = vec!["merge"];
    args.extend(parts.iter().map(|p| p.to_str().unwrap()));
    args.extend([
        "--out",
        out.to_str().unwrap(),
        "--junit",
        merged_xml.to_str().unwrap(),
    ]);
    cli::run(&args, 0);
    assert!(
        std::fs::read_to_string(&out).unwrap() == whole,
        "merged JSON differs"
    );
    assert!(
        std::fs::read_to_string(&merged_xml).unwrap() == junit,
        "merged JUnit differs"
    );
}

/// The amplifying string fails `check` on amplification along the graph, naming the distances
/// and their numbers, which are the family's `per_distance_max` (and grow, as the reference
/// shows in [`amplifying_string_grows_along_the_reference_and_the_simulation`]).
#[test]
fn amplifying_string_fails_check_naming_the_distance_and_the_numbers() {
    let args = [
        "check",
        AMPLIFYING,
        "--agents",
        "2..=8",
        "--set",
        "simulation.horizon=40",
    ];
    let (text, _) = cli::run(&args, 1);
    assert!(text.contains("CHECK FAILED"), "{text}");
    let mut with_json = args.to_vec();
    with_json.push("--json");
    let (json, _) = cli::run(&with_json, 1);
    let v: serde_json::Value = serde_json::from_str(&json).expect("one JSON object");
    let family = &v["family"]["checks"][0];
    assert_eq!(family["check"], "non-amplification");
    assert_eq!(family["status"], "failed");
    assert_eq!(family["type"], "amplification");
    let message = family["message"].as_str().unwrap();
    // "the agents at distance F from the disturbance reach M_F (no allowance), more than
    // those at the nearer distance N (M_N, no allowance), ... (without C1-C3 no integration
    // allowance is claimed: ...)": the run is not certified.
    let after = |key: &str| -> usize {
        let rest = &message[message.find(key).unwrap_or_else(|| panic!("{message}")) + key.len()..];
        rest.split(|c: char| !c.is_ascii_digit())
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let (far, near) = (
        after("the agents at distance "),
        after("the nearer distance "),
    );
    assert!(far > near, "{message}");
    let per = numbers(&v["family"]["per_distance_max"]);
    assert!(
        message.contains(&format!("reach {:.6e}", per[far]))
            && message.contains(&format!("distance {near} ({:.6e}", per[near])),
        "{message} against {per:?}"
    );
    assert!(per[far] > per[near] * (1.0 + 1e-3), "{per:?}");
    assert!(
        message.contains("(no allowance)")
            && message.contains("without C1-C3 no integration allowance is claimed"),
        "{message}"
    );
    assert!(
        text.contains(&format!(
            "FAIL family (agents 2..=8): non-amplification: the agents at distance {far} from the disturbance reach"
        )),
        "{text}"
    );
}

/// `merge` refuses parts of different ranges of vehicles, and parts of a circles run mixed
/// with a platoon's, as it does for circles.
#[test]
fn merge_refuses_platoon_parts_of_another_range_or_family() {
    let dir = tempfile::tempdir().unwrap();
    let part = |name: &str, spec: &str, flag: &str, range: &str, shard: &str| {
        let (out, _) = cli::run(
            &[
                "sweep",
                spec,
                flag,
                range,
                "--shard",
                shard,
                "--json",
                "--set",
                "simulation.horizon=10",
            ],
            0,
        );
        let p = dir.path().join(name);
        std::fs::write(&p, out).unwrap();
        p
    };
    let a = part("a.json", PLATOON, "--agents", "2..=5", "1/2");
    let b = part("b.json", PLATOON, "--agents", "2..=6", "2/2");
    let out = dir.path().join("merged.json");
    let refused = |parts: &[&std::path::Path], expect: &str| {
        let mut args = vec!["merge"];
        args.extend(parts.iter().map(|p| p.to_str().unwrap()));
        args.extend(["--out", out.to_str().unwrap()]);
        let (_, err) = cli::run(&args, 2);
        assert!(err.contains(expect), "expected `{expect}` in {err}");
        assert!(!out.exists(), "no output file on a refusal");
    };
    refused(&[&a, &b], "covers a different range of sizes");
    // A run edited to claim a size outside the range.
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&a).unwrap()).unwrap();
    v["runs"][0]["size"] = serde_json::json!(40);
    let edited = dir.path().join("edited.json");
    std::fs::write(&edited, v.to_string()).unwrap();
    let c = part("c.json", PLATOON, "--agents", "2..=5", "2/2");
    refused(&[&edited, &c], "is agents 40, outside the run's range");
    refused(&[&a], "missing shard(s) 2/2");
}
