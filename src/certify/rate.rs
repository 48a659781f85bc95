//! The convergence rate lambda_hat of Lemma 2 / Proposition 1: the positive root of
//! g(lambda) = lambda - sigma_bar + sigma_under e^{lambda tau_max} (the root is decreasing in
//! tau, so the infimum over a time-varying delay is taken at tau_max).
//!
//! g is convex and increasing with g(0) = sigma_under - sigma_bar < 0 and
//! g(sigma_bar - sigma_under) >= 0, so the root lies in (0, sigma_bar - sigma_under] and
//! Newton's method started at the right end decreases monotonically onto it.

use crate::interval::{sub_down, sub_up, Interval};

/// A floating-point approximation of the root; `None` when sigma_bar <= sigma_under.
pub fn lambda_approx(sigma_bar: f64, sigma_under: f64, tau: f64) -> Option<f64> {
    let gap = sigma_bar - sigma_under;
    if gap <= 0.0 || gap.is_nan() {
        return None;
    }
    if tau == 0.0 || sigma_under == 0.0 {
        return Some(gap);
    }
    let mut x = gap;
    for _ in 0..100 {
        let e = (x * tau).exp();
        let g = x - sigma_bar + sigma_under * e;
        let dg = 1.0 + sigma_under * tau * e;
        let next = x - g / dg;
        if next >= x || next <= 0.0 {
            break;
        }
        x = next;
    }
    Some(x)
}

/// A rigorous lower bound of the root for the given sigma_bar and sigma_under; `None` when
/// sigma_bar <= sigma_under. The candidate is certified by an interval evaluation showing
/// g(candidate) < 0 (g increasing, so the root lies above it).
pub fn lambda_lower(sigma_bar: f64, sigma_under: f64, tau: f64) -> Option<f64> {
    if sigma_bar <= sigma_under {
        return None;
    }
    if tau == 0.0 || sigma_under == 0.0 {
        return Some(sub_down(sigma_bar, sigma_under));
    }
    let approx = lambda_approx(sigma_bar, sigma_under, tau)?;
    let g_upper = |x: f64| {
        let xi = Interval::point(x);
        let e = (xi * Interval::point(tau)).exp();
        (xi - Interval::point(sigma_bar) + Interval::point(sigma_under) * e).hi()
    };
    let mut candidate = approx;
    let mut step = approx * f64::EPSILON;
    for _ in 0..200 {
        if candidate > 0.0 && g_upper(candidate) < 0.0 {
            return Some(candidate);
        }
        candidate -= step;
        step *= 2.0;
        if candidate <= 0.0 {
            break;
        }
    }
    // The root is positive; 0 is always a valid (if useless) lower bound.
    Some(0.0)
}

/// A rigorous upper bound of the root for the given sigma_bar and sigma_under (the search's
/// box bounds of the rate objective); `None` when sigma_bar <= sigma_under. The candidate is
/// certified by an interval evaluation showing g(candidate) > 0 (g increasing, so the root
/// lies below it); sigma_bar - sigma_under, rounded up, is always one (g >= 0 there).
pub fn lambda_upper(sigma_bar: f64, sigma_under: f64, tau: f64) -> Option<f64> {
    if sigma_bar.is_nan() || sigma_under.is_nan() || sigma_bar <= sigma_under {
        return None;
    }
    let gap = sub_up(sigma_bar, sigma_under);
    if tau == 0.0 || sigma_under == 0.0 {
        return Some(gap);
    }
    let approx = lambda_approx(sigma_bar, sigma_under, tau)?;
    let g_lower = |x: f64| {
        let xi = Interval::point(x);
        let e = (xi * Interval::point(tau)).exp();
        (xi - Interval::point(sigma_bar) + Interval::point(sigma_under) * e).lo()
    };
    let mut candidate = approx;
    let mut step = approx.abs().max(f64::MIN_POSITIVE) * f64::EPSILON;
    for _ in 0..200 {
        if candidate >= gap {
            break;
        }
        if g_lower(candidate) > 0.0 {
            return Some(candidate);
        }
        candidate += step;
        step *= 2.0;
    }
    Some(gap)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn root_without_delay_is_the_gap() {
        assert_eq!(lambda_approx(0.5, 0.2, 0.0), Some(0.5 - 0.2));
        assert_eq!(lambda_lower(0.5, 0.0, 0.33), Some(0.5));
    }

    #[test]
    fn lower_bound_satisfies_the_defining_inequality() {
        // Closed form check: with sigma_bar = s + u e^{l tau}, the root is l exactly.
        let (l, u, tau) = (0.25_f64, 0.2_f64, 0.33_f64);
        let sb = l + u * (l * tau).exp();
        let lo = lambda_lower(sb, u, tau).unwrap();
        assert!(lo <= l * (1.0 + 1e-14));
        assert!((lo - l).abs() < 1e-13, "lo = {lo}");
    }

    #[test]
    fn upper_bound_brackets_the_root_with_the_lower_bound() {
        // Closed form: with sigma_bar = l + u e^{l tau}, the root is l exactly.
        for &(l, u, tau) in &[
            (0.25_f64, 0.2_f64, 0.33_f64),
            (1e-3, 0.5, 2.0),
            (3.0, 1e-4, 0.01),
        ] {
            let sb = l + u * (l * tau).exp();
            let lo = lambda_lower(sb, u, tau).unwrap();
            let hi = lambda_upper(sb, u, tau).unwrap();
            assert!(lo <= hi, "{lo} > {hi}");
            assert!(hi >= l * (1.0 - 1e-14), "hi = {hi} below the root {l}");
            assert!((hi - l).abs() <= 1e-12 * l.max(1.0), "hi = {hi}, root {l}");
        }
        assert_eq!(lambda_upper(0.5, 0.0, 0.33), Some(0.5));
        assert_eq!(lambda_upper(0.2, 0.3, 0.1), None);
    }

    #[test]
    fn no_root_when_not_contractive() {
        assert_eq!(lambda_lower(0.2, 0.2, 0.1), None);
        assert_eq!(lambda_approx(0.1, 0.3, 0.1), None);
    }
}
