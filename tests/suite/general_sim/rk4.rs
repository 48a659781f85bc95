//! The fixed-step reference: classical RK4 on a [`Loop`], delay a whole number of steps, and
//! the sup of |e_i|_2 on the steps' cubic Hermite interpolants (see the parent module).

use super::loops::Loop;

/// Classical RK4 with h = tau / m over [0, horizon] (a whole number of steps), returning
/// sup_t |e_i(t)|_2 per agent on the steps' cubic Hermite interpolants.
pub fn reference(l: &dyn Loop, m: usize) -> Vec<f64> {
    let (agents, n, block) = (l.agents(), l.n(), l.block());
    let dim = agents * block;
    let width = agents * n;
    let h = l.delay() / m as f64;
    let steps = (l.horizon() / h).round() as usize;
    assert!(
        (steps as f64 * h - l.horizon()).abs() < 1e-9,
        "the horizon is a whole number of steps"
    );
    // e and e' at every grid point t_k = k h, flat (n per agent).
    let mut e_grid: Vec<f64> = Vec::with_capacity((steps + 1) * width);
    let mut de_grid: Vec<f64> = Vec::with_capacity((steps + 1) * width);
    let take = |v: &[f64], out: &mut Vec<f64>| {
        for i in 0..agents {
            out.extend_from_slice(&v[i * block..i * block + n]);
        }
    };
    let (mut z0, mut zh, mut z1) = (vec![0.0; width], vec![0.0; width], vec![0.0; width]);
    let mut y = vec![0.0; dim];
    let (mut k1, mut k2, mut k3, mut k4) = (
        vec![0.0; dim],
        vec![0.0; dim],
        vec![0.0; dim],
        vec![0.0; dim],
    );
    let mut tmp = vec![0.0; dim];
    let mut max = vec![0.0_f64; agents];
    for k in 0..=steps {
        let t = k as f64 * h;
        // The delayed e over [t_k - tau, t_{k+1} - tau] = past step j = k - m; before t = 0
        // the history, e = 0.
        if k >= m {
            z0.copy_from_slice(&e_grid[(k - m) * width..][..width]);
        } else {
            z0.fill(0.0);
        }
        l.rhs(t, &y, &z0, &mut k1);
        take(&y, &mut e_grid);
        take(&k1, &mut de_grid);
        if k > 0 {
            let (e0, e1) = e_grid[(k - 1) * width..].split_at(width);
            let (d0, d1) = de_grid[(k - 1) * width..].split_at(width);
            hermite_sup(e0, d0, e1, d1, h, n, &mut max);
        }
        if k == steps {
            break;
        }
        // The midpoint and end stages read grid point k - m + 1 <= k, stored already.
        if k >= m {
            let j = k - m;
            let (e0, e1) = (
                &e_grid[j * width..][..width],
                &e_grid[(j + 1) * width..][..width],
            );
            let (d0, d1) = (
                &de_grid[j * width..][..width],
                &de_grid[(j + 1) * width..][..width],
            );
            for c in 0..width {
                zh[c] = (e0[c] + e1[c]) / 2.0 + h * (d0[c] - d1[c]) / 8.0;
                z1[c] = e1[c];
            }
        } else {
            zh.fill(0.0);
            z1.fill(0.0);
        }
        axpy(&y, 0.5 * h, &k1, &mut tmp);
        l.rhs(t + 0.5 * h, &tmp, &zh, &mut k2);
        axpy(&y, 0.5 * h, &k2, &mut tmp);
        l.rhs(t + 0.5 * h, &tmp, &zh, &mut k3);
        axpy(&y, h, &k3, &mut tmp);
        l.rhs(t + h, &tmp, &z1, &mut k4);
        for c in 0..dim {
            y[c] += h / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c]);
        }
    }
    max
}

/// out = y + s k.
fn axpy(y: &[f64], s: f64, k: &[f64], out: &mut [f64]) {
    for ((o, y), k) in out.iter_mut().zip(y).zip(k) {
        *o = y + s * k;
    }
}

/// Raises `max[i]` to sup |p_i(s)|_2 over one step of length h, p_i the componentwise cubic
/// Hermite interpolant of (e0, de0) and (e1, de1) (n components per agent), s in [0, 1]:
/// |p|^2 at s = 0, 1/8, ..., 1, then golden section on the two eighths around the best
/// sample (|p|^2 is smooth and, at the scale of an eighth of a step, unimodal near a peak).
fn hermite_sup(
    e0: &[f64],
    de0: &[f64],
    e1: &[f64],
    de1: &[f64],
    h: f64,
    n: usize,
    max: &mut [f64],
) {
    const SAMPLES: usize = 8;
    for (i, mx) in max.iter_mut().enumerate() {
        let coeffs: Vec<[f64; 4]> = (0..n)
            .map(|c| {
                let k = i * n + c;
                let (y0, y1, m0, m1) = (e0[k], e1[k], h * de0[k], h * de1[k]);
                [
                    y0,
                    m0,
                    3.0 * (y1 - y0) - 2.0 * m0 - m1,
                    2.0 * (y0 - y1) + m0 + m1,
                ]
            })
            .collect();
        let norm2 = |s: f64| -> f64 {
            coeffs
                .iter()
                .map(|p| {
                    let v = p[0] + s * (p[1] + s * (p[2] + s * p[3]));
                    v * v
                })
                .sum()
        };
        let (mut best, mut at) = (f64::NEG_INFINITY, 0);
        for k in 0..=SAMPLES {
            let v = norm2(k as f64 / SAMPLES as f64);
            if v > best {
                (best, at) = (v, k);
            }
        }
        let (mut lo, mut hi) = (
            at.saturating_sub(1) as f64 / SAMPLES as f64,
            (at + 1).min(SAMPLES) as f64 / SAMPLES as f64,
        );
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let (mut a, mut b) = (hi - g * (hi - lo), lo + g * (hi - lo));
        let (mut fa, mut fb) = (norm2(a), norm2(b));
        for _ in 0..60 {
            if fa > fb {
                hi = b;
                (b, fb) = (a, fa);
                a = hi - g * (hi - lo);
                fa = norm2(a);
            } else {
                lo = a;
                (a, fa) = (b, fb);
                b = lo + g * (hi - lo);
                fb = norm2(b);
            }
        }
        best = best.max(fa).max(fb);
        *mx = mx.max(best.sqrt());
    }
}
