//! The delay-differential integrator with a delay per link, through its read lists: a ring of
//! N agents (position and velocity), each hearing its two neighbours through a tanh of the
//! relative state, each of the 2N links with its own constant delay in [0.05, 0.3) s, over
//! 40 s at rtol 1e-6, atol 1e-9:
//!
//! ```text
//! p_i' = v_i,
//! v_i' = -p_i - v_i + 0.5 sum_{j = i +- 1} tanh((p_j - p_i) + (v_j - v_i))(t - tau_ij),
//! ```
//!
//! p_i = sin(6 pi i / N), v_i = 0 before t = 0. Link i <- j reads x_j and x_i at t - tau_ij:
//! four reads per delay, 4 * 2N values of z, instead of 2N * 2N for every component at every
//! delay.
//!
//! The group `dde_reads` integrates N = 1,000 (2,000 delays), with steps that cross the
//! breakpoints (the ring's jumps per link are small: [`DdeSystem::cross_breakpoints`]) and,
//! the default, landing on each; and times the integrator's setup (the breakpoints, with two
//! evaluations of f and the first-step heuristic) for N = 1,000 and 5,000 (10^4 delays). The
//! setup prints each run's steps, rejected steps, right-hand-side evaluations and
//! breakpoints, and the error of the final state against a run at rtol 1e-10 (atol 1e-13).
//!
//! Measured (two cores, release, criterion medians): crossing, 172 ms (115 steps, 4
//! rejected, 1,460 evaluations of f, 2,000 breakpoints, error 3.4e-10); landing on each,
//! 3.6 s (2,111 steps, 2 rejected, 15,388 evaluations, the same error); setup 0.18 ms for
//! 2,000 delays and 1.0 ms for 10^4 (2,000 breakpoints each).

use std::hint::black_box;
use std::ops::ControlFlow;

use criterion::{criterion_group, criterion_main, Criterion};
use scalecert::sim::dde::{integrate, DdeSettings, DdeSystem, DelayedReads, Integrator, StepView};

/// The ring of the module docs.
struct Ring {
    agents: usize,
    delayed: Vec<usize>,
    /// tau of link e: agent e / 2 hearing agent e / 2 - 1 (e even) or + 1 (e odd).
    taus: Vec<f64>,
    reads: DelayedReads,
    /// phi, constant in t: p_i = sin(6 pi i / N), v_i = 0.
    initial: Vec<f64>,
    /// Whether the steps may cross breakpoints (each link's jump is small).
    cross: bool,
}

impl Ring {
    fn new(agents: usize) -> Ring {
        let links = 2 * agents;
        // A golden-ratio sequence: distinct, spread over [0.05, 0.3).
        let golden = 0.5 * (5f64.sqrt() - 1.0);
        let taus = (0..links)
            .map(|e| 0.05 + 0.25 * ((e as f64 + 1.0) * golden).fract())
            .collect();
        let lists: Vec<Vec<u32>> = (0..links)
            .map(|e| {
                let (i, j) = Ring::link(agents, e);
                let mut list = vec![
                    2 * i as u32,
                    2 * i as u32 + 1,
                    2 * j as u32,
                    2 * j as u32 + 1,
                ];
                list.sort_unstable();
                list
            })
            .collect();
        Ring {
            agents,
            delayed: (0..2 * agents).collect(),
            taus,
            reads: DelayedReads::from_lists(2 * agents, &lists).expect("valid read lists"),
            initial: (0..2 * agents)
                .map(|c| {
                    let i = (c / 2) as f64;
                    if c.is_multiple_of(2) {
                        (6.0 * std::f64::consts::PI * i / agents as f64).sin()
                    } else {
                        0.0
                    }
                })
                .collect(),
            cross: true,
        }
    }

    /// (i, j) of link e: agent i hears agent j.
    fn link(agents: usize, e: usize) -> (usize, usize) {
        let i = e / 2;
        let j = if e.is_multiple_of(2) {
            (i + agents - 1) % agents
        } else {
            (i + 1) % agents
        };
        (i, j)
    }
}

