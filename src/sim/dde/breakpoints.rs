//! Where derivative discontinuities sit: propagated from t0 along the delay.

use crate::sim::DdeSystem;

/// Levels of propagated discontinuities tracked: at level k the jump is in y^(k), and past
/// the order 5 of the method it no longer affects the error.
pub const LEVELS: usize = 6;

/// The breakpoints in (t0, t_end), ascending: t0 + k tau for a constant delay tau > 0,
/// otherwise the chain xi_{k+1} - tau(xi_{k+1}) = xi_k from xi_0 = t0.
pub fn breakpoints<S: DdeSystem + ?Sized>(sys: &S, t0: f64, t_end: f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(LEVELS);
    if sys.constant_delay() {
        let tau = sys.delay(t0);
        if tau > 0.0 {
            out.extend(
                (1..=LEVELS)
                    .map(|k| t0 + k as f64 * tau)
                    .take_while(|&t| t < t_end),
            );
        }
        return out;
    }
    let tau_max = sys.max_delay();
    if tau_max.is_nan() || tau_max <= 0.0 {
        return out;
    }
    let mut xi = t0;
    for _ in 0..LEVELS {
        match next_breakpoint(sys, xi, tau_max, t_end) {
            Some(next) if next < t_end => {
                out.push(next);
                xi = next;
            }
            _ => break,
        }
    }
    out
}

/// The first t > xi with t - tau(t) >= xi (the crossing of g(t) = t - tau(t) - xi, which is
/// <= 0 at t = xi and >= 0 at xi + tau_max): a scan in steps of tau_max / 64 brackets it,
/// bisection narrows it to a few ulps. `None` when tau(xi) = 0 (the discontinuity does not
/// move) or the bracket starts past t_end.
fn next_breakpoint<S: DdeSystem + ?Sized>(
    sys: &S,
    xi: f64,
    tau_max: f64,
    t_end: f64,
) -> Option<f64> {
    let g = |t: f64| t - sys.delay(t) - xi;
    let tau_xi = sys.delay(xi);
    if tau_xi.is_nan() || tau_xi <= 0.0 {
        return None;
    }
    let dt = tau_max / 64.0;
    let mut lo = xi;
    let mut hi = xi + dt;
    let mut scans = 0;
    while g(hi) < 0.0 {
        lo = hi;
        hi += dt;
        scans += 1;
        if lo > t_end || scans > 1024 {
            return None;
        }
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if g(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(hi)
}
