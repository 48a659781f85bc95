//! The maximum of a function of one variable on an interval: Brent's method.

/// (3 - sqrt 5) / 2: the golden-section fraction.
const GOLDEN: f64 = 0.381_966_011_250_105_1;

/// Most evaluations of one search.
const MAX_EVALUATIONS: usize = 100;

/// The maximum of f on [a, b], unimodal there, by Brent's method (R. P. Brent, *Algorithms
/// for Minimization without Derivatives*, 1973, ch. 5, the procedure `localmin`): golden
/// sections, replaced by the vertex of the parabola through the best three points whenever
/// that falls well inside the bracket, so a smooth maximum is found superlinearly, in about
/// half the evaluations golden sections alone take. Stops when the bracket around the
/// best point is within 2 tol of it, tol = `x_tol` + 4 eps |x|; the value is then within
/// (1/2) |f''| tol^2 of the maximum. Returns (f(x), x) with x the best point evaluated.
pub fn maximise_on(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, x_tol: f64) -> (f64, f64) {
    let (mut a, mut b) = if a <= b { (a, b) } else { (b, a) };
    // Minimise g = -f.
    let mut x = a + GOLDEN * (b - a);
    let (mut w, mut v) = (x, x);
    let mut gx = -f(x);
    let (mut gw, mut gv) = (gx, gx);
    // d: the last step; e: the step before it.
    let (mut d, mut e) = (0.0_f64, 0.0_f64);
    for _ in 1..MAX_EVALUATIONS {
        let m = 0.5 * (a + b);
        let tol = x_tol + 4.0 * f64::EPSILON * x.abs();
        let t2 = 2.0 * tol;
        if (x - m).abs() <= t2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol {
            // The vertex of the parabola through (x, gx), (w, gw), (v, gv), as x + p / q.
            let r = (x - w) * (gx - gv);
            let mut q = (x - v) * (gx - gw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            let r = e;
            e = d;
            // Accept it when it is well inside the bracket and less than half the step
            // before last (so the steps shrink).
            if p.abs() < (0.5 * q * r).abs() && p > q * (a - x) && p < q * (b - x) {
                d = p / q;
                let u = x + d;
                if u - a < t2 || b - u < t2 {
                    d = if x < m { tol } else { -tol };
                }
                golden = false;
            }
        }
        if golden {
            e = if x < m { b - x } else { a - x };
            d = GOLDEN * e;
        }
        let u = if d.abs() >= tol {
            x + d
        } else if d > 0.0 {
            x + tol
        } else {
            x - tol
        };
        let gu = -f(u);
        if gu <= gx {
            if u < x {
                b = x;
            } else {
                a = x;
            }
            (v, gv, w, gw, x, gx) = (w, gw, x, gx, u, gu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            // (The same point: positions are compared exactly, as Brent does.)
            let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
            if gu <= gw || same(w, x) {
                (v, gv, w, gw) = (w, gw, u, gu);
            } else if gu <= gv || same(v, x) || same(v, w) {
                (v, gv) = (u, gu);
            }
        }
    }
    (-gx, x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Evaluations and the result of a search.
    fn run(f: impl Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> (usize, f64, f64) {
        let mut count = 0;
        let (fx, x) = maximise_on(
            |x| {
                count += 1;
                f(x)
            },
            a,
            b,
            tol,
        );
        (count, fx, x)
    }

    #[test]
    fn finds_closed_form_maxima_in_few_evaluations() {
        // sin on [0, 3]: the maximum 1 at pi/2.
        let (count, fx, x) = run(f64::sin, 0.0, 3.0, 1e-10);
        assert!((x - std::f64::consts::FRAC_PI_2).abs() < 1e-8, "{x}");
        assert!(fx <= 1.0 && 1.0 - fx < 1e-15, "{fx}");
        // Golden sections alone need ln(3 / 4e-10) / ln(1.618) = 47 to bracket as tightly
        // (the stopping rule's 4 tol); Brent takes 24 here.
        assert!(count <= 30, "{count} evaluations");
        // A quartic, the shape of the integrator's continuous extension: -(x - 0.3)^4 +
        // 0.2 (x - 0.3)^2 peaks at 0.3 +- sqrt(0.1); on [0.3, 1] at 0.3 + sqrt(0.1), 0.01.
        let q = |x: f64| {
            let u = x - 0.3;
            -u.powi(4) + 0.2 * u * u
        };
        let (_, fx, x) = run(q, 0.3, 1.0, 1e-10);
        assert!((x - (0.3 + 0.1f64.sqrt())).abs() < 1e-8, "{x}");
        assert!((fx - 0.01).abs() < 1e-16, "{fx}");
    }

    #[test]
    fn a_maximum_at_an_end_is_approached_within_the_tolerance() {
        // Increasing on [0, 1]: the search closes in on b.
        let (_, fx, x) = run(|x| x, 0.0, 1.0, 1e-9);
        assert!(1.0 - x <= 3e-9 && x <= 1.0, "{x}");
        assert_eq!(fx, x);
        // Reversed ends give the same search.
        let (_, fx2, x2) = run(|x| x, 1.0, 0.0, 1e-9);
        assert_eq!((fx, x), (fx2, x2));
    }

    #[test]
    fn a_constant_returns_its_value() {
        let (count, fx, x) = run(|_| 0.0, 2.0, 3.0, 1e-9);
        assert_eq!(fx, 0.0);
        assert!((2.0..=3.0).contains(&x));
        assert!(count < MAX_EVALUATIONS);
    }
}