impl DdeSystem for Ring {
    fn dim(&self) -> usize {
        2 * self.agents
    }
    fn delayed_components(&self) -> &[usize] {
        &self.delayed
    }
    fn delayed_reads(&self) -> Option<&DelayedReads> {
        Some(&self.reads)
    }
    fn delay_count(&self) -> usize {
        self.taus.len()
    }
    fn delays(&self, _t: f64, out: &mut [f64]) {
        out.copy_from_slice(&self.taus);
    }
    fn max_delay(&self) -> f64 {
        0.3
    }
    fn constant_delay(&self) -> bool {
        true
    }
    fn cross_breakpoints(&self) -> bool {
        self.cross
    }
    fn rhs(&self, _t: f64, y: &[f64], z: &[f64], dy: &mut [f64]) {
        for i in 0..self.agents {
            dy[2 * i] = y[2 * i + 1];
            dy[2 * i + 1] = -y[2 * i] - y[2 * i + 1];
        }
        for e in 0..self.taus.len() {
            let (i, j) = Ring::link(self.agents, e);
            // The four values are x_min(i,j), x_max(i,j) in ascending position order.
            let v = &z[4 * e..4 * e + 4];
            let (xi, xj) = if i < j {
                ((v[0], v[1]), (v[2], v[3]))
            } else {
                ((v[2], v[3]), (v[0], v[1]))
            };
            dy[2 * i + 1] += 0.5 * ((xj.0 - xi.0) + (xj.1 - xi.1)).tanh();
        }
    }
    fn history(&self, _t: f64, y: &mut [f64]) {
        y.copy_from_slice(&self.initial);
    }
    fn history_reads(&self, _t: f64, positions: &[u32], out: &mut [f64]) {
        for (o, &p) in out.iter_mut().zip(positions) {
            *o = self.initial[p as usize];
        }
    }
}

/// Stats and final state of one integration over [0, 40].
fn run(sys: &Ring, rtol: f64, atol: f64) -> (scalecert::sim::dde::Stats, Vec<f64>) {
    let settings = DdeSettings::new(0.0, 40.0).with_tolerances(rtol, atol);
    let mut last = Vec::new();
    let mut obs = |v: &StepView<'_>| {
        if v.t() >= 40.0 {
            last = v.y().to_vec();
        }
        ControlFlow::Continue(())
    };
    let stats = integrate(sys, &settings, &mut obs, None).expect("integrates");
    (stats, last)
}

fn breakpoint_count(sys: &Ring) -> usize {
    let settings = DdeSettings::new(0.0, 40.0);
    Integrator::new(sys, &settings)
        .expect("valid setup")
        .breakpoints()
        .len()
}

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("dde_reads");
    g.sample_size(10);
    let ring = Ring::new(1000);
    let (stats, y) = run(&ring, 1e-6, 1e-9);
    let (tight, y_ref) = run(&ring, 1e-10, 1e-13);
    let err = y
        .iter()
        .zip(&y_ref)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "ring of 1000, 2000 link delays, rtol 1e-6: {} steps, {} rejected, {} rhs evaluations, \
         {} breakpoints, history peak {} steps / {} bytes; max |y(40) - y_tight(40)| = {err:e} \
         (tight run: {} steps, {} rejected)",
        stats.steps,
        stats.rejected_steps,
        stats.rhs_evaluations,
        breakpoint_count(&ring),
        stats.history_peak_steps,
        stats.history_peak_bytes,
        tight.steps,
        tight.rejected_steps,
    );
    g.bench_function("ring of 1000, 2000 link delays, 40 s, rtol 1e-6", |b| {
        b.iter(|| run(black_box(&ring), 1e-6, 1e-9))
    });
    // The default of a system: every breakpoint landed on.
    let mut landing = Ring::new(1000);
    landing.cross = false;
    let (stats, y) = run(&landing, 1e-6, 1e-9);
    let err = y
        .iter()
        .zip(&y_ref)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "the same, landing on every breakpoint: {} steps, {} rejected, {} rhs evaluations, \
         history peak {} steps / {} bytes; max |y(40) - y_tight(40)| = {err:e}",
        stats.steps,
        stats.rejected_steps,
        stats.rhs_evaluations,
        stats.history_peak_steps,
        stats.history_peak_bytes,
    );
    g.bench_function(
        "ring of 1000, 2000 link delays, 40 s, rtol 1e-6, landing on each",
        |b| b.iter(|| run(black_box(&landing), 1e-6, 1e-9)),
    );
    for agents in [1000, 5000] {
        let ring = Ring::new(agents);
        eprintln!(
            "ring of {agents}, {} link delays: {} breakpoints",
            2 * agents,
            breakpoint_count(&ring)
        );
        let settings = DdeSettings::new(0.0, 40.0);
        g.bench_function(format!("setup, {} link delays", 2 * agents), |b| {
            b.iter(|| Integrator::new(black_box(&ring), &settings).expect("valid setup"))
        });
    }
    g.finish();
}

criterion_group!(dde_reads_benches, benches);
criterion_main!(dde_reads_benches);
