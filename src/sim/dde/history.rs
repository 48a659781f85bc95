//! The history of the delayed components y_D: the dense-output coefficients of the accepted
//! steps covering [t - tau_max, t], in a ring whose buffers are reused.

use std::collections::VecDeque;

use super::tableau::dense_eval;

/// One accepted step [t_start, t_end] of y_D: coefficients r_1..r_5 interleaved by component,
/// `[r_1, ..., r_5]` of component j at [5 j, 5 j + 5), so a read touches one run of 40 bytes.
struct Segment {
    t_start: f64,
    t_end: f64,
    coeffs: Vec<f64>,
}

/// The stored part of y_D(s) for s > t0.
pub struct History {
    n_d: usize,
    segments: VecDeque<Segment>,
    spare: Vec<Segment>,
    /// y_D(t0) and y_D'(t0+): the Taylor extrapolation used before the first accepted step.
    start_value: Vec<f64>,
    start_slope: Vec<f64>,
    t0: f64,
    peak_steps: usize,
    allocated: usize,
}

impl History {
    /// An empty history of `n_d` delayed components starting at t0.
    pub fn new(n_d: usize, t0: f64) -> Self {
        History {
            n_d,
            segments: VecDeque::new(),
            spare: Vec::new(),
            start_value: vec![0.0; n_d],
            start_slope: vec![0.0; n_d],
            t0,
            peak_steps: 0,
            allocated: 0,
        }
    }

    /// Sets y_D(t0) and y_D'(t0+) for the extrapolation before the first accepted step.
    pub fn set_start(
        &mut self,
        value: impl Iterator<Item = f64>,
        slope: impl Iterator<Item = f64>,
    ) {
        for (v, x) in self.start_value.iter_mut().zip(value) {
            *v = x;
        }
        for (v, x) in self.start_slope.iter_mut().zip(slope) {
            *v = x;
        }
    }

    /// Appends the step [t_start, t_end] and returns its coefficient buffer (5 n_d values,
    /// r_1..r_5 of delayed component j at [5 j, 5 j + 5)) for the caller to fill.
    pub fn push(&mut self, t_start: f64, t_end: f64) -> &mut [f64] {
        let mut seg = match self.spare.pop() {
            Some(seg) => seg,
            None => {
                self.allocated += 1;
                Segment {
                    t_start,
                    t_end,
                    coeffs: vec![0.0; 5 * self.n_d],
                }
            }
        };
        seg.t_start = t_start;
        seg.t_end = t_end;
        self.segments.push_back(seg);
        self.peak_steps = self.peak_steps.max(self.segments.len());
        &mut self
            .segments
            .back_mut()
            .expect("internal: segment just pushed")
            .coeffs
    }

    /// Removes the last step pushed (a provisional one), keeping its buffer for reuse.
    pub fn pop_back(&mut self) {
        if let Some(seg) = self.segments.pop_back() {
            self.spare.push(seg);
        }
    }

    /// Drops the steps that end before t_keep, keeping at least the last one (it is the one
    /// extrapolated when the delay is shorter than a step).
    pub fn drop_before(&mut self, t_keep: f64) {
        while self.segments.len() > 1 && self.segments[0].t_end < t_keep {
            if let Some(seg) = self.segments.pop_front() {
                self.spare.push(seg);
            }
        }
    }

    /// y_D\[p\](s) for the positions p in `positions` (into the delayed components) and s > t0
    /// (or s = t0 approached from the right), into `out`: the step containing s (one binary
    /// search, whatever the number of positions), extrapolation of the last step beyond it,
    /// the Taylor start before any step.
    pub fn eval_at(&self, s: f64, positions: &[u32], out: &mut [f64]) {
        if self.segments.is_empty() {
            let ds = s - self.t0;
            for (o, &p) in out.iter_mut().zip(positions) {
                let p = p as usize;
                *o = self.start_value[p] + ds * self.start_slope[p];
            }
            return;
        }
        // First step whose end is at or after s; past the last step, extrapolate it.
        let idx = self.segments.partition_point(|seg| seg.t_end < s);
        let seg = &self.segments[idx.min(self.segments.len() - 1)];
        let theta = (s - seg.t_start) / (seg.t_end - seg.t_start);
        for (o, &p) in out.iter_mut().zip(positions) {
            let j = 5 * p as usize;
            let r = &seg.coeffs[j..j + 5];
            *o = dense_eval(theta, [r[0], r[1], r[2], r[3], r[4]]);
        }
    }

    /// Largest number of steps held at once.
    pub fn peak_steps(&self) -> usize {
        self.peak_steps
    }

    /// Memory of the step buffers ever allocated (they are reused, never freed early).
    pub fn peak_bytes(&self) -> usize {
        self.allocated
            * (5 * self.n_d * std::mem::size_of::<f64>() + std::mem::size_of::<Segment>())
    }
}
