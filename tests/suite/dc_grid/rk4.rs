//! The fixed-step reference with a delay per link: classical RK4 with a step h that divides
//! every link's delay, tau_l = m_l h (see the parent module).

use super::grid::Grid;

/// What the reference returns: sup_t |e_i(t)| per terminal, e_i(t) at every sample time
/// (`samples[s][i]` at t = s * `every`), and the step.
pub struct Run {
    pub max: [f64; 5],
    pub samples: Vec<[f64; 5]>,
    pub h: f64,
}

/// Classical RK4 on `grid` with h = `h_us` microseconds over [0, horizon], sampling e every
/// `every_us` microseconds (both must divide the delays, the horizon and each other).
///
/// Link l = (i, j) reads e_j and e_i at t - tau_l. At a step's start t_k and end t_{k+1} that
/// is grid point k - m_l and k - m_l + 1, exactly, stored already (m_l >= 1); at its midpoint
/// the cubic Hermite interpolant of past step k - m_l through the stored values and
/// derivatives (error h^4/384 max |e''''|, RK4's order kept). Before t = 0 the history: e_i
/// at its offset, constant. The breakpoints of the solution (t = 0, where d_2 starts with its
/// step, and every sum of link delays after it) are whole numbers of steps for every h that
/// divides the delays: every step lies within one smooth piece.
pub fn reference(grid: &Grid, h_us: u32, every_us: u32) -> Run {
    let h = f64::from(h_us) * 1e-6;
    let whole = |us: u64, what: &str| {
        assert_eq!(
            us % u64::from(h_us),
            0,
            "h = {h_us} us divides {what} = {us} us"
        );
        (us / u64::from(h_us)) as usize
    };
    let steps = whole((grid.horizon * 1e6).round() as u64, "the horizon");
    let m: Vec<usize> = grid
        .delays_us
        .iter()
        .map(|&us| whole(u64::from(us), "a delay"))
        .collect();
    assert!(m.iter().all(|&m| m >= 1), "every delay at least one step");
    let every = whole(u64::from(every_us), "the sampling interval");
    // e and e' at every grid point t_k = k h, five per point.
    let mut e_grid: Vec<[f64; 5]> = Vec::with_capacity(steps + 1);
    let mut de_grid: Vec<[f64; 5]> = Vec::with_capacity(steps + 1);
    let mut y = [0.0; 15];
    for i in 0..5 {
        y[3 * i] = grid.offsets[i];
    }
    let (mut k1, mut k2, mut k3, mut k4) = ([0.0; 15], [0.0; 15], [0.0; 15], [0.0; 15]);
    let mut tmp = [0.0; 15];
    let (mut z0, mut zh, mut z1) = ([(0.0, 0.0); 10], [(0.0, 0.0); 10], [(0.0, 0.0); 10]);
    let mut max = [0.0_f64; 5];
    let mut samples = Vec::new();
    // e at grid point `idx` (the history's offsets before t = 0).
    let at = |e: &[[f64; 5]], idx: isize, i: usize| {
        if idx < 0 {
            grid.offsets[i]
        } else {
            e[idx as usize][i]
        }
    };
    for k in 0..=steps {
        let t = k as f64 * h;
        for (l, &(i, j)) in grid.links.iter().enumerate() {
            let idx = k as isize - m[l] as isize;
            z0[l] = (at(&e_grid, idx, j), at(&e_grid, idx, i));
        }
        grid.rhs(t, &y, &z0, &mut k1);
        e_grid.push([0, 1, 2, 3, 4].map(|i| y[3 * i]));
        de_grid.push([0, 1, 2, 3, 4].map(|i| k1[3 * i]));
        if k % every == 0 {
            samples.push(e_grid[k]);
        }
        if k > 0 {
            hermite_sup(
                &e_grid[k - 1],
                &de_grid[k - 1],
                &e_grid[k],
                &de_grid[k],
                h,
                &mut max,
            );
        } else {
            for i in 0..5 {
                max[i] = y[3 * i].abs();
            }
        }
        if k == steps {
            break;
        }
        for (l, &(i, j)) in grid.links.iter().enumerate() {
            let idx = k as isize - m[l] as isize;
            if idx < 0 {
                // The past step lies in the history (idx + 1 <= 0): constant.
                zh[l] = (grid.offsets[j], grid.offsets[i]);
                z1[l] = zh[l];
            } else {
                let p = idx as usize;
                let mid = |c: usize| {
                    (e_grid[p][c] + e_grid[p + 1][c]) / 2.0
                        + h * (de_grid[p][c] - de_grid[p + 1][c]) / 8.0
                };
                zh[l] = (mid(j), mid(i));
                z1[l] = (e_grid[p + 1][j], e_grid[p + 1][i]);
            }
        }
        axpy(&y, 0.5 * h, &k1, &mut tmp);
        grid.rhs(t + 0.5 * h, &tmp, &zh, &mut k2);
        axpy(&y, 0.5 * h, &k2, &mut tmp);
        grid.rhs(t + 0.5 * h, &tmp, &zh, &mut k3);
        axpy(&y, h, &k3, &mut tmp);
        grid.rhs(t + h, &tmp, &z1, &mut k4);
        for c in 0..15 {
            y[c] += h / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c]);
        }
    }
    Run { max, samples, h }
}

/// out = y + s k.
fn axpy(y: &[f64], s: f64, k: &[f64], out: &mut [f64]) {
    for ((o, y), k) in out.iter_mut().zip(y).zip(k) {
        *o = y + s * k;
    }
}

/// Raises `max[i]` to sup |p_i(s)| over one step of length h, p_i the cubic Hermite
/// interpolant of (e0, de0) and (e1, de1), s in [0, 1]: |p| at s = 0, 1/8, ..., 1, then
/// golden section on the two eighths around the best sample (|p| is smooth and, at the scale
/// of an eighth of a step, unimodal near a peak).
fn hermite_sup(
    e0: &[f64; 5],
    de0: &[f64; 5],
    e1: &[f64; 5],
    de1: &[f64; 5],
    h: f64,
    max: &mut [f64; 5],
) {
    const SAMPLES: usize = 8;
    for (i, mx) in max.iter_mut().enumerate() {
        let (y0, y1, m0, m1) = (e0[i], e1[i], h * de0[i], h * de1[i]);
        let p = [
            y0,
            m0,
            3.0 * (y1 - y0) - 2.0 * m0 - m1,
            2.0 * (y0 - y1) + m0 + m1,
        ];
        let value = |s: f64| (p[0] + s * (p[1] + s * (p[2] + s * p[3]))).abs();
        let (mut best, mut at) = (f64::NEG_INFINITY, 0);
        for k in 0..=SAMPLES {
            let v = value(k as f64 / SAMPLES as f64);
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
        let (mut fa, mut fb) = (value(a), value(b));
        for _ in 0..40 {
            if fa > fb {
                hi = b;
                (b, fb) = (a, fa);
                a = hi - g * (hi - lo);
                fa = value(a);
            } else {
                lo = a;
                (a, fa) = (b, fb);
                b = lo + g * (hi - lo);
                fb = value(b);
            }
        }
        best = best.max(fa).max(fb);
        *mx = mx.max(best);
    }
}
